// Colour scales, ticks, text formats and the frame layout: no GL needed.
#include <gtest/gtest.h>

#include "render/colormap.hpp"
#include "render/frame_decor.hpp"
#include "render/layout.hpp"
#include "test_util.hpp"

namespace af::render {
namespace {

using test::colour_diff;

TEST(Colormap, ViridisKnownValues) {
  // matplotlib's viridis at 0, 0.5 and 1 (dark purple, teal, yellow).
  EXPECT_LE(colour_diff(viridis(0.0), Rgb{68, 1, 84}), 1);
  EXPECT_LE(colour_diff(viridis(0.5), Rgb{33, 145, 140}), 1);
  EXPECT_LE(colour_diff(viridis(1.0), Rgb{253, 231, 37}), 1);
  // Clamped outside [0, 1].
  EXPECT_EQ(viridis(-3.0), viridis(0.0));
  EXPECT_EQ(viridis(7.0), viridis(1.0));
}

TEST(Colormap, ViridisLightnessRises) {
  // Perceptually ordered: the green channel (most of the luminance) never falls.
  for (int i = 1; i < 256; ++i)
    EXPECT_GE(colour_table(Scale::pressure)[i].g, colour_table(Scale::pressure)[i - 1].g) << i;
}

TEST(Colormap, DensityWhiteEmptyBlackCompacted) {
  EXPECT_EQ(scale_colour(Scale::density, 0.0), k_white);
  EXPECT_EQ(scale_colour(Scale::density, 1.0), k_black);
  // A fully covered pixel is black; the initial packing (area fraction 0.63) a mid grey.
  EXPECT_NEAR(density_top(0.42), 1.587, 1e-3);
  EXPECT_NEAR(scale_colour(Scale::density, 1.0 / density_top(0.42)).r, 94, 1);
}

// A frame drawn from the grains is grey by the share of each pixel under a disk; its bar says
// that and runs 0 to 1. Only a frame from the grid's rho_s gets the rho_s / rho_s0 scale.
TEST(Colormap, TheDensityBarSaysWhatTheGreyIs) {
  const BarScale grains = bar_scale(Scale::density, true, 0.42);
  EXPECT_EQ(grains.top, 1.0);
  EXPECT_EQ(grains.label, "grain cover of a pixel");
  const BarScale grid = bar_scale(Scale::density, false, 0.42);
  EXPECT_EQ(grid.top, density_top(0.42));
  EXPECT_EQ(grid.label, scale_label(Scale::density));
  const BarScale p = bar_scale(Scale::pressure, true, 0.42);
  EXPECT_EQ(p.top, 1.0);
  EXPECT_EQ(p.label, scale_label(Scale::pressure));
}

TEST(Layout, NiceTicks) {
  double step = 0;
  EXPECT_EQ(nice_ticks(7.0, 8, &step), (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(step, 1.0);
  EXPECT_EQ(nice_ticks(2.0, 6, &step), (std::vector<double>{0, 0.5, 1.0, 1.5, 2.0}));
  EXPECT_EQ(nice_ticks(10.0, 5, &step).size(), 5u);  // 0, 2.5, ..., 10
  EXPECT_EQ(nice_ticks(10.0, 4, &step).size(), 3u);  // 0, 5, 10
  EXPECT_EQ(tick_text(2.5, 2.5), "2.5");
  EXPECT_EQ(tick_text(4.0, 2.0), "4");
  EXPECT_EQ(tick_text(0.4, 0.2), "0.4");
}

TEST(Layout, TextFormats) {
  EXPECT_EQ(time_text(0.0125), "t = 12.5 ms");
  EXPECT_EQ(time_text(0.00025), "t = 0.25 ms");
  EXPECT_EQ(time_text(2.0), "t = 2.000 s");
  EXPECT_EQ(time_texts({0.005, 0.01, 0.02}),
            (std::vector<std::string>{"t = 5 ms", "t = 10 ms", "t = 20 ms"}));
  EXPECT_EQ(time_texts({0.0025, 0.01}), (std::vector<std::string>{"t = 2.5 ms", "t = 10.0 ms"}));
  EXPECT_EQ(time_texts({0.5, 1.25}), (std::vector<std::string>{"t = 0.50 s", "t = 1.25 s"}));
  // Frame times a step off the output grid print as the grid's value; a real 0.01 ms does not.
  EXPECT_EQ(time_texts({4.99997e-4, 1.04997e-3}),
            (std::vector<std::string>{"t = 0.50 ms", "t = 1.05 ms"}));
  EXPECT_EQ(time_texts({5e-4, 1.01e-3}), (std::vector<std::string>{"t = 0.50 ms", "t = 1.01 ms"}));
  EXPECT_EQ(injection_text(2.0e5), "P_{I} = 200 kPa");
  EXPECT_EQ(injection_text(1.25e5), "P_{I} = 125 kPa");
  EXPECT_EQ(injection_text(5.5e3), "P_{I} = 5.5 kPa");
}

TEST(Layout, SquareCellAtDefaultSize) {
  const FrameLayout l = frame_layout(0.07, 0.07, 1024);
  EXPECT_EQ(l.width, 1024);
  EXPECT_LE(l.height, 1024);
  EXPECT_EQ(l.width % 2, 0);
  EXPECT_EQ(l.height % 2, 0);
  EXPECT_NEAR(l.plot.w, l.plot.h, 1);
  EXPECT_GT(l.plot.w, 700);  // most of the frame is the cell
  EXPECT_GT(l.plot.x, 0);
  EXPECT_GT(l.plot.y, 0);
  EXPECT_GT(l.bar.x, l.plot.right());
  EXPECT_LT(l.bar.right(), l.width);
  EXPECT_LT(l.plot.bottom(), l.height);
}

TEST(Layout, TallCellAndOddSize) {
  const FrameLayout l = frame_layout(0.03, 0.06, 801);
  EXPECT_EQ(l.height, 802);  // rounded up to even, and the long side is the height
  EXPECT_LT(l.width, l.height);
  EXPECT_EQ(l.width % 2, 0);
  EXPECT_NEAR(2.0 * l.plot.w, l.plot.h, 2);
  EXPECT_THROW(frame_layout(0.0, 0.06, 800), std::invalid_argument);
  EXPECT_THROW(frame_layout(0.03, 0.06, 20), std::invalid_argument);
}

}  // namespace
}  // namespace af::render
