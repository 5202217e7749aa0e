#include "analysis/figures.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "analysis_test_util.hpp"
#include "core/version.hpp"
#include "figures/make_figures.hpp"
#include "render/frame_series.hpp"

namespace af::analysis {
namespace {

namespace fs = std::filesystem;

// A run folder like `aerofrac run` writes: Y_t = c sqrt(P_I) (t - t0), capped at 0.9 L, with a
// seed-dependent factor; <k> falling in time, faster at higher P_I. t_shift moves every output
// time but the first, as a seed's different grain step does.
fs::path make_run(const fs::path& root, double p, int seed, double length = 0.03, int rows = 41,
                  double t_shift = 0.0) {
  fs::path dir = root / ("p" + std::to_string(static_cast<int>(p)) + "_s" + std::to_string(seed));
  fs::create_directories(dir);
  std::ostringstream scene;
  scene << "[cell]\nwidth = 0.03\nlength = " << length << "\ngap = 0.001\n\n"
        << "[gas]\np0 = 100000.0\ninjection_pressure = " << p << "\nramp_time = 0.0001\n\n"
        << "[run]\nend_time = 0.01\noutput_interval = 0.00025\nseed = " << seed << "\n";
  write_text(dir / "scene.toml", scene.str());
  std::ostringstream csv;
  csv << "t,step,kinetic_energy,max_overlap_rel,tip_y,k_mean\n";
  const double seed_factor = 1.0 + 0.04 * ((seed % 3) - 1);
  for (int k = 0; k < rows; ++k) {
    double t = 2.5e-4 * k + (k > 0 ? t_shift : 0.0);
    double y =
        std::min(0.9 * length, 2.0 * std::sqrt(p / 1e5) * std::max(0.0, t - 5e-4) * seed_factor);
    double kk = y > 0 ? 6000.0 * std::exp(-t * p / 1e5 / 0.01) : 0.0;
    csv.precision(12);
    csv << t << "," << k * 100 << ",1e-6,0.01," << y << "," << kk << "\n";
  }
  write_text(dir / "metrics.csv", csv.str());
  return dir;
}

// figures.json's beta_fit.KEY (or beta_fit.window.KEY for a key of the window), read by
// nlohmann-json; NaN when it is missing or not a number.
double fit_value(const std::string& json, const std::string& key) {
  const nlohmann::json fit = nlohmann::json::parse(json).at("beta_fit");
  const nlohmann::json& at = fit.contains(key) ? fit : fit.at("window");
  return at.contains(key) && at.at(key).is_number() ? at.at(key).get<double>() : std::nan("");
}

bool is_png(const fs::path& p) {
  std::string s = read_text(p);
  return s.size() > 100 && s.compare(1, 3, "PNG") == 0;
}

// Makes the figures of `runs` into `out` as `aerofrac figures` and `aerofrac sweep` do; the
// messages go to *err.
int run_figures(figures::FiguresRequest req, std::string* err = nullptr) {
  std::ostringstream log;
  const int code = figures::make_figures(req, log);
  if (err) *err = log.str();
  return code;
}

figures::FiguresRequest request(const std::vector<fs::path>& runs, const fs::path& out) {
  figures::FiguresRequest req;
  req.runs = runs;
  req.out_dir = out;
  return req;
}

TEST(ReadRun, ReadsSceneAndMetrics) {
  TempDir tmp("read");
  fs::path dir = make_run(tmp.path(), 1.5e5, 4);
  std::string error;
  auto run = read_run(dir, &error);
  ASSERT_TRUE(run) << error;
  EXPECT_DOUBLE_EQ(run->injection_pressure, 1.5e5);
  EXPECT_EQ(run->seed, 4u);
  EXPECT_DOUBLE_EQ(run->length, 0.03);
  EXPECT_EQ(run->t.size(), 41u);
  EXPECT_DOUBLE_EQ(run->t[4], 1e-3);
  EXPECT_GT(run->tip_y.back(), 0.0);
}

TEST(ReadRun, IncompleteLastRowOfARunningRunIsLeftOut) {
  TempDir tmp("partial");
  fs::path dir = make_run(tmp.path(), 1e5, 1);
  std::ofstream(dir / "metrics.csv", std::ios::app) << "0.0105,4200";  // no newline yet
  std::string error;
  auto run = read_run(dir, &error);
  ASSERT_TRUE(run) << error;
  EXPECT_EQ(run->t.size(), 41u);
  ASSERT_EQ(run->warnings.size(), 1u);
  EXPECT_NE(run->warnings[0].find("metrics.csv:43"), std::string::npos) << run->warnings[0];
}

TEST(ReadRun, EachKindOfBadInputNamesItsFile) {
  TempDir tmp("bad");
  std::string error;
  EXPECT_FALSE(read_run(tmp.path() / "nope", &error));
  EXPECT_NE(error.find("nope"), std::string::npos);

  fs::path dir = make_run(tmp.path(), 1e5, 1);
  fs::remove(dir / "metrics.csv");
  EXPECT_FALSE(read_run(dir, &error));
  EXPECT_NE(error.find("metrics.csv"), std::string::npos) << error;

  dir = make_run(tmp.path(), 2e5, 1);
  write_text(dir / "metrics.csv", "t,step,tip_y\n0,0,0\n");
  EXPECT_FALSE(read_run(dir, &error));
  EXPECT_NE(error.find("metrics.csv"), std::string::npos) << error;
  EXPECT_NE(error.find("'k_mean'"), std::string::npos) << error;

  write_text(dir / "metrics.csv", "t,tip_y,k_mean\n0,0,0\n0.001,abc,0\n");
  EXPECT_FALSE(read_run(dir, &error));
  EXPECT_NE(error.find("metrics.csv:3"), std::string::npos) << error;

  write_text(dir / "metrics.csv", "t,tip_y,k_mean\n0.001,0,0\n0.001,0,0\n");
  EXPECT_FALSE(read_run(dir, &error));
  EXPECT_NE(error.find("does not increase"), std::string::npos) << error;

  write_text(dir / "metrics.csv", "t,tip_y,k_mean\n");
  EXPECT_FALSE(read_run(dir, &error));
  EXPECT_NE(error.find("no data rows"), std::string::npos) << error;

  dir = make_run(tmp.path(), 3e5, 1);
  write_text(dir / "scene.toml", "[gas]\np0 = 1e5\n");
  EXPECT_FALSE(read_run(dir, &error));
  EXPECT_NE(error.find("scene.toml"), std::string::npos) << error;
  EXPECT_NE(error.find("gas.injection_pressure"), std::string::npos) << error;

  write_text(dir / "scene.toml", "[gas\ninjection_pressure = 1e5\n");
  EXPECT_FALSE(read_run(dir, &error));
  EXPECT_NE(error.find("scene.toml:1"), std::string::npos) << error;
}

TEST(SeedStats, MeanAndSpreadOverSeeds) {
  TempDir tmp("seeds");
  std::vector<fs::path> dirs = {make_run(tmp.path(), 1e5, 0), make_run(tmp.path(), 1e5, 1),
                                make_run(tmp.path(), 1e5, 2), make_run(tmp.path(), 2e5, 1)};
  std::string error;
  auto runs = load_runs(dirs, &error);
  ASSERT_TRUE(runs) << error;
  auto groups = group_runs(*runs);
  ASSERT_EQ(groups.size(), 2u);
  ASSERT_EQ(groups[0].runs.size(), 3u);
  SeedStats s = seed_stats(groups[0], Metric::tip_y);
  ASSERT_EQ(s.t.size(), 41u);
  // Seed factors 0.96, 1.0, 1.04 at t = 2.5 ms: Y = 2 x 2e-3 x factor.
  EXPECT_NEAR(s.mean[10], 4e-3, 1e-12);
  EXPECT_NEAR(s.min[10], 4e-3 * 0.96, 1e-12);
  EXPECT_NEAR(s.max[10], 4e-3 * 1.04, 1e-12);
  EXPECT_NEAR(s.stddev[10], 4e-3 * 0.04, 1e-12);
  // k_mean is 0 until the finger appears (t > 0.5 ms): those times are left out.
  SeedStats k = seed_stats(groups[0], Metric::k_mean);
  EXPECT_EQ(k.t.size(), 41u - 3u);
  EXPECT_DOUBLE_EQ(k.t.front(), 7.5e-4);
}

// A viscosity sweep at one P_I (issue K): its points are separate curves, not seeds of one; a
// seed run longer (run.end_time) stays with its point.
TEST(RunGroups, GroupByEveryVariedKeyButTheSeed) {
  TempDir tmp("varied");
  std::vector<fs::path> dirs;
  for (const char* mu : {"0.018", "0.036"})
    for (int seed : {1, 2}) {
      const fs::path d = make_run(tmp.path() / (std::string("mu") + mu), 1e5, seed);
      std::string scene = read_text(d / "scene.toml");
      scene.replace(scene.find("ramp_time"), 0, std::string("viscosity = ") + mu + "\n");
      // How long a run goes and how densely it writes rows do not make a point.
      if (seed == 2)
        scene.replace(scene.find("end_time = 0.01"), 15,
                      "end_time = 0.02\nmetrics_interval = 0.0001");
      write_text(d / "scene.toml", scene);
      dirs.push_back(d);
    }
  std::string error;
  auto runs = load_runs(dirs, &error);
  ASSERT_TRUE(runs) << error;
  const auto groups = group_runs(*runs);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].label, "viscosity = 0.018");  // P_I does not vary: not in the label
  EXPECT_EQ(groups[1].label, "viscosity = 0.036");
  ASSERT_EQ(groups[1].runs.size(), 2u);
  EXPECT_EQ(groups[1].runs[0]->seed, 1u);
  EXPECT_EQ(groups[1].runs[1]->seed, 2u);
  EXPECT_EQ(groups[1].point,
            (std::vector<std::pair<std::string, std::string>>{{"gas.viscosity", "0.036"}}));
  FiguresOptions opt;
  opt.out_dir = tmp.path() / "figs";
  opt.gnuplot = "";
  std::ostringstream log;
  write_figures(*runs, opt, log);
  const std::string json = read_text(opt.out_dir / "figures.json");
  const nlohmann::ordered_json g1 = nlohmann::ordered_json::parse(json).at("groups").at(1);
  EXPECT_EQ(g1.at("label"), "viscosity = 0.036") << json;
  EXPECT_EQ(g1.at("point"), nlohmann::ordered_json::parse(R"({"gas.viscosity": "0.036"})"));
  EXPECT_EQ(g1.at("injection_pressure_Pa"), 100000.0);
  EXPECT_EQ(g1.at("seeds"), nlohmann::ordered_json::parse("[1, 2]"));
  // Issue Q: with the keys' units (the caller's, from the scene's key table) the legends carry
  // them; a pure number ("1") gets none.
  const std::map<std::string, std::string> units = {{"gas.viscosity", "Pa s"}};
  EXPECT_EQ(group_runs(*runs, &units)[1].label, "viscosity = 0.036 Pa s");
  const std::map<std::string, std::string> none = {{"gas.viscosity", "1"}};
  EXPECT_EQ(group_runs(*runs, &none)[1].label, "viscosity = 0.036");
  opt.key_units = units;
  opt.out_dir = tmp.path() / "figs_units";
  write_figures(*runs, opt, log);
  EXPECT_NE(read_text(opt.out_dir / "fig4_tip.gp").find("\"viscosity = 0.036 Pa s (2 seeds)\""),
            std::string::npos);
  opt.key_units.clear();
  opt.out_dir = tmp.path() / "figs";
  const std::string csv = read_text(opt.out_dir / "fig4_tip.csv");
  EXPECT_NE(csv.find("\n1,100000,"), std::string::npos);  // a second curve
  EXPECT_EQ(csv.find("\n2,"), std::string::npos);         // and no third
  // P_I alone varies: one group per P_I, labelled by it, as before grids.
  const std::vector<fs::path> by_p = {make_run(tmp.path() / "p", 1e5, 1),
                                      make_run(tmp.path() / "p", 2e5, 1)};
  auto pr = load_runs(by_p, &error);
  ASSERT_TRUE(pr) << error;
  const auto pg = group_runs(*pr);
  ASSERT_EQ(pg.size(), 2u);
  EXPECT_EQ(pg[1].label, "P_I = 200 kPa");
  EXPECT_TRUE(pg[1].point.empty());
}

