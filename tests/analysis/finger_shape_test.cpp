#include "analysis/finger_shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace af::analysis {
namespace {

// Drawn shapes with known answers, on a mask of nx x ny cells (j = 0 is the inlet row).
struct Mask {
  int nx, ny;
  std::vector<std::uint8_t> m;
  Mask(int nx_, int ny_) : nx(nx_), ny(ny_), m(static_cast<std::size_t>(nx_) * ny_, 0) {}
  void box(int i0, int i1, int j0, int j1, std::uint8_t v = 1) {
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) m[static_cast<std::size_t>(j) * nx + i] = v;
  }
  // A bar of width w along the segment (x0, y0) -> (x1, y1), in cells.
  void bar(double x0, double y0, double x1, double y1, double w) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double px = i + 0.5 - x0, py = j + 0.5 - y0, ex = x1 - x0, ey = y1 - y0;
        const double t = std::clamp((px * ex + py * ey) / (ex * ex + ey * ey), 0.0, 1.0);
        if (std::hypot(px - t * ex, py - t * ey) <= 0.5 * w)
          m[static_cast<std::size_t>(j) * nx + i] = 1;
      }
  }
  Mask transposed() const {
    Mask t(ny, nx);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        t.m[static_cast<std::size_t>(i) * ny + j] = m[static_cast<std::size_t>(j) * nx + i];
    return t;
  }
  Mask mirrored() const {
    Mask t(nx, ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        t.m[static_cast<std::size_t>(j) * nx + (nx - 1 - i)] =
            m[static_cast<std::size_t>(j) * nx + i];
    return t;
  }
};

int skeleton_junctions(Mask s, double prune = 0.0) {
  thin(s.m, s.nx, s.ny);
  if (prune > 0.0) prune_spurs(s.m, s.nx, s.ny, prune);
  return junctions(s.m, s.nx, s.ny, 0);
}

double skeleton_cells_length(Mask s) {
  thin(s.m, s.nx, s.ny);
  return skeleton_length(s.m, s.nx, s.ny, 1.0, 1.0, 0);
}

TEST(FingerShape, GapRowsCountTheMostlyOpenRowsFromTheInlet) {
  Mask s(40, 30);
  s.box(0, 40, 0, 6);    // six open rows
  s.box(0, 20, 6, 7);    // exactly half open: still the gap
  s.box(0, 19, 7, 8);    // under half: the gap ends
  s.box(0, 40, 10, 12);  // open again further out: not part of the gap
  EXPECT_EQ(gap_rows(s.m, s.nx, s.ny), 7);
  Mask none(40, 30);
  none.box(0, 10, 0, 30);
  EXPECT_EQ(gap_rows(none.m, none.nx, none.ny), 0);
}

TEST(FingerShape, AStraightBarIsOneLineWithoutJunctions) {
  Mask s(40, 80);
  s.box(18, 23, 5, 65);  // 5 cells wide, 60 long
  Mask t = s;
  thin(t.m, t.nx, t.ny);
  // One cell wide: no cell of the skeleton has a set neighbour left and right at once.
  for (int j = 0; j < t.ny; ++j) {
    int set = 0;
    for (int i = 0; i < t.nx; ++i) set += t.m[static_cast<std::size_t>(j) * t.nx + i];
    EXPECT_LE(set, 1) << "row " << j;
  }
  EXPECT_EQ(skeleton_junctions(s), 0);
  // Thinning eats about half the width at each end.
  EXPECT_NEAR(skeleton_cells_length(s), 55.0, 3.0);
  // A diagonal bar: links of sqrt 2, not counted twice where a corner joins them.
  Mask d(80, 80);
  d.bar(10, 10, 70, 70, 5);
  EXPECT_NEAR(skeleton_cells_length(d), 60.0 * std::sqrt(2.0), 6.0);
  EXPECT_EQ(skeleton_junctions(d), 0);
}

