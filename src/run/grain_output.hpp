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
GrainFrame grain_frame(const Simulation& sim);

// The simulation of RUN/scene.toml restored from RUN/checkpoint.bin. Throws SceneError or
// CheckpointError naming the file.
std::unique_ptr<Simulation> load_checkpoint(const std::filesystem::path& run_dir);

}  // namespace af::run