// The curves run in the order of the varied values as numbers: p0 = 50000 before 100000
// (as text it would come after).
// Issue Q 6: the README's sweep example fitted one beta over runs at two viscosities. Runs that
// vary another key besides P_I get no pooled beta; figures.json and the log say why.
TEST(MakeFigures, NoBetaIsFittedOverRunsThatVaryAnotherKey) {
  TempDir tmp("pooled");
  std::vector<fs::path> dirs;
  for (const char* mu : {"0.018", "0.036"})
    for (double p : {1e5, 2e5}) {
      const fs::path d = make_run(tmp.path() / (std::string("mu") + mu), p, 1);
      std::string scene = read_text(d / "scene.toml");
      scene.replace(scene.find("ramp_time"), 0, std::string("viscosity = ") + mu + "\n");
      write_text(d / "scene.toml", scene);
      dirs.push_back(d);
    }
  std::string err;
  auto req = request(dirs, tmp.path() / "fig");
  req.gnuplot.clear();
  run_figures(req, &err);
  EXPECT_NE(err.find("beta not fitted: the runs vary gas.viscosity besides P_I"), std::string::npos)
      << err;
  EXPECT_TRUE(std::isnan(fit_value(read_text(tmp.path() / "fig" / "figures.json"), "beta")));
  // One viscosity's runs alone: fitted.
  req.runs = {dirs[0], dirs[1]};
  req.out_dir = tmp.path() / "fig1";
  run_figures(req, &err);
  EXPECT_NEAR(fit_value(read_text(tmp.path() / "fig1" / "figures.json"), "beta"), 0.5, 0.05) << err;
}

