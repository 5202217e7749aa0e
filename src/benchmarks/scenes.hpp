#pragma once
#include <string>

#include "grains/grain_system.hpp"

namespace af::benchmarks {

// The grain-only benchmark scene of bench/lammps/ (in.disks2d), with its numbers:
// polydisperse disks (140 um +- 10%), areal density 0.35 kg/m^2, Hooke contacts k = 1e3 N/m with
// mass-scaled damping gamma_n = 1.4e5 1/s on pairs and walls, a body force 5e-7 N toward x = 0,
// dt = 1.5e-7 s, skin 0.2 d. "loose": a hexagonal lattice at area fraction 0.63 with random
// velocities of 0.05 m/s; "dense": the same disks compacted to ~0.87 against x = 0, at rest.
struct BenchScene {
  GrainSystem system;
  double dt = 1.5e-7;
  double box_width = 0.0, box_length = 0.0;
};

BenchScene make_bench_scene(const std::string& kind, long grains, std::uint64_t seed);

// The dense scene from the peer's own state: a LAMMPS data file written by in.dense_prep
// (`Atoms # sphere` rows: id type diameter density x y z ...), so that both codes start from the
// same disks at the same places. Velocities are the file's (zero after the prep). Throws
// std::runtime_error naming the file and line on a file it cannot read.
BenchScene read_lammps_dense(const std::string& path);

}  // namespace af::benchmarks