TEST(FingerShape, ATIsOneJunctionAnHTwoAndACombOnePerTooth) {
  Mask t(60, 60);
  t.box(28, 33, 5, 40);   // stem
  t.box(10, 51, 40, 45);  // bar across its top
  EXPECT_EQ(skeleton_junctions(t), 1);
  // Any orientation: the count does not come from the scan's direction.
  EXPECT_EQ(skeleton_junctions(t.transposed()), 1);
  EXPECT_EQ(skeleton_junctions(t.mirrored()), 1);

  Mask h(60, 60);
  h.box(10, 15, 5, 55);
  h.box(45, 50, 5, 55);
  h.box(15, 45, 28, 33);
  EXPECT_EQ(skeleton_junctions(h), 2);

  Mask comb(100, 60);
  comb.box(5, 95, 10, 15);  // the spine
  for (int tooth : {20, 35, 50, 65, 80}) comb.box(tooth - 2, tooth + 3, 15, 45);
  EXPECT_EQ(skeleton_junctions(comb), 5);
  EXPECT_EQ(skeleton_junctions(comb.transposed()), 5);
}

TEST(FingerShape, SpursOfARoughEdgeArePrunedRealBranchesKept) {
  Mask s(40, 80);
  s.box(16, 22, 5, 70);  // 6 wide
  // Bumps 3 cells out and 3 along on both edges, every 8 rows.
  for (int j = 10; j < 65; j += 8) s.box(13, 16, j, j + 3), s.box(22, 25, j + 4, j + 7);
  const int raw = skeleton_junctions(s);
  EXPECT_GT(raw, 0);  // the bumps do make junctions unpruned
  EXPECT_EQ(skeleton_junctions(s, 6.0), 0) << "unpruned: " << raw;
  // A side branch reaching 12 cells beyond the finger's edge survives the same pruning.
  Mask b = s;
  b.box(22, 36, 40, 45);
  EXPECT_EQ(skeleton_junctions(b, 6.0), 1);
}

TEST(FingerShape, SmallHolesAreFilledLargeOnesAndTheOutsideKept) {
  Mask s(40, 40);
  s.box(5, 35, 5, 35);
  s.box(10, 12, 10, 12, 0);  // 4 cells: loose grains in a channel
  s.box(20, 30, 20, 30, 0);  // 100 cells: a column the gas went round
  Mask f = s;
  fill_small_holes(f.m, f.nx, f.ny, 9);
  EXPECT_EQ(f.m[static_cast<std::size_t>(10) * 40 + 10], 1);
  EXPECT_EQ(f.m[static_cast<std::size_t>(25) * 40 + 25], 0);
  EXPECT_EQ(f.m[0], 0);  // the clear border region touches the edge: never filled
  // The loop round the small hole would have made two junctions.
  Mask channel(40, 60);
  channel.box(15, 25, 0, 50);
  channel.box(19, 21, 20, 22, 0);
  EXPECT_GE(skeleton_junctions(channel), 2);
  Mask filled = channel;
  fill_small_holes(filled.m, filled.nx, filled.ny, 9);
  EXPECT_EQ(skeleton_junctions(filled), 0);
}

// The whole measure on a drawn run: a gap of 10 rows across the cell, four fingers 5 cells wide
// rising from it, one of them with a side branch at right angles and one with loose grains.
TEST(FingerShape, ADrawnRegionGivesItsGapFingersAndBranches) {
  const int nx = 100, ny = 100;
  const double dx = 0.5e-3, dy = 0.5e-3;
  Mask s(nx, ny);
  s.box(0, nx, 0, 10);
  for (int x : {15, 40, 65, 85}) s.box(x - 2, x + 3, 10, 70);
  s.box(43, 58, 45, 50);     // the side branch of the second finger, 13 cells beyond its edge
  s.box(65, 67, 30, 32, 0);  // loose grains inside the third finger
  TipRegion r;
  r.j_max = 69;
  r.in = s.m;
  const FingerShape f = finger_shape(r, nx, dx, dy, 5 * dx);
  EXPECT_DOUBLE_EQ(f.gap_depth, 10 * dy);
  EXPECT_EQ(f.branch_points, 1);
  // Four fingers 60 rows long beyond the gap (less the ends thinning eats), plus the branch.
  EXPECT_NEAR(f.finger_length, (4 * 60 + 13) * dx, 16 * dx);
  // Without the branch: none.
  Mask straight = s;
  straight.box(43, 58, 45, 50, 0);
  straight.box(38, 43, 45, 50);
  r.in = straight.m;
  EXPECT_EQ(finger_shape(r, nx, dx, dy, 5 * dx).branch_points, 0);
  // An empty region measures nothing.
  EXPECT_EQ(finger_shape(TipRegion{}, nx, dx, dy, 0.0).finger_length, 0.0);
}

}  // namespace
}  // namespace af::analysis