TEST(RunGroups, OrderedByTheValuesAsNumbers) {
  TempDir tmp("order");
  std::vector<RunData> runs;
  for (const char* p0 : {"400000.0", "100000.0", "50000.0"}) {
    const fs::path d = make_run(tmp.path() / (std::string("p") + p0), 2e5, 1);
    std::string scene = read_text(d / "scene.toml");
    write_text(d / "scene.toml",
               scene.replace(scene.find("p0 = 100000.0"), 13, std::string("p0 = ") + p0));
    std::string error;
    auto r = read_run(d, &error);
    ASSERT_TRUE(r) << error;
    runs.push_back(std::move(*r));
  }
  const auto groups = group_runs(runs);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].label, "p0 = 50000");
  EXPECT_EQ(groups[1].label, "p0 = 100000");
  EXPECT_EQ(groups[2].label, "p0 = 400000");
}

TEST(SeedStats, SeedsWhoseOutputTimesDifferByAStepStillAlign) {
  TempDir tmp("jitter");
  std::vector<fs::path> dirs = {make_run(tmp.path(), 1e5, 0, 0.03, 41, 0.0),
                                make_run(tmp.path(), 1e5, 1, 0.03, 41, 6e-8),
                                make_run(tmp.path(), 1e5, 2, 0.03, 41, -6e-8)};
  std::string error;
  auto runs = load_runs(dirs, &error);
  ASSERT_TRUE(runs) << error;
  auto groups = group_runs(*runs);
  SeedStats s = seed_stats(groups[0], Metric::tip_y);
  EXPECT_EQ(s.t.size(), 41u);  // the last time too, though one seed ends 6e-8 s earlier
  EXPECT_NEAR(s.mean.back(), 2.0 * 9.5e-3, 1e-6);  // one seed clamped to its last output
  std::ostringstream log;
  FiguresOptions opt;
  opt.out_dir = tmp.path() / "figs";
  opt.gnuplot = "";
  write_figures(*runs, opt, log);
  EXPECT_EQ(log.str().find("before other seeds"), std::string::npos) << log.str();
}

