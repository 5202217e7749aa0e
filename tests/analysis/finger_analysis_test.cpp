#include "analysis/finger_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace af::analysis {
namespace {

constexpr double kRho0 = 0.42;
constexpr double kThreshold = 0.5 * kRho0;
constexpr double kDx = 0.42e-3;  // the gas grid: 3 grain diameters

Field2D packing(int nx, int ny) {
  return Field2D(nx, ny, kDx, kDx, kRho0);
}

void open_box(Field2D& f, int i0, int i1, int j0, int j1, double v = 0.05) {
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) f(i, j) = v;
}

// ---- Y_t ----

TEST(TipPosition, NoChannelIsZero) {
  Field2D f = packing(40, 60);
  TipRegion r = inlet_region(f, kThreshold);
  EXPECT_EQ(r.j_max, -1);
  EXPECT_EQ(r.cells, 0u);
  EXPECT_EQ(tip_position(f, kThreshold), 0.0);
  EXPECT_EQ(rows_to_tip(r), 0);
}

TEST(TipPosition, StraightChannelCellEdge) {
  Field2D f = packing(40, 60);
  open_box(f, 18, 22, 0, 25);
  TipRegion r = inlet_region(f, kThreshold, TipEdge::cell_edge);
  EXPECT_EQ(r.j_max, 24);
  EXPECT_EQ(r.cells, 4u * 25u);
  EXPECT_DOUBLE_EQ(r.tip_y, 25 * kDx);
  EXPECT_EQ(rows_to_tip(r), 25);
}

TEST(TipPosition, StraightChannelInterpolated) {
  Field2D f = packing(40, 60);
  open_box(f, 18, 22, 0, 25, 0.1);
  // Threshold crossing between the centres of rows 24 (0.1) and 25 (0.42).
  double frac = (kThreshold - 0.1) / (kRho0 - 0.1);
  EXPECT_NEAR(tip_position(f, kThreshold), (24.5 + frac) * kDx, 1e-15);
  // The farthest point is the farthest crossing over the cells of the last row.
  f(20, 25) = 0.3;
  double frac2 = (kThreshold - 0.1) / (0.3 - 0.1);
  EXPECT_NEAR(tip_position(f, kThreshold), (24.5 + frac2) * kDx, 1e-15);
}

TEST(TipPosition, InterpolatedTipIsContinuousAsACellOpens) {
  Field2D f = packing(10, 30);
  open_box(f, 4, 5, 0, 10, 0.1);
  double eps = 1e-9;
  f(4, 10) = kThreshold + eps;  // just closed
  double closed = tip_position(f, kThreshold);
  f(4, 10) = kThreshold - eps;  // just open: the region gains row 10
  double open = tip_position(f, kThreshold);
  EXPECT_EQ(inlet_region(f, kThreshold).j_max, 10);
  EXPECT_NEAR(closed, 10.5 * kDx, 1e-6 * kDx);
  EXPECT_NEAR(open, 10.5 * kDx, 1e-6 * kDx);
}

TEST(TipPosition, BranchedChannelReachesItsFarthestBranch) {
  Field2D f = packing(60, 80);
  open_box(f, 10, 13, 0, 30);   // trunk to row 29
  open_box(f, 13, 40, 15, 17);  // side branch at right angles
  open_box(f, 38, 40, 17, 52);  // which turns towards the outlet, to row 51
  open_box(f, 13, 20, 25, 26);  // a short stub that counts but is not the tip
  TipRegion r = inlet_region(f, kThreshold, TipEdge::cell_edge);
  EXPECT_EQ(r.j_max, 51);
  EXPECT_DOUBLE_EQ(r.tip_y, 52 * kDx);
  EXPECT_EQ(r.cells, 3u * 30u + 27u * 2u + 2u * 35u + 7u);
}

