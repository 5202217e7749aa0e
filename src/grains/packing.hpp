#pragma once
#include <cstdint>

#include "grains/grain_store.hpp"
#include "grains/walls.hpp"

namespace af {

struct PackingDef {
  double width = 0.0, length = 0.0;  // m, the box the cell list covers
  // The domain to fill, when it is not the box: its walls (grains/walls.hpp) and its area (m^2).
  // area = 0: the box W x L with its four walls (the channel).
  Walls walls;
  double area = 0.0;
  double diameter = 140e-6;     // m, mean
  double polydispersity = 0.1;  // uniform in diameter (1 +- p)
  double area_fraction = 0.63;  // 2D
  double tolerance = 2e-3;      // worst overlap / mean diameter to stop at
  std::uint64_t seed = 1;
  int max_iterations = 5000;
};

struct PackingReport {
  std::size_t grains = 0;
  double area_fraction = 0.0;      // sum pi r^2 / (W L, or the domain's area)
  double worst_overlap_rel = 0.0;  // / mean diameter
  int iterations = 0;
};

// A homogeneous random packing at the requested area fraction: diameters drawn uniform, one
// grain per cell of a jittered (stratified) grid in random order (in a domain that is not the
// box, the grid's cells whose centre is in it, and a point outside it moved to that centre),
// so that the density has
// almost no fluctuation on scales above a few grains, then overlaps removed by Jacobi
// relaxation (each grain moves by half of each of its overlaps, walls fully) until the worst
// overlap is below the tolerance. Positions only; velocities are zero, masses are not set.
// Throws StepInterrupted (core/signal_guard.hpp) when a stop signal arrives while it relaxes.
PackingReport make_packing(const PackingDef& def, GrainStore& g);

}  // namespace af