TEST(MakeFigures, WritesFiguresAndTheFittedBeta) {
  TempDir tmp("cli");
  std::vector<fs::path> runs;
  for (double p : {0.5e5, 1e5, 1.5e5, 2e5, 2.5e5, 3e5})
    for (int seed : {1, 2, 3}) runs.push_back(make_run(tmp.path() / "runs", p, seed));
  const fs::path out = tmp.path() / "figs";
  const bool have_gnuplot = !find_program("gnuplot").empty();
  std::string err;
  int code = run_figures(request(runs, out), &err);
  EXPECT_EQ(code, have_gnuplot ? 0 : 1) << err;

  for (const char* stem : {"fig4_tip", "fig5_tip_scaled", "fig6_k_mean"}) {
    EXPECT_GT(fs::file_size(out / (std::string(stem) + ".csv")), 100u) << stem;
    std::string gp = read_text(out / (std::string(stem) + ".gp"));
    EXPECT_NE(gp.find(std::string(stem) + ".csv"), std::string::npos) << stem;
    // Typeset for a paper: no title inside the plot, the key outside the axes, subscripts.
    EXPECT_EQ(gp.find("set title"), std::string::npos) << stem;
    EXPECT_NE(gp.find("set key outside"), std::string::npos) << stem;
    EXPECT_NE(gp.find("{/:Italic P}_{I} = 50 kPa (3 seeds)"), std::string::npos) << stem;
    if (have_gnuplot) {
      EXPECT_TRUE(is_png(out / (std::string(stem) + ".png"))) << stem;
      EXPECT_EQ(read_text(out / (std::string(stem) + ".pdf")).substr(0, 5), "%PDF-") << stem;
    }
  }
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();

  std::string json = read_text(out / "figures.json");
  EXPECT_NEAR(fit_value(json, "beta"), 0.5, 1e-6) << json.substr(0, 2000);
  // The fitted beta heads fig. 4's key, typeset.
  EXPECT_NE(read_text(out / "fig4_tip.gp").find(": β = 0.500 ± 0.0"), std::string::npos);
  EXPECT_LT(fit_value(json, "beta_uncertainty"), 0.05);
  // Window: after the 0.5 ms delay, and before the fastest run (P_I = 3e5 Pa, seed factor 1.04:
  // Y = 2 sqrt(3) 1.04 (t - 0.5 ms)) reaches 0.8 x 3 cm at 7.16 ms; outputs every 0.25 ms.
  EXPECT_GT(fit_value(json, "t_begin_s"), 5e-4);
  EXPECT_NEAR(fit_value(json, "t_end_s"), 7.0e-3, 1e-9);
  // Seed by seed: each seed's factor scales all its pressures alike, so every seed alone gives
  // 0.5 too, over the same window; figures.json is valid JSON (nlohmann reads it).
  const nlohmann::json doc = nlohmann::json::parse(json);
  const nlohmann::json& by_seed = doc.at("beta_fit").at("by_seed");
  ASSERT_EQ(by_seed.at("seeds"), nlohmann::json::parse("[1, 2, 3]"));
  for (const auto& b : by_seed.at("betas")) EXPECT_NEAR(b.get<double>(), 0.5, 1e-6);
  EXPECT_NEAR(by_seed.at("mean").get<double>(), 0.5, 1e-6);
  EXPECT_LT(by_seed.at("stddev").get<double>(), 1e-6);
  EXPECT_TRUE(by_seed.at("unfitted_seeds").empty());
  EXPECT_EQ(doc.at("aerofrac").at("version"), version());  // what made the figures
  for (const auto& g : doc.at("groups"))  // one group per P_I, each of the three seeds
    EXPECT_EQ(g.at("seeds"), nlohmann::json::parse("[1, 2, 3]")) << g.dump();
  EXPECT_TRUE(doc.at("aerofrac").at("libraries").contains("fftw"));
  // No frames in these runs: the montages are recorded as not drawn, which is not an error.
  EXPECT_NE(json.find("\"id\": \"fig2\""), std::string::npos);
  EXPECT_NE(json.find("density montage not made"), std::string::npos);

  // Fig. 5 collapses: the scaled tips at one time agree across P_I before the cap.
  std::string fig5 = read_text(out / "fig5_tip_scaled.csv");
  std::istringstream lines(fig5);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("group,P_I_Pa,t_ms,tip_scaled_cm_mean", 0), 0u) << line;
  int checked = 0;
  while (std::getline(lines, line)) {
    double g, p, t, mean;
    char c;
    std::istringstream ls(line);
    ls >> g >> c >> p >> c >> t >> c >> mean;
    if (std::abs(t - 5.0) < 1e-9) {
      EXPECT_NEAR(mean, 100 * 2.0 * 4.5e-3, 1e-6) << line;  // cm
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6);
}