TEST(TipPosition, DisconnectedBlobDoesNotCount) {
  Field2D f = packing(40, 80);
  open_box(f, 5, 8, 0, 10);     // channel to row 9
  open_box(f, 20, 30, 30, 70);  // blob far ahead, not connected
  open_box(f, 8, 9, 10, 40);    // touches the channel's corner only diagonally
  TipRegion r = inlet_region(f, kThreshold, TipEdge::cell_edge);
  EXPECT_EQ(r.j_max, 9);
  EXPECT_DOUBLE_EQ(r.tip_y, 10 * kDx);
  EXPECT_EQ(r.cells, 30u);
}

TEST(TipPosition, BlobWithoutInletContactGivesZero) {
  Field2D f = packing(40, 80);
  open_box(f, 10, 20, 1, 50);  // starts one row above the inlet
  EXPECT_EQ(tip_position(f, kThreshold), 0.0);
}

TEST(TipPosition, ChannelThroughTheCellReachesL) {
  Field2D f = packing(20, 50);
  open_box(f, 3, 4, 0, 50);
  EXPECT_DOUBLE_EQ(tip_position(f, kThreshold), 50 * kDx);
  EXPECT_DOUBLE_EQ(tip_position(f, kThreshold, TipEdge::cell_edge), 50 * kDx);
}

TEST(TipPosition, NanCellsNeverJoin) {
  Field2D f = packing(20, 50);
  open_box(f, 3, 4, 0, 20);
  f(3, 10) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(inlet_region(f, kThreshold).j_max, 9);
}

TEST(TipPosition, LongSerpentineDoesNotOverflowTheStack) {
  // A one-cell-wide snake through a 1000 x 1000 field: a million-step path for a recursive fill.
  const int n = 1000;
  Field2D f = packing(n, n);
  for (int j = 0; j < n; j += 2) {
    open_box(f, 0, n, j, j + 1);
    if (j + 2 < n) {
      int i = (j / 2) % 2 == 0 ? n - 1 : 0;
      f(i, j + 1) = 0.05;
    }
  }
  TipRegion r = inlet_region(f, kThreshold, TipEdge::cell_edge);
  EXPECT_EQ(r.j_max, n - 2);
  EXPECT_EQ(r.cells, static_cast<std::size_t>(n / 2) * n + (n / 2 - 1));
}

// ---- <k> ----

// Stripes along y, sinusoidal along x with `periods` periods across the cell (any real number).
Field2D stripes(int nx, int ny, double periods, double phase_per_row = 0.0) {
  Field2D f(nx, ny, kDx, kDx);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double x = (i + 0.5) * kDx;
      f(i, j) = kRho0 +
                0.1 * std::cos(2 * std::numbers::pi * periods * x / (nx * kDx) + phase_per_row * j);
    }
  return f;
}

struct StripeCase {
  int nx;
  double periods;
};

class StripeSpectrum : public ::testing::TestWithParam<StripeCase> {};

TEST_P(StripeSpectrum, KMeanWithinOneBinOfTheStripes) {
  const auto [nx, periods] = GetParam();
  Field2D f = stripes(nx, 30, periods, 0.37);
  FingerSpectrum spec(nx);
  const double bin = 2 * std::numbers::pi / (nx * kDx);
  const double k0 = periods * bin;  // 2 pi / lambda
  double k = spec.k_mean(f, 0, f.ny);
  EXPECT_NEAR(k, k0, bin) << "nx " << nx << ", " << periods << " periods";
}

INSTANTIATE_TEST_SUITE_P(Wavelengths, StripeSpectrum,
                         ::testing::Values(StripeCase{128, 4.0}, StripeCase{128, 16.0},
                                           StripeCase{128, 10.37}, StripeCase{166, 7.5},
                                           StripeCase{166, 23.2}, StripeCase{166, 3.3},
                                           StripeCase{201, 12.71}, StripeCase{201, 40.5},
                                           StripeCase{256, 61.0}));

TEST(FingerSpectrum, IntegerPeriodsGiveTheExactWavenumber) {
  FingerSpectrum spec(128);
  Field2D f = stripes(128, 10, 9.0);
  const double bin = 2 * std::numbers::pi / (128 * kDx);
  EXPECT_NEAR(spec.k_mean(f, 0, 10), 9.0 * bin, 1e-9 * bin);
}

