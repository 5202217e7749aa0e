// The radial cell's pattern measures on shapes whose answers are known: a disk, a line and
// Sierpinski's carpet and triangle for the two fractal dimensions (2, 1, log 8 / log 3 = 1.893,
// log 3 / log 2 = 1.585), a star of k arms for the finger count and width on circles, an
// invaded disk of known radius for R_t, and a compacted ring of known radius ahead of it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "analysis/radial_pattern.hpp"

namespace af::analysis {
namespace {

using Image = std::vector<std::uint8_t>;

Image disk(int n, double radius) {
  Image im(static_cast<std::size_t>(n) * n, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      im[static_cast<std::size_t>(j) * n + i] =
          std::hypot(i + 0.5 - 0.5 * n, j + 0.5 - 0.5 * n) < radius;
  return im;
}

// Sierpinski's carpet of 3^levels cells a side: a cell is removed where any base-3 digit pair
// of (i, j) is (1, 1).
Image carpet(int levels) {
  int n = 1;
  for (int k = 0; k < levels; ++k) n *= 3;
  Image im(static_cast<std::size_t>(n) * n, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      bool keep = true;
      for (int a = i, b = j; a > 0 || b > 0; a /= 3, b /= 3)
        keep = keep && !(a % 3 == 1 && b % 3 == 1);
      im[static_cast<std::size_t>(j) * n + i] = keep;
    }
  return im;
}

// Sierpinski's triangle (Pascal's triangle mod 2) of 2^levels cells a side, from the corner.
Image triangle(int levels) {
  const int n = 1 << levels;
  Image im(static_cast<std::size_t>(n) * n, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) im[static_cast<std::size_t>(j) * n + i] = (i & j) == 0;
  return im;
}

TEST(RadialPattern, BoxCountingGivesTheKnownDimensions) {
  // A disk's boundary adds boxes at every size: close to 2 over small boxes only (1.97 here).
  EXPECT_NEAR(box_counting(disk(512, 250), 512, 512, {1, 2, 4, 8}).value, 2.0, 0.05);
  Image line(512 * 512, 0);
  for (int i = 0; i < 512; ++i) line[static_cast<std::size_t>(256) * 512 + i] = 1;
  EXPECT_NEAR(box_counting(line, 512, 512, {1, 2, 4, 8, 16, 32}).value, 1.0, 1e-9);
  EXPECT_NEAR(box_counting(carpet(6), 729, 729, {1, 3, 9, 27, 81}).value,
              std::log(8.0) / std::log(3.0), 1e-9);
  EXPECT_NEAR(box_counting(triangle(9), 512, 512, {1, 2, 4, 8, 16, 32}).value,
              std::log(3.0) / std::log(2.0), 1e-9);
}

TEST(RadialPattern, MassRadiusGivesTheKnownDimensions) {
  const std::vector<double> radii = {8, 16, 32, 64, 128};
  EXPECT_NEAR(mass_radius(disk(512, 250), 512, 512, 256, 256, radii).value, 2.0, 0.02);
  Image line(512 * 512, 0);
  for (int i = 0; i < 512; ++i) line[static_cast<std::size_t>(256) * 512 + i] = 1;
  EXPECT_NEAR(mass_radius(line, 512, 512, 256, 256.5, radii).value, 1.0, 0.02);
  // About the triangle's corner: M(2^k) = 3^k, the dimension log 3 / log 2.
  EXPECT_NEAR(mass_radius(triangle(9), 512, 512, 0, 0, radii).value, std::log(3.0) / std::log(2.0),
              0.06);
}

// A field of `n` cells over 2R with solid fraction 0.6 except for k straight arms of half-width
// `w` from the hole to radius `reach`, and (optionally) a compacted ring of 0.75 out to `ring`.
Field2D star(int n, double R, int k, double w, double reach, double ring) {
  const double h = 2.0 * R / n;
  Field2D f(n, n, h, h, 0.6);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * h - R, y = (j + 0.5) * h - R, r = std::hypot(x, y);
      const double a = std::atan2(y, x);
      for (int m = 0; m < k; ++m) {
        const double am = 2.0 * M_PI * m / k;
        // Distance from the arm's axis, on the arm's side of the centre.
        const double along = x * std::cos(am) + y * std::sin(am);
        const double across = std::abs(-x * std::sin(am) + y * std::cos(am));
        if (along > 0.0 && across < w && r < reach) f(i, j) = 0.05;
      }
      if (r < 0.3 * reach) f(i, j) = 0.05;  // the open cavity at the hole
      (void)a;
      if (ring > 0.0 && r >= reach && r < ring && f(i, j) > 0.5) f(i, j) = 0.75;
    }
  return f;
}

TEST(RadialPattern, TheTipTheFingersOnCirclesAndTheCompactedRing) {
  const double R = 0.01, hole = 0.001;
  const RadialFrame frame{R, R, hole, R};
  const Field2D f = star(400, R, 6, 2e-4, 0.006, 0.008);
  const RadialRegion reg = hole_region(f, frame, 0.3);
  // The arms end at 6 mm from the centre, the cell centres within half a cell of it.
  EXPECT_NEAR(reg.tip_radius, 0.006 - hole, 0.5 * f.dx * std::sqrt(2.0));
  // Six fingers of width 2 w (4e-4 m) where the arms are apart.
  const CircleCrossing c = fingers_on_circle(reg, f, frame, 0.0045);
  EXPECT_EQ(c.count, 6.0);
  EXPECT_NEAR(c.width, 4e-4, 0.5e-4);
  // Inside the cavity: one closed ring, no gap; beyond the tips: nothing.
  EXPECT_EQ(fingers_on_circle(reg, f, frame, 0.0015).count, 0.0);
  EXPECT_NEAR(fingers_on_circle(reg, f, frame, 0.0015).width, 2.0 * M_PI * 0.0015, 1e-12);
  EXPECT_EQ(fingers_on_circle(reg, f, frame, 0.007).count, 0.0);
  EXPECT_EQ(fingers_on_circle(reg, f, frame, 0.007).width, 0.0);
  // The compacted ring ends at 8 mm (one ring width of slack), and without it at the tip.
  EXPECT_NEAR(compacted_radius(f, frame, reg, 0.65), 0.008, 2.0 * f.dx);
  // A compacted ring beyond an uncompacted gap is not the annulus.
  Field2D gap = f;
  for (int j = 0; j < gap.ny; ++j)
    for (int i = 0; i < gap.nx; ++i) {
      const double r = frame.r(gap, i, j);
      if (r > 0.0066 && r < 0.007 && gap(i, j) > 0.5) gap(i, j) = 0.6;
    }
  EXPECT_NEAR(compacted_radius(gap, frame, reg, 0.65), 0.0066, 2.0 * f.dx);
  const Field2D plain = star(400, R, 6, 2e-4, 0.006, 0.0);
  EXPECT_NEAR(compacted_radius(plain, frame, hole_region(plain, frame, 0.3), 0.65),
              hole + reg.tip_radius, 1e-12);
  // A region cut from the hole (a low-density pocket beyond the tips) is not the pattern.
  Field2D pocket = f;
  pocket(390, 200) = 0.0;
  EXPECT_EQ(hole_region(pocket, frame, 0.3).cells, reg.cells);
}

// What the metrics table reports of a state: the six-armed star's tip, fingers and width on the
// outer half's circles, its dimensions between a line's and a disk's; a compact disk has no
// fingers and dimension 2; a pattern still in the hole's cells has no dimension yet.
TEST(RadialPattern, TheMeasuresOfAStateForTheMetricsTable) {
  const double R = 0.01, hole = 0.001;
  const RadialFrame frame{R, R, hole, R};
  const Field2D f = star(400, R, 6, 2e-4, 0.006, 0.008);
  const RadialMeasures m = measure_radial(f, frame, 0.3, 0.65);
  EXPECT_NEAR(m.tip_radius, 0.006 - hole, std::hypot(f.dx, f.dy));
  EXPECT_NEAR(m.finger_count, 6.0, 1e-9);
  EXPECT_NEAR(m.finger_width, 4e-4, 2.0 * f.dx);
  EXPECT_NEAR(m.compacted_radius, 0.008, 2.0 * f.dx);
  // Thin arms off a compact cavity: below a disk's dimension both ways (mass-radius from the
  // cavity's edge, where the arms add mass only linearly, even below 1).
  EXPECT_GT(m.dimension_box, 1.0);
  EXPECT_LT(m.dimension_box, 1.9);
  EXPECT_GT(m.dimension_mass, 0.5);
  EXPECT_LT(m.dimension_mass, 1.5);
  // The cavity and the arms' cells, counted.
  double cells = 0.0;
  const RadialRegion reg = hole_region(f, frame, 0.3);
  for (std::uint8_t c : reg.in) cells += c;
  EXPECT_NEAR(m.invaded_area, cells * f.dx * f.dy, 1e-18);

  Field2D disk(400, 400, 2.0 * R / 400, 2.0 * R / 400, 0.6);
  for (int j = 0; j < disk.ny; ++j)
    for (int i = 0; i < disk.nx; ++i)
      if (frame.r(disk, i, j) < 0.007) disk(i, j) = 0.05;
  const RadialMeasures d = measure_radial(disk, frame, 0.3, 0.65);
  EXPECT_EQ(d.finger_count, 0.0);
  EXPECT_TRUE(std::isnan(d.finger_width));
  EXPECT_NEAR(d.dimension_box, 2.0, 0.06);
  EXPECT_NEAR(d.dimension_mass, 2.0, 0.05);

  Field2D fresh(400, 400, 2.0 * R / 400, 2.0 * R / 400, 0.6);
  const RadialMeasures z = measure_radial(fresh, frame, 0.3, 0.65);
  EXPECT_EQ(z.tip_radius, 0.0);
  EXPECT_TRUE(std::isnan(z.finger_count));
  EXPECT_TRUE(std::isnan(z.dimension_box));
  EXPECT_TRUE(std::isnan(z.dimension_mass));
}

}  // namespace
}  // namespace af::analysis