// Writes RUN/frames for every metrics row of a run made by make_run, as `aerofrac run` does.
void write_frames(const fs::path& run, int rows, double p) {
  render::RenderDef def;
  def.long_side_px = 128;
  def.density_from_grid = true;
  render::FrameSeries frames(def, run / "frames");
  Field2D rho(24, 24, 0.03 / 24, 0.03 / 24, 0.42), pn(24, 24, 0.03 / 24, 0.03 / 24, 0.0);
  std::vector<double> x = {0.01}, y = {0.01}, r = {70e-6};
  for (int k = 0; k < rows; ++k) {
    for (int j = 0; j < std::min(k, 24); ++j) rho(12, j) = 0.05;  // a growing finger
    render::FrameInput in;
    in.width_m = 0.03;
    in.length_m = 0.03;
    in.time_s = 2.5e-4 * k;
    in.injection_pressure = p;
    in.grains = {x, y, r};
    in.solid_fraction = &rho;
    in.pressure_norm = &pn;
    frames.write(k, in);
  }
}

TEST(MakeFigures, DrawsTheMontagesFromTheRunsFrames) {
  TempDir tmp("montage");
  std::vector<fs::path> runs;
  try {
    for (double p : {1e5, 2e5}) {
      fs::path run = make_run(tmp.path(), p, 1, 0.03, 9);
      write_frames(run, 9, p);
      runs.push_back(run);
    }
  } catch (const std::runtime_error& e) {
    // Only a machine without an OSMesa context is a reason to skip; any other renderer error
    // would leave figs. 2 and 3 undrawn for users too.
    if (std::string(e.what()).find("OSMesa") != std::string::npos)
      GTEST_SKIP() << "no OSMesa context here: " << e.what();
    FAIL() << "writing frames failed: " << e.what();
  }
  const fs::path out = tmp.path() / "figs";
  figures::FiguresRequest req = request(runs, out);
  req.montage_times = {0.0005, 0.001, 0.002};
  std::string err;
  int code = run_figures(req, &err);
  EXPECT_EQ(code, find_program("gnuplot").empty() ? 1 : 0) << err;
  EXPECT_TRUE(is_png(out / "fig2_density.png")) << err;
  EXPECT_TRUE(is_png(out / "fig3_pressure.png")) << err;
  std::string json = read_text(out / "figures.json");
  EXPECT_NE(json.find("\"png\": \"fig2_density.png\""), std::string::npos) << json;
  EXPECT_NE(json.find("columns at t = 0.5, 1, 2 ms"), std::string::npos) << json;
  if (!find_program("gnuplot").empty()) {
    // Beside each montage a PDF of it, at the image's own aspect, and its script.
    for (const char* stem : {"fig2_density", "fig3_pressure"}) {
      EXPECT_EQ(read_text(out / (std::string(stem) + ".pdf")).substr(0, 5), "%PDF-") << stem;
      EXPECT_NE(json.find(std::string("\"pdf\": \"") + stem + ".pdf\""), std::string::npos);
      EXPECT_NE(read_text(out / (std::string(stem) + ".gp")).find("set size ratio -1"),
                std::string::npos);
    }
  }
}