TEST(FingerSpectrum, OnlyTheGivenRowsCount) {
  const int nx = 166;
  Field2D f = stripes(nx, 60, 5.0);
  Field2D fine = stripes(nx, 60, 30.0);
  for (int j = 20; j < 60; ++j)
    for (int i = 0; i < nx; ++i) f(i, j) = fine(i, j);
  FingerSpectrum spec(nx);
  const double bin = 2 * std::numbers::pi / (nx * kDx);
  EXPECT_NEAR(spec.k_mean(f, 0, 20), 5.0 * bin, 1e-9 * bin);
  EXPECT_NEAR(spec.k_mean(f, 20, 60), 30.0 * bin, 1e-9 * bin);
  // Both: equal amplitudes give equal power per row, so <k> weighs each wavenumber by its rows.
  double both = spec.k_mean(f, 0, 60);
  EXPECT_NEAR(both, (20 * 5.0 + 40 * 30.0) / 60.0 * bin, 1e-9 * bin);
}

// Fingers of spacing lambda and width w (square pulses, density 0 inside, rho0 outside): the
// peak stays at 2 pi / lambda whatever the width, while <k> climbs with the harmonics of narrow
// fingers, which is why the two are reported side by side (issue J: <k> mixes spacing and width).
TEST(FingerSpectrum, PeakFollowsTheSpacingWhileTheMeanFollowsTheWidth) {
  const int nx = 240, ny = 12, fingers = 8;  // spacing 30 cells
  FingerSpectrum spec(nx);
  const double bin = 2 * std::numbers::pi / (nx * kDx);
  double previous_mean = 0.0;
  for (int width : {15, 9, 5, 3}) {  // cells, wide to narrow
    Field2D f(nx, ny, kDx, kDx, kRho0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (i % (nx / fingers) < width) f(i, j) = 0.0;
    const FingerSpectrum::Stats s = spec.stats(f, 0, ny);
    EXPECT_NEAR(s.k_peak, fingers * bin, 1e-9 * bin) << "width " << width;
    EXPECT_EQ(s.k_mean, spec.k_mean(f, 0, ny));
    EXPECT_GT(s.k_mean, previous_mean) << "width " << width;  // narrower: more harmonic power
    previous_mean = s.k_mean;
  }
  EXPECT_GT(previous_mean, 2.0 * fingers * bin);  // narrow fingers: <k> far above the spacing's
  // Two spacings in two bands of rows, the finer one with more rows: the peak is its k.
  Field2D f(nx, 30, kDx, kDx, kRho0);
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < nx; ++i)
      if (i % (j < 10 ? 60 : 20) < 6) f(i, j) = 0.0;
  EXPECT_NEAR(spec.stats(f, 0, 30).k_peak, 12 * bin, 1e-9 * bin);
  EXPECT_NEAR(spec.stats(f, 0, 10).k_peak, 4 * bin, 1e-9 * bin);
  Field2D flat(nx, 4, kDx, kDx, kRho0);
  EXPECT_EQ(spec.stats(flat, 0, 4).k_peak, 0.0);
}

TEST(FingerSpectrum, NoVariationGivesZero) {
  FingerSpectrum spec(64);
  Field2D flat(64, 10, kDx, kDx, kRho0);
  EXPECT_EQ(spec.k_mean(flat, 0, 10), 0.0);
  Field2D f = stripes(64, 10, 4.0);
  EXPECT_EQ(spec.k_mean(f, 5, 5), 0.0);    // empty range
  EXPECT_EQ(spec.k_mean(f, 20, 30), 0.0);  // beyond the field
  EXPECT_GT(spec.k_mean(f, -5, 3), 0.0);   // clamped to the field
}

TEST(FingerSpectrum, PlanIsReusedWithTheSameBits) {
  Field2D a = stripes(100, 20, 6.3, 0.1);
  Field2D b = stripes(100, 20, 17.9, 0.2);
  FingerSpectrum s1(100), s2(100);
  double ka = s1.k_mean(a, 0, 20);
  double kb = s1.k_mean(b, 0, 20);
  EXPECT_NE(ka, kb);
  EXPECT_EQ(s1.k_mean(a, 0, 20), ka);
  EXPECT_EQ(s2.k_mean(a, 0, 20), ka);
  EXPECT_EQ(s2.k_mean(b, 0, 20), kb);
}

