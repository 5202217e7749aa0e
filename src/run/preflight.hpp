#pragma once
#include <cstdint>
#include <string>

#include "setup/setup.hpp"

namespace af::run {

// What a run of a scene will hold in memory at its peak (bytes), by part. The per-grain and
// per-cell figures are measured (peak resident size of runs at 16k and 65k grains, and on
// grids of 9k and 82k cells, explicit and implicit), rounded up by about 10%: the grain store,
// neighbour lists, deposit bins and the watchdog's and the checkpoint's copies of the state.
struct MemoryEstimate {
  double grains = 0, grid = 0, renderer = 0, base = 0;
  double resident() const { return grains + grid + renderer + base; }
  // Address space: the renderer (llvmpipe) and the thread stacks map far more than they touch;
  // measured under `ulimit -v`: a tiny scene needs about 400 MB with frames, 150 MB without.
  double address_space() const;
  bool render = false;
};
MemoryEstimate estimate_memory(const SceneSetup& setup);

// What this process may still use: MemAvailable of /proc/meminfo, and the address-space limit
// (RLIMIT_AS, `ulimit -v`) less nothing (the run has not allocated yet). 0 where unknown.
struct MemoryLimits {
  double available = 0;      // bytes, 0 = unknown
  double address_space = 0;  // bytes, 0 = unlimited
};
MemoryLimits memory_limits();

// Checks that a scene can run here before anything is written: its peak memory against what
// the machine has, and (with frames) that the cell fits a frame layout. Throws af::SceneError
// with what it needs and what there is.
void preflight(const SceneSetup& setup, const MemoryLimits& limits = memory_limits());

}  // namespace af::run
