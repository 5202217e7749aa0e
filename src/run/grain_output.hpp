#pragma once
// run/: a run's grains as plain arrays in id order (io/grain_frame.hpp), for the grain dumps
// (run.dump_grains) and `aerofrac export`; and a run's checkpoint read back into a simulation.
#include <filesystem>
#include <memory>

#include "coupling/simulation.hpp"
#include "io/grain_frame.hpp"

namespace af::run {

// Every grain at the simulation's time, in id order: position, radius, mass, velocity, fluid
// force, sum |F_I| of its contacts, its contacts (grains and walls touching it) and P_par (the
// plate friction's in-plane stress: sum |F_I| over the column's side 2 pi a h, or over the
// sphere 4 pi a^2, as plates.stress says).
// The total force (fx, fy) is m (v - before) / dt when `before` holds the velocities of the step
// before this one, else NaN.
struct VelocitySnapshot {
  long step = -1;              // the simulation's step count when it was taken
  std::vector<double> vx, vy;  // m/s, in id order
  // Takes the velocities now, before the step whose force a grain dump will carry.
  void take(const Simulation& sim);
};
GrainFrame grain_frame(const Simulation& sim, const VelocitySnapshot* before = nullptr);

// The simulation of RUN/scene.toml restored from RUN/checkpoint.bin. Throws SceneError or
// CheckpointError naming the file.
std::unique_ptr<Simulation> load_checkpoint(const std::filesystem::path& run_dir);

}  // namespace af::run