TEST(FingerSpectrum, RowWithNanIsLeftOut) {
  Field2D f = stripes(64, 10, 8.0);
  f(3, 4) = std::numeric_limits<double>::quiet_NaN();
  FingerSpectrum spec(64);
  const double bin = 2 * std::numbers::pi / (64 * kDx);
  EXPECT_NEAR(spec.k_mean(f, 0, 10), 8.0 * bin, 1e-9 * bin);
}

TEST(FingerSpectrum, WrongWidthThrows) {
  FingerSpectrum spec(64);
  Field2D f(65, 4, kDx, kDx, kRho0);
  EXPECT_THROW(spec.k_mean(f, 0, 4), std::invalid_argument);
  EXPECT_THROW(FingerSpectrum(1), std::invalid_argument);
}

TEST(FingerSpectrum, NyquistStripesCountOnce) {
  // Alternating cells: all power at m = nx/2, k = pi / dx.
  Field2D f(32, 4, kDx, kDx);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 32; ++i) f(i, j) = i % 2 ? 0.3 : 0.5;
  FingerSpectrum spec(32);
  EXPECT_NEAR(spec.k_mean(f, 0, 4), std::numbers::pi / kDx, 1e-9 / kDx);
}

// ---- fingers across a band of rows ----

// Three fingers of 2, 3 and 4 cells from an open gap at the inlet, and a pore that is not
// connected to the inlet: the outer half of the region crosses the three fingers only.
TEST(FingerRows, CountsTheFingersAndTheirMeanWidthOutsideTheInletGap) {
  Field2D f = packing(40, 60);
  open_box(f, 0, 40, 0, 5);     // the open gap at the inlet
  open_box(f, 5, 7, 5, 30);     // 2 cells wide, to row 29
  open_box(f, 15, 18, 5, 30);   // 3 cells
  open_box(f, 28, 32, 5, 30);   // 4 cells
  open_box(f, 36, 38, 18, 24);  // a pore: not connected
  const TipRegion r = inlet_region(f, kThreshold, TipEdge::cell_edge);
  ASSERT_EQ(r.j_max, 29);
  const FingerRows band = finger_rows_outer_half(r, f);
  EXPECT_EQ(band.count, 3.0);
  EXPECT_NEAR(band.width, 3.0 * kDx, 1e-15);
  EXPECT_GT(band.rows, 5);
  // The inlet gap alone: one finger the width of the cell.
  const FingerRows gap = finger_rows(r, f.nx, f.dx, 0, 5);
  EXPECT_EQ(gap.count, 1.0);
  EXPECT_NEAR(gap.width, 40 * kDx, 1e-15);
  // No region: nothing.
  const FingerRows none = finger_rows_outer_half(inlet_region(packing(10, 10), kThreshold), f);
  EXPECT_EQ(none.rows, 0);
  EXPECT_EQ(none.count, 0.0);
}

// A finger that branches in two halfway counts as one below the branch and two above it.
TEST(FingerRows, ABranchCountsAsTwoFingersBeyondIt) {
  Field2D f = packing(30, 40);
  open_box(f, 10, 14, 0, 20);
  open_box(f, 6, 18, 20, 21);
  open_box(f, 6, 8, 20, 36);
  open_box(f, 16, 18, 20, 36);
  const TipRegion r = inlet_region(f, kThreshold, TipEdge::cell_edge);
  EXPECT_EQ(finger_rows(r, f.nx, f.dx, 5, 15).count, 1.0);
  EXPECT_EQ(finger_rows(r, f.nx, f.dx, 25, 35).count, 2.0);
  EXPECT_NEAR(finger_rows(r, f.nx, f.dx, 25, 35).width, 2 * kDx, 1e-15);
}

}  // namespace
}  // namespace af::analysis
