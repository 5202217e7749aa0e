#pragma once
#include <cstdint>

#include "grains/grain_store.hpp"

namespace af {

struct PackingDef {
  double width = 0.0, length = 0.0;  // m
  double diameter = 140e-6;          // m, mean
  double polydispersity = 0.1;       // uniform in diameter (1 +- p)
  double area_fraction = 0.63;       // 2D
  double tolerance = 2e-3;           // worst overlap / mean diameter to stop at
  std::uint64_t seed = 1;
  int max_iterations = 5000;
};

struct PackingReport {
  std::size_t grains = 0;
  double area_fraction = 0.0;      // sum pi r^2 / (W L)
  double worst_overlap_rel = 0.0;  // / mean diameter
  int iterations = 0;
};

// A homogeneous random packing at the requested area fraction: diameters drawn uniform, one
// grain per cell of a jittered (stratified) grid in random order, so that the density has
// almost no fluctuation on scales above a few grains, then overlaps removed by Jacobi
// relaxation (each grain moves by half of each of its overlaps, walls fully) until the worst
// overlap is below the tolerance. Positions only; velocities are zero, masses are not set.
// Throws StepInterrupted (core/signal_guard.hpp) when a stop signal arrives while it relaxes.
PackingReport make_packing(const PackingDef& def, GrainStore& g);

}  // namespace af
