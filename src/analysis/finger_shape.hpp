#pragma once
// analysis/ may include core/ and its own headers only.
#include <cstdint>
#include <vector>

#include "analysis/finger_analysis.hpp"

namespace af::analysis {

// The shape of the inlet-connected region beyond its counts: how much of it is the open gap the
// gas blows between the inlet and the packing, and how often its fingers branch.
//
// Why the gap: a packing pushed off the inlet as a block (the 50 kPa run of the paper's cell)
// opens a region that is mostly a gap spanning the cell, with lobes ahead of it; a fingering
// packing opens thin channels that leave most of every row closed. gap_depth / tip_y tells the
// two apart (docs/regimes.md gives the rule and the runs behind it).
//
// Why a skeleton: a side branch is a junction of the region's centre lines. The region is first
// cleaned of what is not a branch (holes of loose grains inside a channel, which would make
// loops; spurs of a rough edge, which would make junctions), then thinned to lines one cell wide.
struct FingerShape {
  double gap_depth = 0.0;      // m: the rows from the inlet of which at least half is region
  double finger_length = 0.0;  // m: skeleton length beyond the gap (the fingers' centre lines)
  int branch_points = 0;       // junctions of the skeleton more than a finger width beyond the gap
};

// The building blocks, on row-major masks of nx x ny cells (1 set, 0 clear); exposed for tests.
// Rows from j = 0 in which at least half the cells are set, counted until the first that is not.
int gap_rows(const std::vector<std::uint8_t>& mask, int nx, int ny);
// Sets the clear 4-connected components that touch no edge of the grid and have at most
// max_cells cells: the closed islands inside the region (loose grains in a channel).
void fill_small_holes(std::vector<std::uint8_t>& mask, int nx, int ny, long max_cells);
// Zhang-Suen thinning (Zhang and Suen, CACM 27, 236 (1984)): 8-connected lines one cell wide.
// The grid's edge counts as clear.
void thin(std::vector<std::uint8_t>& mask, int nx, int ny);
// Removes the spurs of a skeleton: paths from an end point to a junction shorter than max_len
// (in cells, a diagonal step sqrt 2). The junction stays. All spurs are found on the skeleton
// as given and removed together, so the result does not depend on the order of the scan.
void prune_spurs(std::vector<std::uint8_t>& skeleton, int nx, int ny, double max_len);
// Junctions (cells whose ring of 8 neighbours changes from clear to set at least 3 times) in
// rows [j_begin, ny), 8-adjacent junction cells counted as one.
int junctions(const std::vector<std::uint8_t>& skeleton, int nx, int ny, int j_begin);
// Length (m) of the skeleton's links between cells of rows >= j_begin: axial links dx or dy,
// a diagonal link sqrt(dx^2 + dy^2) unless an axial path of two links joins the same cells.
double skeleton_length(const std::vector<std::uint8_t>& skeleton, int nx, int ny, double dx,
                       double dy, int j_begin);

// All of it for one region: holes up to (finger_width / dx)^2 cells filled, spurs shorter than a
// finger width pruned, junctions counted from a finger width beyond the gap. finger_width is the
// run's own (FingerRows::width); with none (0), one cell.
FingerShape finger_shape(const TipRegion& region, int nx, double dx, double dy,
                         double finger_width);

}  // namespace af::analysis
