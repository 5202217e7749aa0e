// Movies (ffmpeg) and montages built from frames a FrameSeries wrote.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/field2d.hpp"
#include "render/colormap.hpp"
#include "render/frame_series.hpp"
#include "render/montage.hpp"
#include "render/png_io.hpp"
#include "run/summary.hpp"
#include "test_util.hpp"

namespace af::render {
namespace {

using test::colour_diff;

// Keeps PATH as it was whatever a test does to it.
struct PathGuard {
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  ~PathGuard() { setenv("PATH", saved.c_str(), 1); }
};

// A run folder with one output at each time t[k] (s): uniform pressure value(k) at output k.
// interval > 0 writes run.output_interval into its scene.
void make_run_at(const std::filesystem::path& run, double pi, const std::vector<double>& t,
                 double (*value)(int), bool with_metrics = true, int px = 240,
                 double interval = 0.0) {
  std::filesystem::create_directories(run);
  std::ofstream scene(run / "scene.toml");
  scene << "[gas]\ninjection_pressure = " << pi << "\n";
  if (interval > 0.0) scene << "[run]\noutput_interval = " << interval << "\n";
  if (with_metrics) {
    std::ofstream m(run / "metrics.csv");
    m << "step,t,y_tip\n";
    for (std::size_t k = 0; k < t.size(); ++k) m << k * 100 << "," << t[k] << ",0\n";
  }
  FrameSeries fs({.long_side_px = px}, run / "frames");
  for (std::size_t k = 0; k < t.size(); ++k) {
    Field2D f(4, 4, 0.0025, 0.0025, value(static_cast<int>(k)));
    std::vector<double> x{0.005}, y{0.005}, r{0.001};
    FrameInput in;
    in.width_m = in.length_m = 0.01;
    in.time_s = t[k];
    in.injection_pressure = pi;
    in.grains = {x, y, r};
    in.pressure_norm = &f;
    fs.write(static_cast<int>(k), in);
  }
}

// A run folder with `n` outputs at t = k ms.
void make_run(const std::filesystem::path& run, double pi, int n, double (*value)(int),
              bool with_metrics = true, int px = 240) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(k * 1e-3);
  make_run_at(run, pi, t, value, with_metrics, px);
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

// The montage time rule (issue J): a panel shows the frame nearest its time only within half
// an output interval, and every label is the time of the frame shown.
double flat(int) {
  return 0.5;
}

TEST(MontageTimes, LabelsTheFrameShownNotTheTimeAsked) {
  const auto dir = test::fresh_dir();
  make_run(dir / "a", 1e5, 4, flat);  // frames at 0, 1, 2, 3 ms
  std::string err;
  std::vector<double> shown;
  ASSERT_TRUE(
      make_montage({dir / "a"}, {0.9e-3, 2.4e-3}, "pressure", dir / "m.png", &err, {}, &shown))
      << err;
  ASSERT_EQ(shown.size(), 2u);
  EXPECT_DOUBLE_EQ(shown[0], 1e-3);
  EXPECT_DOUBLE_EQ(shown[1], 2e-3);
}

// A time a little off the frame's (0.4% of the interval) is shown with a warning whose two times
// differ in print, though the labels' two decimals would print both as "t = 1.00 ms".
TEST(MontageTimes, TheNearestFrameWarningPrintsTheTwoTimesApart) {
  const auto dir = test::fresh_dir();
  make_run(dir / "a", 1e5, 3, flat);  // frames at 0, 1, 2 ms
  std::string err;
  std::ostringstream caught;
  std::streambuf* old = std::cerr.rdbuf(caught.rdbuf());
  const bool made = make_montage({dir / "a"}, {1.004e-3}, "pressure", dir / "m.png", &err);
  std::cerr.rdbuf(old);
  ASSERT_TRUE(made) << err;
  EXPECT_NE(caught.str().find("no frame at t = 1.004 ms; showing the nearest, t = 1 ms"),
            std::string::npos)
      << caught.str();
}

TEST(MontageTimes, RefusesTimesWithNoFrame) {
  const auto dir = test::fresh_dir();
  // Outputs every ms, but the frames of 3 and 4 ms are missing.
  make_run_at(dir / "g", 1e5, {0.0, 1e-3, 2e-3, 5e-3}, flat, true, 240, 1e-3);
  std::string err;
  // The case: 0.5 read as seconds is past the end, said so, not the last frame quietly.
  EXPECT_FALSE(make_montage({dir / "g"}, {0.5}, "pressure", dir / "x.png", &err));
  EXPECT_NE(err.find("past the end"), std::string::npos) << err;
  EXPECT_NE(err.find("5 ms is 0.005"), std::string::npos) << err;
  EXPECT_FALSE(make_montage({dir / "g"}, {3.5e-3}, "pressure", dir / "x.png", &err));
  EXPECT_NE(err.find("no frame within half an output interval of t = 3.50 ms"), std::string::npos)
      << err;
  EXPECT_NE(err.find("nearest is at t = 2.00 ms"), std::string::npos) << err;
  // Just inside half an interval of the last frame is still that frame.
  std::vector<double> shown;
  EXPECT_TRUE(make_montage({dir / "g"}, {5.49e-3}, "pressure", dir / "y.png", &err, {}, &shown))
      << err;
  EXPECT_EQ(shown, std::vector<double>{5e-3});
  // Two times that would show one frame under two labels.
  EXPECT_FALSE(make_montage({dir / "g"}, {1e-3, 1.3e-3}, "pressure", dir / "x.png", &err));
  EXPECT_NE(err.find("would both show the frame at t = 1.00 ms"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

// A run that ended because its fingers stopped (run.stop_after_tip_stall) shows its last frame,
// labelled so, for later columns; the column's heading is a running row's time; the default
// times reach the end of the runs still going. Any other run's end is still refused.
TEST(MontageTimes, ARunWhoseFingersStoppedShowsItsLastFrameLater) {
  const auto dir = test::fresh_dir();
  make_run(dir / "stalled", 3e5, 3, flat);  // 0 .. 2 ms; the top row (highest P_I)
  make_run(dir / "going", 1e5, 6, flat);    // 0 .. 5 ms
  std::string err;
  EXPECT_FALSE(make_montage({dir / "stalled", dir / "going"}, {1e-3, 4e-3}, "pressure",
                            dir / "x.png", &err));
  EXPECT_NE(err.find("past the end"), std::string::npos) << err;
  // The summary as a run writes it (the stop rule's name nested under "stop").
  af::run::RunSummary sum;
  sum.stop_reason = "tip_stall";
  std::ofstream(dir / "stalled" / "summary.json") << af::run::summary_json(sum);
  std::vector<double> shown;
  ASSERT_TRUE(make_montage({dir / "stalled", dir / "going"}, {1e-3, 4e-3}, "pressure",
                           dir / "m.png", &err, {}, &shown))
      << err;
  EXPECT_EQ(shown, (std::vector<double>{1e-3, 4e-3}));  // not the stopped row's 2 ms
  ASSERT_TRUE(make_montage({dir / "stalled", dir / "going"}, {}, "pressure", dir / "d.png", &err,
                           {}, &shown))
      << err;
  ASSERT_FALSE(shown.empty());
  EXPECT_DOUBLE_EQ(shown.back(), 5e-3);
  // A time past the end of the run still going is refused as before.
  EXPECT_FALSE(
      make_montage({dir / "stalled", dir / "going"}, {6e-3}, "pressure", dir / "x.png", &err));
  EXPECT_NE(err.find("going: t = 6.00 ms is past the end"), std::string::npos) << err;
  // A run the relative rule ended (its tips only crept) counts the same; one that reached its
  // run.end_time does not.
  sum.stop_reason = "tip_slowed";
  std::ofstream(dir / "stalled" / "summary.json") << af::run::summary_json(sum);
  EXPECT_TRUE(
      make_montage({dir / "stalled", dir / "going"}, {1e-3, 4e-3}, "pressure", dir / "m.png", &err))
      << err;
  sum.stop_reason = "end_time";
  std::ofstream(dir / "stalled" / "summary.json") << af::run::summary_json(sum);
  EXPECT_FALSE(make_montage({dir / "stalled", dir / "going"}, {1e-3, 4e-3}, "pressure",
                            dir / "x.png", &err));
  EXPECT_NE(err.find("past the end"), std::string::npos) << err;
}

// run.metrics_interval makes the metrics table denser than the outputs: its row k is then not
// frame k, and the frames' own records give their times (the full-size paper runs: rows every
// 0.1 ms, frames every 0.5 ms; the montage showed frame 39, at 19.5 ms, as 3.9 ms).
TEST(MontageTimes, DenserMetricsRowsDoNotMoveTheFramesTimes) {
  const auto dir = test::fresh_dir();
  make_run(dir / "dense", 1e5, 6, flat);  // frames at 0 .. 5 ms
  std::ofstream(dir / "dense" / "scene.toml")
      << "[gas]\ninjection_pressure = 100000.0\n[run]\noutput_interval = 0.001\n"
         "metrics_interval = 0.00025\n";
  {
    std::ofstream m(dir / "dense" / "metrics.csv");
    m << "step,t,y_tip\n";
    for (int k = 0; k <= 20; ++k) m << k * 25 << "," << k * 0.25e-3 << ",0\n";
  }
  std::string err;
  std::vector<double> shown;
  ASSERT_TRUE(
      make_montage({dir / "dense"}, {2e-3, 5e-3}, "pressure", dir / "m.png", &err, {}, &shown))
      << err;
  EXPECT_EQ(shown, (std::vector<double>{2e-3, 5e-3}));
  ASSERT_TRUE(make_montage({dir / "dense"}, {}, "pressure", dir / "d.png", &err, {}, &shown))
      << err;
  ASSERT_FALSE(shown.empty());
  EXPECT_DOUBLE_EQ(shown.back(), 5e-3);
}

TEST(MontageTimes, DefaultTimesLieOnTheOutputGrid) {
  const auto dir = test::fresh_dir();
  make_run(dir / "long", 2e5, 11, flat);  // 0 .. 10 ms
  make_run(dir / "short", 1e5, 6, flat);  // 0 .. 5 ms
  std::string err;
  std::vector<double> shown;
  ASSERT_TRUE(make_montage({dir / "long"}, {}, "pressure", dir / "a.png", &err, {}, &shown)) << err;
  EXPECT_EQ(shown, (std::vector<double>{2e-3, 4e-3, 6e-3, 8e-3, 10e-3}));
  // Up to the end of the shortest run, on the first run's grid.
  ASSERT_TRUE(
      make_montage({dir / "long", dir / "short"}, {}, "pressure", dir / "b.png", &err, {}, &shown))
      << err;
  EXPECT_EQ(shown, (std::vector<double>{1e-3, 2e-3, 3e-3, 4e-3, 5e-3}));
}

TEST(MontageTimes, APanelOnAnotherGridCarriesItsOwnLabel) {
  const auto dir = test::fresh_dir();
  make_run(dir / "a", 2e5, 3, flat);                                  // 0, 1, 2 ms
  make_run_at(dir / "b", 1e5, {0.3e-3, 1.3e-3, 2.3e-3}, flat, true);  // 0.3 ms later
  std::string err;
  ASSERT_TRUE(make_montage({dir / "a", dir / "b"}, {1e-3}, "pressure", dir / "m.png", &err)) << err;
  PngText text;
  const Image img = test::load(dir / "m.png", &text);
  const auto p = panels_of(text);
  ASSERT_EQ(p.size(), 2u);
  // Row a (higher P_I, top) is headed by the column; row b has its own white label box.
  const Rgb field = viridis(0.5);
  EXPECT_LE(colour_diff(img.pixel(p[0].x + 3, p[0].y + 3), field), 3);
  EXPECT_EQ(img.pixel(p[1].x + 3, p[1].y + 3), k_white);
  // A run whose frames differ only below the printed digits (another dt) gets no label of its
  // own: the column's heading is its time too.
  make_run_at(dir / "c", 1e5, {0.0, 1e-3 + 1e-9, 2e-3 + 2e-9}, flat, true);
  ASSERT_TRUE(make_montage({dir / "a", dir / "c"}, {1e-3}, "pressure", dir / "n.png", &err)) << err;
  PngText nt;
  const Image n = test::load(dir / "n.png", &nt);
  const auto q = panels_of(nt);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_LE(colour_diff(n.pixel(q[1].x + 3, q[1].y + 3), field), 3);
}

}  // namespace
}  // namespace af::render
