// Movies (ffmpeg) and montages built from frames a FrameSeries wrote.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/field2d.hpp"
#include "render/colormap.hpp"
#include "render/frame_series.hpp"
#include "render/montage.hpp"
#include "render/png_io.hpp"
#include "test_util.hpp"

namespace af::render {
namespace {

using test::colour_diff;

// Keeps PATH as it was whatever a test does to it.
struct PathGuard {
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  ~PathGuard() { setenv("PATH", saved.c_str(), 1); }
};

// A run folder with `n` outputs: uniform pressure value(k) at output k, t = k ms.
void make_run(const std::filesystem::path& run, double pi, int n, double (*value)(int),
              bool with_metrics = true, int px = 240) {
  std::filesystem::create_directories(run);
  std::ofstream(run / "scene.toml") << "[gas]\ninjection_pressure = " << pi << "\n";
  if (with_metrics) {
    std::ofstream m(run / "metrics.csv");
    m << "step,t,y_tip\n";
    for (int k = 0; k < n; ++k) m << k * 100 << "," << k * 1e-3 << ",0\n";
  }
  FrameSeries fs({.long_side_px = px}, run / "frames");
  for (int k = 0; k < n; ++k) {
    Field2D f(4, 4, 0.0025, 0.0025, value(k));
    std::vector<double> x{0.005}, y{0.005}, r{0.001};
    FrameInput in;
    in.width_m = in.length_m = 0.01;
    in.time_s = k * 1e-3;
    in.injection_pressure = pi;
    in.grains = {x, y, r};
    in.pressure_norm = &f;
    fs.write(k, in);
  }
}

std::vector<Rect> panels_of(const PngText& text) {
  std::vector<Rect> out;
  std::stringstream ss(find_text(text, "aerofrac:panels"));
  std::string item;
  while (std::getline(ss, item, ';')) {
    Rect r;
    std::istringstream(item) >> r.x >> r.y >> r.w >> r.h;
    out.push_back(r);
  }
  return out;
}

Rgb centre(const Image& img, Rect r) {
  return img.pixel(r.x + r.w / 2, r.y + r.h / 4);
}

TEST(Movie, MissingFfmpegIsAMessageNotACrash) {
  const auto dir = test::fresh_dir();
  make_run(dir / "run", 1e5, 2, [](int) { return 0.5; });
  PathGuard guard;
  setenv("PATH", "", 1);
  std::ostringstream log;
  EXPECT_FALSE(encode_movies(dir / "run", 10.0, log));
  EXPECT_NE(log.str().find("ffmpeg was not found"), std::string::npos) << log.str();
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "density.mp4"));
}

TEST(Movie, NoFramesIsAMessage) {
  const auto dir = test::fresh_dir();
  std::ostringstream log;
  EXPECT_FALSE(encode_movies(dir, 10.0, log));
  EXPECT_NE(log.str().find("no frames"), std::string::npos) << log.str();
  EXPECT_FALSE(encode_movies(dir, 0.0, log));
}

TEST(Movie, EncodesBothSeriesWhenFfmpegIsThere) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const auto dir = test::fresh_dir();
  make_run(dir / "run", 1e5, 3, [](int k) { return 0.3 * k; });
  std::ostringstream log;
  EXPECT_TRUE(encode_movies(dir / "run", 5.0, log)) << log.str();
  for (const char* name : {"density.mp4", "pressure.mp4"}) {
    EXPECT_GT(std::filesystem::file_size(dir / "run" / name), 500u) << name;
    EXPECT_FALSE(std::filesystem::exists(dir / "run" / (std::string(name) + ".tmp")));
  }
}

TEST(Montage, RowsByPressureColumnsByNearestTime) {
  const auto dir = test::fresh_dir();
  // Low P_I run: pressure 0.1 always. High P_I run: 0.1, 0.5, 0.9 at t = 0, 1, 2 ms.
  make_run(dir / "low", 1e5, 3, [](int) { return 0.1; });
  make_run(
      dir / "high", 3e5, 3, [](int k) { return 0.1 + 0.4 * k; }, false);  // times from PNGs
  std::string err;
  const auto out = dir / "figs" / "m.png";
  // Low run first on the command line: the montage still puts the higher P_I on top.
  ASSERT_TRUE(make_montage({dir / "low", dir / "high"}, {2.1e-3, 0.9e-3}, "pressure", out, &err))
      << err;
  PngText text;
  const Image img = test::load(out, &text);
  EXPECT_EQ(img.width % 2, 0);
  const auto p = panels_of(text);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_LT(p[0].y, p[2].y);
  EXPECT_LT(p[0].x, p[1].x);
  EXPECT_LE(colour_diff(centre(img, p[0]), viridis(0.9)), 3);  // high, t = 2 ms
  EXPECT_LE(colour_diff(centre(img, p[1]), viridis(0.5)), 3);  // high, t = 1 ms
  EXPECT_LE(colour_diff(centre(img, p[2]), viridis(0.1)), 3);
  EXPECT_LE(colour_diff(centre(img, p[3]), viridis(0.1)), 3);
  EXPECT_EQ(find_text(text, "aerofrac:rows"),
            (dir / "high").string() + ";" + (dir / "low").string());

  // Density montage of the same runs: the grain at the centre is dark, the corner white.
  ASSERT_TRUE(make_montage({dir / "low", dir / "high"}, {0.0}, "density", dir / "d.png", &err))
      << err;
  PngText dt;
  const Image d = test::load(dir / "d.png", &dt);
  const auto q = panels_of(dt);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_LT(d.pixel(q[0].x + q[0].w / 2, q[0].y + q[0].h / 2).r, 20);
  EXPECT_EQ(d.pixel(q[0].x + 2, q[0].y + 2), k_white);
}

TEST(Montage, BadInputsGiveMessages) {
  const auto dir = test::fresh_dir();
  make_run(dir / "a", 1e5, 1, [](int) { return 0.1; });
  make_run(dir / "b", 2e5, 1, [](int) { return 0.1; });
  std::string err;
  EXPECT_FALSE(make_montage({dir / "nope"}, {0.0}, "density", dir / "x.png", &err));
  EXPECT_NE(err.find("nope"), std::string::npos) << err;
  EXPECT_FALSE(make_montage({dir / "a"}, {0.0}, "velocity", dir / "x.png", &err));
  EXPECT_NE(err.find("density or pressure"), std::string::npos) << err;
  EXPECT_FALSE(make_montage({dir / "a"}, {}, "density", dir / "x.png", &err));
  // Different cell sizes cannot share axes.
  {
    FrameSeries fs({.long_side_px = 200}, dir / "c" / "frames");
    FrameInput in;
    in.width_m = 0.02;
    in.length_m = 0.01;
    in.injection_pressure = 1e5;
    fs.write(0, in);
  }
  EXPECT_FALSE(make_montage({dir / "a", dir / "c"}, {0.0}, "density", dir / "x.png", &err));
  EXPECT_NE(err.find("cell size"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace af::render
