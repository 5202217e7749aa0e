#pragma once
// Helpers shared by the renderer tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>

#include "render/image.hpp"
#include "render/png_io.hpp"

namespace af::render::test {

// ctest sets this for every render test; set it here too (before any context exists) so that
// running render_tests by hand never writes to or reads from ~/.cache/mesa_shader_cache.
inline const bool k_no_shader_cache = setenv("MESA_SHADER_CACHE_DISABLE", "true", 0) == 0;

// A fresh, empty folder per test, named after it.
inline std::filesystem::path fresh_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "af_render" /
                            (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline Image load(const std::filesystem::path& p, PngText* text = nullptr) {
  Image img;
  std::string err;
  EXPECT_TRUE(read_png(p, &img, text, &err)) << err;
  return img;
}

// Largest channel difference.
inline int colour_diff(Rgb a, Rgb b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// How far a frame is from its golden one. It matches when no channel differs by more than 2
// levels (llvmpipe versions and FreeType hinting move antialiased edges by a level or two) and
// fewer than 0.1% of the pixels differ by more than 1: a missing label, a shifted element or a
// changed colour fails, where a mean difference under one level let them pass.
struct GoldenDiff {
  bool same_size = false;
  int max_channel = 0;     // largest channel difference over all pixels
  long pixels_over_1 = 0;  // pixels with some channel differing by more than 1
  long pixels = 0;
  bool matches() const { return same_size && max_channel <= 2 && pixels_over_1 * 1000 < pixels; }
};

inline GoldenDiff golden_diff(const Image& made, const Image& golden) {
  GoldenDiff d;
  d.same_size = made.width == golden.width && made.height == golden.height;
  if (!d.same_size) return d;
  d.pixels = static_cast<long>(made.width) * made.height;
  for (int y = 0; y < made.height; ++y)
    for (int x = 0; x < made.width; ++x) {
      const int c = colour_diff(made.pixel(x, y), golden.pixel(x, y));
      d.max_channel = std::max(d.max_channel, c);
      if (c > 1) ++d.pixels_over_1;
    }
  return d;
}

inline std::ostream& operator<<(std::ostream& os, const GoldenDiff& d) {
  return os << "size " << (d.same_size ? "same" : "differs") << ", max channel difference "
            << d.max_channel << ", " << d.pixels_over_1 << " of " << d.pixels
            << " pixels differ by more than 1";
}

inline bool is_white(Rgb c) {
  return c.r == 255 && c.g == 255 && c.b == 255;
}

// Count of pixels in r darker than `level` (mean of channels).
inline int dark_pixels(const Image& img, Rect r, int level = 128) {
  int n = 0;
  for (int y = std::max(r.y, 0); y < std::min(r.bottom(), img.height); ++y)
    for (int x = std::max(r.x, 0); x < std::min(r.right(), img.width); ++x) {
      const Rgb c = img.pixel(x, y);
      if ((c.r + c.g + c.b) / 3 < level) ++n;
    }
  return n;
}

inline double mean_grey(const Image& img, Rect r) {
  double s = 0;
  long n = 0;
  for (int y = r.y; y < r.bottom(); ++y)
    for (int x = r.x; x < r.right(); ++x) {
      const Rgb c = img.pixel(x, y);
      s += (c.r + c.g + c.b) / 3.0;
      ++n;
    }
  return n ? s / n : 0.0;
}

}  // namespace af::render::test