TEST(MakeFigures, WithoutGnuplotStillWritesDataAndScripts) {
  TempDir tmp("nognuplot");
  figures::FiguresRequest req =
      request({make_run(tmp.path(), 1e5, 1), make_run(tmp.path(), 2e5, 1)}, tmp.path() / "figs");
  req.gnuplot = "/nonexistent/gnuplot";
  std::string err;
  EXPECT_EQ(run_figures(req, &err), 1);
  EXPECT_NE(err.find("gnuplot not found"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(tmp.path() / "figs" / "fig4_tip.csv"));
  EXPECT_TRUE(fs::exists(tmp.path() / "figs" / "fig4_tip.gp"));
  EXPECT_FALSE(fs::exists(tmp.path() / "figs" / "fig4_tip.png"));
  std::string json = read_text(tmp.path() / "figs" / "figures.json");
  EXPECT_NEAR(fit_value(json, "beta"), 0.5, 1e-6);
  EXPECT_NE(json.find("\"drawn\": false"), std::string::npos);
}

TEST(MakeFigures, BadInputExitsWithTwoAndNamesTheFile) {
  TempDir tmp("clibad");
  fs::path good = make_run(tmp.path(), 1e5, 1);
  fs::path out = tmp.path() / "figs";
  std::string err;
  EXPECT_EQ(run_figures(request({good, tmp.path() / "missing"}, out), &err), 2);
  EXPECT_NE(err.find("missing"), std::string::npos) << err;

  fs::path bad = make_run(tmp.path(), 2e5, 1);
  write_text(bad / "metrics.csv", "t,k_mean\n0,0\n");
  EXPECT_EQ(run_figures(request({good, bad}, out), &err), 2);
  EXPECT_NE(err.find((bad / "metrics.csv").string()), std::string::npos) << err;
  EXPECT_NE(err.find("tip_y"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "figures.json"));  // nothing written on bad input

  fs::path nometrics = make_run(tmp.path(), 3e5, 1);
  fs::remove(nometrics / "metrics.csv");
  EXPECT_EQ(run_figures(request({nometrics}, out), &err), 2);
  EXPECT_NE(err.find((nometrics / "metrics.csv").string()), std::string::npos) << err;

  // A window that ends before it begins is refused before anything is read or written.
  figures::FiguresRequest req = request({good}, out);
  req.window.t_min = 0.02;
  EXPECT_EQ(run_figures(req, &err), 2);
  EXPECT_NE(err.find("--fit-t-max (0.01) must be above --fit-t-min (0.02)"), std::string::npos)
      << err;
  req.window.t_min = 0.0;
  req.window.y_max_fraction = 1.5;
  EXPECT_EQ(run_figures(req, &err), 2);
  EXPECT_NE(err.find("--fit-y-max (1.5) must be in [0, 1]"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "figures.json"));
}

}  // namespace
}  // namespace af::analysis
