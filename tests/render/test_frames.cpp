// Frames through the whole pipeline (OSMesa, shaders, readback, decoration, PNG), checked by
// pixels at places the layout names.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <vector>

#include "core/field2d.hpp"
#include "render/colormap.hpp"
#include "render/frame_decor.hpp"
#include "render/frame_series.hpp"
#include "render/layout.hpp"
#include "test_util.hpp"

namespace af::render {
namespace {

using test::colour_diff;
using test::dark_pixels;
using test::fresh_dir;
using test::golden_diff;
using test::GoldenDiff;
using test::load;
using test::mean_grey;

struct Grains {
  std::vector<double> x, y, r;
  GrainsView view() const { return {x, y, r}; }
  void add(double gx, double gy, double gr) { x.push_back(gx), y.push_back(gy), r.push_back(gr); }
};

// A linear ramp in y, high at the inlet: cell j holds 1 - y_j / L at its centre y_j.
Field2D ramp(int nx, int ny, double w, double l, double lo = 0.0, double hi = 1.0) {
  Field2D f(nx, ny, w / nx, l / ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) f(i, j) = hi + (lo - hi) * (j + 0.5) / ny;
  return f;
}

FrameInput input(double w, double l, const Grains& g, const Field2D* p) {
  FrameInput in;
  in.width_m = w;
  in.length_m = l;
  in.time_s = 0.0125;
  in.injection_pressure = 2.0e5;
  in.grains = g.view();
  in.pressure_norm = p;
  return in;
}

TEST(Frames, PressureRampGivesViridisAtKnownPixels) {
  const auto dir = fresh_dir();
  const double w = 0.02, l = 0.02;
  const Field2D f = ramp(40, 40, w, l);
  {
    FrameSeries fs({.long_side_px = 512}, dir);
    fs.write(3, input(w, l, {}, &f));
  }
  PngText text;
  const Image img = load(dir / "pressure_00003.png", &text);
  const FrameLayout lay = frame_layout(w, l, 512);
  ASSERT_EQ(img.width, lay.width);
  ASSERT_EQ(img.height, lay.height);
  const Rect& p = lay.plot;
  std::ostringstream rect;
  rect << p.x << " " << p.y << " " << p.w << " " << p.h;
  EXPECT_EQ(find_text(text, "aerofrac:plot"), rect.str());

  // Inside the outermost half cells the bilinear display of a linear ramp is the ramp itself.
  const double dy = l / 40;
  for (int k = 0; k <= 10; ++k) {
    const double y = dy / 2 + k * (l - dy) / 10.0;
    const int row = std::clamp(static_cast<int>(y / l * p.h), 0, p.h - 1);
    const double y_centre = (row + 0.5) / p.h * l;
    const Rgb expect = viridis(1.0 - y_centre / l);
    for (int col : {2, p.w / 2, p.w - 3})
      EXPECT_LE(colour_diff(img.pixel(p.x + col, p.y + row), expect), 3)
          << "row " << row << " col " << col;
  }
  // Inlet at the top: the top rows are yellow, the bottom ones dark purple.
  EXPECT_LE(colour_diff(img.pixel(p.x + p.w / 2, p.y), viridis(1.0)), 8);
  EXPECT_LE(colour_diff(img.pixel(p.x + p.w / 2, p.bottom() - 1), viridis(0.0)), 8);
}

TEST(Frames, PressureOutsideUnitRangeIsClamped) {
  const auto dir = fresh_dir();
  const Field2D f = ramp(8, 8, 0.01, 0.01, -1.0, 2.0);
  {
    FrameSeries fs({.long_side_px = 256}, dir);
    fs.write(0, input(0.01, 0.01, {}, &f));
  }
  const Image img = load(dir / "pressure_00000.png");
  const Rect p = frame_layout(0.01, 0.01, 256).plot;
  EXPECT_EQ(colour_diff(img.pixel(p.x + 5, p.y + 2), viridis(1.0)), 0);
  EXPECT_EQ(colour_diff(img.pixel(p.x + 5, p.bottom() - 3), viridis(0.0)), 0);
}

TEST(Frames, GrainsDarkWhereTheyAreBrightWhereNone) {
  const auto dir = fresh_dir();
  const double w = 0.01, l = 0.01;
  Grains g;
  g.add(0.0025, 0.0025, 0.0005);  // top left (the inlet is at the top)
  g.add(0.0075, 0.0060, 0.0008);
  g.add(0.0030, 0.0085, 0.0003);
  {
    FrameSeries fs({.long_side_px = 512}, dir);
    fs.write(0, input(w, l, g, nullptr));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "pressure_00000.png"));
  const Image img = load(dir / "density_00000.png");
  const Rect p = frame_layout(w, l, 512).plot;
  auto at = [&](double x, double y) {
    return img.pixel(p.x + static_cast<int>(x / w * p.w), p.y + static_cast<int>(y / l * p.h));
  };
  for (std::size_t i = 0; i < g.x.size(); ++i) {
    EXPECT_EQ(at(g.x[i], g.y[i]), k_black) << "grain " << i;  // full cover is black
    // Half a radius inside the rim: still black; a radius outside: white.
    EXPECT_EQ(at(g.x[i] + 0.5 * g.r[i], g.y[i]), k_black) << "grain " << i;
    EXPECT_EQ(at(g.x[i], g.y[i] + 1.5 * g.r[i]), k_white) << "grain " << i;
  }
  EXPECT_EQ(at(0.0080, 0.0020), k_white);
  EXPECT_EQ(at(0.0015, 0.0060), k_white);
}

// A lattice of equal grains at area fraction phi over the cell gives rho_s = 2/3 phi.
Grains lattice(double w, double l, double r, double phi) {
  Grains g;
  const double a = std::sqrt(M_PI * r * r / phi);  // square lattice spacing
  for (double y = a / 2; y < l; y += a)
    for (double x = a / 2; x < w; x += a) g.add(x, y, r);
  return g;
}

TEST(Frames, GrainCoverageKeepsTheMeanDensityAtAnySize) {
  // rho_s0 = 0.42 is area fraction 0.63, drawn grey 94, whether the grains span 0.3 px or 6.
  const double w = 0.01, l = 0.01;
  for (double r : {8e-6, 20e-6, 70e-6}) {  // 0.3, 0.8 and 2.7 px
    const auto dir = fresh_dir();
    const Grains g = lattice(w, l, r, 0.63);
    {
      FrameSeries fs({.long_side_px = 512}, dir);
      fs.write(0, input(w, l, g, nullptr));
    }
    const Image img = load(dir / "density_00000.png");
    Rect p = frame_layout(w, l, 512).plot;
    const Rect inner{p.x + 10, p.y + 10, p.w - 20, p.h - 20};
    EXPECT_NEAR(mean_grey(img, inner), 94.0, 4.0) << "radius " << r;
  }
}

TEST(Frames, OneGrainWideFractureShowsAtDefaultScale) {
  // The default cell (7 cm, 1024 px): grains of 140 um diameter are 1.5 px across. A straight
  // empty channel one grain wide must still read as a bright line in the packing.
  const double w = 0.07, l = 0.07, r = 70e-6;
  Grains g;
  const double a = 2 * r * 1.05;
  const double x_gap = 0.0350;
  for (double y = 0.01; y < 0.02; y += a)
    for (double x = 0.03; x < 0.04; x += a)
      if (std::abs(x - x_gap) > 1.5 * r) g.add(x, y, r);
  const auto dir = fresh_dir();
  {
    FrameSeries fs({}, dir);
    fs.write(0, input(w, l, g, nullptr));
  }
  const Image img = load(dir / "density_00000.png");
  const Rect p = frame_layout(w, l, 1024).plot;
  const int rows0 = p.y + static_cast<int>(0.012 / l * p.h),
            rows1 = p.y + static_cast<int>(0.018 / l * p.h);
  auto column_mean = [&](double x) {
    const int c = p.x + static_cast<int>(x / w * p.w);
    return mean_grey(img, {c, rows0, 1, rows1 - rows0});
  };
  double brightest_in_gap = 0.0;
  for (double dx = -2 * r; dx <= 2 * r; dx += r / 4)
    brightest_in_gap = std::max(brightest_in_gap, column_mean(x_gap + dx));
  const double packing = 0.5 * (column_mean(0.0330) + column_mean(0.0370));
  EXPECT_LT(packing, 110.0);
  EXPECT_GT(brightest_in_gap, packing + 80.0) << "packing " << packing;
}

TEST(Frames, DensityFromGridUsesSolidFraction) {
  const auto dir = fresh_dir();
  Field2D sf(10, 10, 0.001, 0.001, 0.42);
  for (int i = 0; i < 10; ++i) sf(i, 0) = sf(i, 1) = 0.0;  // emptied at the inlet
  FrameInput in = input(0.01, 0.01, {}, nullptr);
  in.solid_fraction = &sf;
  {
    FrameSeries fs({.long_side_px = 400, .density_from_grid = true}, dir);
    fs.write(0, in);
  }
  const Image img = load(dir / "density_00000.png");
  const Rect p = frame_layout(0.01, 0.01, 400).plot;
  EXPECT_EQ(img.pixel(p.x + p.w / 2, p.y + 1), k_white);
  EXPECT_NEAR(img.pixel(p.x + p.w / 2, p.y + p.h / 2).r, 94, 2);
}

TEST(Frames, LabelsAxesAndColourBarWhereTheLayoutSays) {
  const auto dir = fresh_dir();
  const double w = 0.03, l = 0.05;
  Field2D f(6, 10, w / 6, l / 10, 0.5);  // uniform: the plot is one colour
  {
    FrameSeries fs({.long_side_px = 600}, dir);
    fs.write(1, input(w, l, {}, &f));
  }
  const Image img = load(dir / "pressure_00001.png");
  const FrameLayout lay = frame_layout(w, l, 600);
  const Rect& p = lay.plot;
  const int out = lay.line_px + lay.tick_px + lay.gap_px;

  // The plot is untouched by decoration: every pixel is viridis(0.5).
  int off = 0;
  for (int y = p.y; y < p.bottom(); ++y)
    for (int x = p.x; x < p.right(); ++x) off += colour_diff(img.pixel(x, y), viridis(0.5)) > 2;
  EXPECT_EQ(off, 0);
  // Box lines just outside the plot.
  EXPECT_EQ(img.pixel(p.x - 1, p.y + p.h / 2), k_black);
  EXPECT_EQ(img.pixel(p.right(), p.y + p.h / 2), k_black);
  EXPECT_EQ(img.pixel(p.x + p.w / 2, p.y - 1), k_black);
  EXPECT_EQ(img.pixel(p.x + p.w / 2, p.bottom()), k_black);
  // A tick below the plot at x = 0 and left of it at y = 0 (the inlet, top edge).
  EXPECT_EQ(img.pixel(p.x, p.bottom() + lay.line_px + 1), k_black);
  EXPECT_EQ(img.pixel(p.x - lay.line_px - 2, p.y), k_black);
  // Tick labels: "0" under the left edge, "0" left of the top edge, "5" left of the bottom.
  EXPECT_GT(dark_pixels(img, {p.x - lay.font_px, p.bottom() + out, 2 * lay.font_px, lay.font_px}),
            5);
  EXPECT_GT(
      dark_pixels(img, {p.x - out - lay.font_px, p.y - lay.font_px / 2, lay.font_px, lay.font_px}),
      5);
  EXPECT_GT(dark_pixels(img, {p.x - out - lay.font_px, p.bottom() - lay.font_px / 2, lay.font_px,
                              lay.font_px}),
            5);
  // Axis labels: "x (cm)" centred under the plot; the y label in the left margin.
  EXPECT_GT(dark_pixels(img, {p.x + p.w / 2 - 2 * lay.label_px, lay.height - 3 * lay.label_px,
                              4 * lay.label_px, 3 * lay.label_px}),
            20);
  EXPECT_GT(dark_pixels(img, {0, p.y + p.h / 2 - 4 * lay.label_px, lay.margin_px + 2 * lay.label_px,
                              8 * lay.label_px}),
            40);
  // The time above the plot's left half, P_I above its right half.
  EXPECT_GT(dark_pixels(img, {p.x, 0, p.w / 2, p.y - lay.line_px}), 40);
  EXPECT_GT(dark_pixels(img, {p.x + p.w / 2, 0, p.w / 2, p.y - lay.line_px}), 40);
  // Colour bar: yellow at the top, purple at the bottom, numbers and label to its right.
  const Rect& b = lay.bar;
  EXPECT_LE(colour_diff(img.pixel(b.x + b.w / 2, b.y + 1), viridis(1.0)), 4);
  EXPECT_LE(colour_diff(img.pixel(b.x + b.w / 2, b.bottom() - 2), viridis(0.0)), 4);
  EXPECT_LE(colour_diff(img.pixel(b.x + b.w / 2, b.y + b.h / 2), viridis(0.5)), 4);
  EXPECT_GT(
      dark_pixels(img, {b.right() + out, b.y - lay.font_px / 2, 3 * lay.font_px, lay.font_px}), 5);
  EXPECT_GT(dark_pixels(img, {b.right() + out + 2 * lay.font_px, b.y,
                              lay.width - b.right() - out - 2 * lay.font_px, b.h}),
            40);
  // The corners are margin: white.
  EXPECT_EQ(img.pixel(0, 0), k_white);
  EXPECT_EQ(img.pixel(lay.width - 1, lay.height - 1), k_white);
}

// A radial cell (issue P, item 4): axes centred on the hole, the outside of the rim drawn as
// background (not as gas or grains), the hole at P_I on the pressure frame and empty on the
// density frame, both circles drawn.
TEST(Frames, ARadialCellShowsTheDiskTheHoleAndBackgroundOutside) {
  const auto dir = fresh_dir();
  const double R = 0.006, hole = 0.001;
  Field2D f(24, 24, 2 * R / 24, 2 * R / 24, 0.4);  // a uniform 0.4 everywhere
  Grains g;
  g.add(R + 0.003, R, 0.0004);  // inside the annulus, right of the hole
  FrameInput in = input(2 * R, 2 * R, g, &f);
  in.disk = PlotDisk{R, R, hole, R};
  {
    FrameSeries fs({.long_side_px = 512}, dir);
    fs.write(0, in);
  }
  const FrameLayout lay = frame_layout(2 * R, 2 * R, 512, true);
  const Rect& p = lay.plot;
  auto px_at = [&](double x, double y) {
    return std::pair{p.x + static_cast<int>(x / (2 * R) * p.w),
                     p.y + static_cast<int>(y / (2 * R) * p.h)};
  };
  PngText text;
  for (const char* kind : {"pressure", "density"}) {
    const Image img = load(dir / (std::string(kind) + "_00000.png"), &text);
    ASSERT_EQ(img.width, lay.width) << kind;
    EXPECT_EQ(find_text(text, "aerofrac:inlet"), "centre");
    const bool pressure = std::string(kind) == "pressure";
    // The plot's corners lie outside the rim.
    for (auto [x, y] : {px_at(0.0002, 0.0002), px_at(2 * R - 0.0002, 2 * R - 0.0002)})
      EXPECT_EQ(img.pixel(x, y), k_outside) << kind;
    // The hole's centre: P_I, or no grains.
    auto [hx, hy] = px_at(R, R);
    EXPECT_LE(colour_diff(img.pixel(hx, hy), pressure ? viridis(1.0) : k_white), 3) << kind;
    // Inside the annulus: the field (0.4) or the grain (black).
    auto [ax, ay] = px_at(R - 0.003, R);
    if (pressure) {
      EXPECT_LE(colour_diff(img.pixel(ax, ay), viridis(0.4)), 3);
    }
    auto [gx, gy] = px_at(R + 0.003, R);
    if (!pressure) {
      EXPECT_EQ(img.pixel(gx, gy), k_black);
    }
    // The rim and the hole's edge are drawn: along the diagonal through the centre, a line at
    // each under half as bright as what lies a few pixels either side of it.
    const double m_px = 2 * R / p.w;
    auto brightness = [&](double r) {
      const auto [x, y] = px_at(R + r * M_SQRT1_2, R + r * M_SQRT1_2);
      const Rgb c = img.pixel(x, y);
      return c.r + c.g + c.b;
    };
    for (double ring : {hole, R}) {
      int darkest = 255 * 3;
      for (int k = -3; k <= 3; ++k) darkest = std::min(darkest, brightness(ring + k * 0.5 * m_px));
      const int beside = std::min(brightness(ring - 6 * m_px), brightness(ring + 6 * m_px));
      EXPECT_LT(2 * darkest, beside) << kind << " circle at r = " << ring;
    }
  }
  // Ticks from -0.6 cm to 0.6 cm, 0 in the middle.
  ASSERT_FALSE(lay.x_ticks_cm.empty());
  EXPECT_DOUBLE_EQ(lay.x_ticks_cm.front(), -lay.x_ticks_cm.back());
  EXPECT_NEAR(lay.x_ticks_cm.back(), 0.6, 1e-12);
  EXPECT_EQ(std::count(lay.x_ticks_cm.begin(), lay.x_ticks_cm.end(), 0.0), 1);
  EXPECT_NEAR(lay.x0_cm, -0.6, 1e-12);
}

TEST(Frames, BadInputIsRefused) {
  const auto dir = fresh_dir();
  FrameSeries fs({.long_side_px = 256}, dir);
  EXPECT_THROW(fs.write(0, input(0.0, 0.01, {}, nullptr)), std::invalid_argument);
  std::vector<double> x{0.001, 0.002}, y{0.001}, r{1e-4, 1e-4};
  FrameInput in = input(0.01, 0.01, {}, nullptr);
  in.grains = {x, y, r};
  EXPECT_THROW(fs.write(0, in), std::invalid_argument);
  EXPECT_THROW(fs.write(-1, input(0.01, 0.01, {}, nullptr)), std::invalid_argument);
}

TEST(Frames, NoTemporaryFilesLeftAndNamesHaveFiveDigits) {
  const auto dir = fresh_dir();
  const Field2D f = ramp(4, 4, 0.01, 0.01);
  {
    FrameSeries fs({.long_side_px = 200}, dir);
    for (int k : {0, 7, 12345}) fs.write(k, input(0.01, 0.01, {}, &f));
    const FrameTiming& t = fs.last_timing();
    EXPECT_GT(t.draw_ms + t.readback_ms + t.decorate_ms + t.png_ms, 0.0);
    EXPECT_NE(fs.renderer().find("OpenGL"), std::string::npos);
  }
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().extension(), ".png") << e.path();
  }
  EXPECT_EQ(files, 6);
  EXPECT_TRUE(std::filesystem::exists(dir / "density_00007.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "pressure_12345.png"));
}

// A small scene against PNGs stored in tests/render/golden/. To regenerate them after an
// intended change of the look (and then look at them!):
//   AF_UPDATE_GOLDEN=1 build/release/tests/render/render_tests --gtest_filter='Golden.*'
TEST(Golden, TinySceneMatches) {
  const auto dir = fresh_dir();
  const double w = 0.01, l = 0.015;
  Grains g = lattice(w, l, 60e-6, 0.63);
  // An empty finger from the inlet, like an early aerofracture.
  Grains kept;
  for (std::size_t i = 0; i < g.x.size(); ++i)
    if (!(std::abs(g.x[i] - 0.005) < 0.0008 && g.y[i] < 0.006)) kept.add(g.x[i], g.y[i], g.r[i]);
  Field2D f(20, 30, w / 20, l / 30);
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 20; ++i) {
      const double x = (i + 0.5) * w / 20, y = (j + 0.5) * l / 30;
      f(i, j) = std::exp(-y / 0.004) * (1.0 + 0.5 * std::exp(-std::pow((x - 0.005) / 0.001, 2)));
    }
  {
    FrameSeries fs({.long_side_px = 320}, dir);
    fs.write(0, input(w, l, kept, &f));
  }
  const bool update = std::getenv("AF_UPDATE_GOLDEN") != nullptr;
  for (const std::string kind : {"density", "pressure"}) {
    const auto made = dir / (kind + "_00000.png");
    const auto golden = std::filesystem::path(AF_RENDER_GOLDEN_DIR) / (kind + "_tiny.png");
    if (update) {
      std::filesystem::copy_file(made, golden, std::filesystem::copy_options::overwrite_existing);
      continue;
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " missing; see the comment above";
    const GoldenDiff d = golden_diff(load(made), load(golden));
    std::ostringstream os;
    os << d;
    std::printf("golden %s: %s\n", kind.c_str(), os.str().c_str());
    EXPECT_TRUE(d.matches()) << kind << ": " << d;
  }
}

// The comparison is strict enough to fail what a reader would see: the golden frame with its
// time label blanked, and the golden frame shifted by one pixel, must not match it.
TEST(Golden, ComparisonFailsAMissingLabelAndAShift) {
  const Image golden = load(std::filesystem::path(AF_RENDER_GOLDEN_DIR) / "density_tiny.png");
  ASSERT_GT(golden.width, 0);
  EXPECT_TRUE(golden_diff(golden, golden).matches());
  // The time label ("t = 12.5 ms") sits above the plot, on its left half.
  const FrameLayout lay = frame_layout(0.01, 0.015, 320);
  ASSERT_EQ(golden.width, lay.width);
  const Rect label{lay.plot.x, 0, lay.plot.w / 2, lay.plot.y - lay.line_px};
  ASSERT_GT(dark_pixels(golden, label), 0) << "no label where the test expects it";
  Image blanked = golden;
  fill_rect(blanked, label, k_white);
  const GoldenDiff missing = golden_diff(blanked, golden);
  EXPECT_FALSE(missing.matches()) << "label blanked: " << missing;
  // Everything one pixel to the right (the left column repeated).
  Image shifted = golden;
  for (int y = 0; y < golden.height; ++y)
    for (int x = 1; x < golden.width; ++x) std::copy_n(golden.at(x - 1, y), 3, shifted.at(x, y));
  const GoldenDiff shift = golden_diff(shifted, golden);
  EXPECT_FALSE(shift.matches()) << "shifted by 1 px: " << shift;
  std::ostringstream os;
  os << "label blanked: " << missing << "; shifted by 1 px: " << shift;
  std::printf("%s\n", os.str().c_str());
  // One level of rounding everywhere still matches.
  Image rounded = golden;
  for (auto& v : rounded.rgb) v = v == 255 ? 254 : v + 1;
  EXPECT_TRUE(golden_diff(rounded, golden).matches());
}

}  // namespace
}  // namespace af::render
