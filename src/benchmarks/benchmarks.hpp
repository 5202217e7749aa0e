#pragma once
// benchmarks/ may include core/, grains/, gas/, coupling/, scene/, io/, analysis/, run/ and its
// own headers; never app/. The timing benchmarks of `aerofrac bench` (bench/RESULTS.md): each
// runs its scene and returns the JSON line the command prints. Timing only: no benchmark is a
// test (the tests in tests/ assert results; these measure speed).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace af::benchmarks {

// The grain-only scene of the LAMMPS peer (bench/lammps/in.disks2d): "loose" or "dense", or the
// peer's own dense state from its data file (`data`, with scene "dense").
struct GrainsBench {
  std::string scene = "dense";
  long grains = 200000;
  long steps = 2000;
  long warmup = 200;
  std::string data;
};
nlohmann::ordered_json bench_grains(const GrainsBench& b);

// The explicit gas stencil against a STREAM triad measured in the same run, and the implicit
// solve's time, on an n x n grid (167: the paper grid); medians of `repeats`.
struct GasBench {
  int cells = 167;
  int repeats = 5;
};
nlohmann::ordered_json bench_gas(const GasBench& b);

// The coupled step's time split on a scene (default: the paper scene's numbers, 200,000
// grains), after 100 steps that let the gap open.
struct CoupledBench {
  std::string scene;  // a scene file; empty: the paper scene's numbers
  std::vector<std::string> sets;
  long steps = 200;
};
nlohmann::ordered_json bench_coupled(const CoupledBench& b);

// The late phase of the paper run, reproducibly: the run is made once up to `start` into `cache`
// (its checkpoint.bin; an interrupted making is continued), and the timing resumes a copy of it
// through the run loop's --resume, so the state is bitwise the one a longer run has there.
struct LateBench {
  std::string scene;
  std::vector<std::string> sets;
  std::filesystem::path cache = "build/late-cache/PI200kPa_2ms";
  double start = 2e-3;  // s
  long steps = 200;
  int threads = 0;
};
nlohmann::ordered_json bench_late(const LateBench& b);

}  // namespace af::benchmarks
