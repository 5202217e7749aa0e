// Which runs finger, the tip speed on the linear stretch, and the figures that leave the runs
// that do not finger out of their fits (issue O, item 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/figures.hpp"
#include "analysis/fingering.hpp"
#include "analysis/tip_speed.hpp"
#include "analysis_test_util.hpp"

namespace af::analysis {
namespace {

RunData run_with_gap(double gap_fraction, int rows = 40) {
  RunData r;
  for (int k = 0; k < rows; ++k) {
    r.t.push_back(2.5e-4 * k);
    r.tip_y.push_back(1e-3 * k);
    r.k_mean.push_back(k > 0 ? 2000.0 : 0.0);
    r.gap_depth.push_back(gap_fraction * 1e-3 * k);
  }
  return r;
}

TEST(Fingering, TheGapsShareOfTheTipSaysWhetherARunFingers) {
  const FingeringClass f = classify_fingering(run_with_gap(0.1));
  EXPECT_EQ(f.kind, FingeringKind::fingers);
  EXPECT_NEAR(f.gap_fraction, 0.1, 1e-12);
  // Y_t from 0.1 to 0.9 of its largest value, 39 mm: rows 4 to 35.
  EXPECT_EQ(f.rows, 32);
  EXPECT_EQ(classify_fingering(run_with_gap(0.6)).kind, FingeringKind::pushed);
  EXPECT_EQ(classify_fingering(run_with_gap(kPushedGapFraction)).kind, FingeringKind::pushed);
  EXPECT_EQ(classify_fingering(run_with_gap(0.39)).kind, FingeringKind::fingers);
}

TEST(Fingering, TheMedianOverTheGrowthNotTheStartOrTheArrest) {
  RunData r = run_with_gap(0.1);
  // All gap while the tip is short, and the gap deepening once the tips stop: both left out.
  for (int k = 0; k < 4; ++k) r.gap_depth[k] = r.tip_y[k];
  for (int k = 36; k < 40; ++k) r.gap_depth[k] = r.tip_y[k];
  EXPECT_EQ(classify_fingering(r).kind, FingeringKind::fingers);
  // A minority of odd rows inside the growth does not move a median.
  for (int k = 4; k < 14; ++k) r.gap_depth[k] = r.tip_y[k];
  EXPECT_EQ(classify_fingering(r).kind, FingeringKind::fingers);
  for (int k = 14; k < 24; ++k) r.gap_depth[k] = r.tip_y[k];
  EXPECT_EQ(classify_fingering(r).kind, FingeringKind::pushed);
  // NaN rows (written before the column existed, by a resumed run) are skipped.
  RunData n = run_with_gap(0.6);
  for (int k = 0; k < 30; ++k) n.gap_depth[k] = std::nan("");
  EXPECT_EQ(classify_fingering(n).kind, FingeringKind::pushed);
}

TEST(Fingering, WithoutTheColumnOrEnoughRowsItIsUnknown) {
  RunData r = run_with_gap(0.1);
  r.gap_depth.clear();
  const FingeringClass c = classify_fingering(r);
  EXPECT_EQ(c.kind, FingeringKind::unknown);
  EXPECT_NE(c.reason.find("gap_depth"), std::string::npos);
  EXPECT_EQ(classify_fingering(run_with_gap(0.1, 3)).kind, FingeringKind::unknown);
  EXPECT_STREQ(fingering_name(FingeringKind::pushed), "pushed");
}

TEST(TipSpeed, TheSlopeOfTheLinearStretchWithoutTheStartUp) {
  std::vector<double> t, y;
  // A quadratic start-up to 1 ms (tip 1 mm), then 5 m/s.
  for (int k = 0; k <= 60; ++k) {
    const double tt = 1e-4 * k;
    t.push_back(tt);
    y.push_back(tt < 1e-3 ? 1e-3 * (tt / 1e-3) * (tt / 1e-3) * 0.5 : 5e-4 + 5.0 * (tt - 1e-3));
  }
  // Over the whole window the start-up bends the fit; from a fifth of Y_t(t_end) = 25.5 mm it is
  // the line.
  const TipSpeed s = tip_speed(t, y, 0.0, 5.0e-3);
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.speed, 5.0, 1e-9);
  EXPECT_GE(s.t_first, 1e-3);
  EXPECT_NEAR(s.t_last, 5.0e-3, 1e-12);
  const TipSpeed whole = tip_speed(t, y, 0.0, 5.0e-3, 0.0);
  EXPECT_GT(std::abs(whole.speed - 5.0), 0.05);
  // Fewer than 3 points, or no tip at the window's end: none.
  EXPECT_FALSE(tip_speed(t, y, 4.85e-3, 5.0e-3).ok);
  std::vector<double> zero(t.size(), 0.0);
  EXPECT_FALSE(tip_speed(t, zero, 0.0, 5.0e-3).ok);
}

// A run folder whose tip grows as v t with v = 2 m/s sqrt(P_I / 100 kPa) after 0.5 ms, and a gap
// of gap_fraction of it.
fs::path make_run(const fs::path& root, double p, int seed, double gap_fraction,
                  double speed_factor = 1.0) {
  fs::path dir = root / ("p" + std::to_string(static_cast<int>(p)) + "_s" + std::to_string(seed));
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml")
      << "[cell]\nwidth = 0.03\nlength = 0.03\n\n[gas]\ninjection_pressure = " << p
      << "\n\n[run]\nend_time = 0.01\nseed = " << seed << "\n";
  std::ofstream csv(dir / "metrics.csv");
  csv.precision(12);
  csv << "t,tip_y,k_mean,gap_depth,finger_length,branch_points\n";
  const double seed_factor = 1.0 + 0.03 * (seed - 1);
  for (int k = 0; k <= 40; ++k) {
    const double t = 2.5e-4 * k;
    const double y = std::min(
        0.027, 2.0 * speed_factor * std::sqrt(p / 1e5) * std::max(0.0, t - 5e-4) * seed_factor);
    csv << t << "," << y << "," << (y > 0 ? 2000 : 0) << "," << gap_fraction * y << "," << 3 * y
        << ",2\n";
  }
  return dir;
}

TEST(MakeFigures, RunsThatDoNotFingerAreLeftOutOfEveryFit) {
  TempDir tmp("pushed");
  std::vector<fs::path> dirs;
  for (int seed : {1, 2}) {
    for (double p : {1e5, 2e5, 3e5}) dirs.push_back(make_run(tmp.path(), p, seed, 0.1));
    // 50 kPa pushed off the inlet, and slow: pooled in, it would pull beta and the exponent up.
    dirs.push_back(make_run(tmp.path(), 0.5e5, seed, 0.6, 0.5));
  }
  std::string error;
  auto runs = load_runs(dirs, &error);
  ASSERT_TRUE(runs) << error;
  FiguresOptions opt;
  opt.out_dir = tmp.path() / "figs";
  opt.gnuplot = "";  // the data and scripts: what is asserted
  std::ostringstream log;
  const FiguresResult res = write_figures(*runs, opt, log);
  EXPECT_EQ(res.exit_code, 0) << log.str();
  ASSERT_EQ(res.fingering.size(), 8u);
  for (std::size_t r = 0; r < runs->size(); ++r)
    EXPECT_EQ(res.fingering[r].kind, (*runs)[r].injection_pressure < 0.6e5 ? FingeringKind::pushed
                                                                           : FingeringKind::fingers)
        << (*runs)[r].dir;
  ASSERT_TRUE(res.beta.ok) << res.beta.reason;
  EXPECT_EQ(res.beta.runs, 6);
  EXPECT_NEAR(res.beta.beta, 0.5, 1e-6);
  ASSERT_TRUE(res.beta_all_runs.ok);
  EXPECT_GT(res.beta_all_runs.beta, 0.6);  // what pooling the pushed runs would have said
  ASSERT_TRUE(res.speed_exponent);
  EXPECT_NEAR(res.speed_exponent->beta, 0.5, 1e-6);
  EXPECT_EQ(res.speed_exponent->points, 6);
  EXPECT_NE(log.str().find("left out"), std::string::npos) << log.str();

  const nlohmann::json doc = nlohmann::json::parse(read_text(opt.out_dir / "figures.json"));
  EXPECT_DOUBLE_EQ(doc.at("fingering").at("threshold").get<double>(), kPushedGapFraction);
  int pushed = 0;
  for (const auto& r : doc.at("fingering").at("runs")) pushed += r.at("class") == "pushed";
  EXPECT_EQ(pushed, 2);
  EXPECT_NEAR(doc.at("tip_speed").at("exponent").get<double>(), 0.5, 1e-6);
  // Each group's speed: 2 m/s sqrt(P_I / 1e5 Pa), times the mean seed factor 1.015.
  for (const auto& g : doc.at("tip_speed").at("groups")) {
    const double p = g.at("injection_pressure_Pa").get<double>();
    const double f = p < 0.6e5 ? 0.5 : 1.0;
    EXPECT_NEAR(g.at("mean_m_per_s").get<double>(), 2.0 * f * std::sqrt(p / 1e5) * 1.015, 1e-6)
        << g.dump();
  }
  EXPECT_TRUE(doc.contains("beta_fit_all_runs"));
  EXPECT_NEAR(doc.at("beta_fit").at("beta").get<double>(), 0.5, 1e-6);
  // The keys of figs. 4 and 5 print the fit of the fingering runs and say what was left out.
  for (const char* gp : {"fig4_tip.gp", "fig5_tip_scaled.gp"}) {
    const std::string s = read_text(opt.out_dir / gp);
    EXPECT_NE(s.find("β = 0.500"), std::string::npos) << gp;
    EXPECT_NE(s.find("without {/:Italic P}_{I} = 50 kPa"), std::string::npos) << gp;
  }
  // beta(t) as a curve, of the fingering runs (set 0, 0.5 at every time) and of all (set 1).
  std::istringstream fig7(read_text(opt.out_dir / "fig7_beta_t.csv"));
  std::string line;
  std::getline(fig7, line);
  EXPECT_EQ(line, "set,t_ms,beta,stderr");
  int set0 = 0, set1 = 0;
  while (std::getline(fig7, line)) {
    int set;
    double t, b;
    char c;
    std::istringstream ls(line);
    ls >> set >> c >> t >> c >> b;
    // Inside the window; beyond it the fastest tips reach their cap and beta(t) bends.
    if (set == 0 && t <= res.beta.t_end * 1e3 + 1e-9) {
      EXPECT_NEAR(b, 0.5, 1e-6) << line;
    }
    (set == 0 ? set0 : set1) += 1;
  }
  EXPECT_GE(set0, 10);
  EXPECT_GE(set1, 10);
  // The speeds, one row per run with its class.
  const std::string fig8 = read_text(opt.out_dir / "fig8_tip_speed.csv");
  EXPECT_EQ(std::count(fig8.begin(), fig8.end(), '\n'), 9);
  EXPECT_NE(fig8.find("\n50,1,"), std::string::npos) << fig8;
}

TEST(MakeFigures, RunsWithoutTheGapColumnAreFittedAsBeforeAndMarkedUnknown) {
  TempDir tmp("unknown");
  std::vector<fs::path> dirs;
  for (double p : {1e5, 2e5, 3e5}) {
    const fs::path d = make_run(tmp.path(), p, 1, 0.1);
    // The metrics of a run from before the shape columns.
    std::string text = read_text(d / "metrics.csv"), out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      out += line.substr(0, line.find(',', line.find(',', line.find(',') + 1) + 1)) + "\n";
    std::ofstream(d / "metrics.csv") << out;
    dirs.push_back(d);
  }
  std::string error;
  auto runs = load_runs(dirs, &error);
  ASSERT_TRUE(runs) << error;
  EXPECT_TRUE(runs->front().gap_depth.empty());
  FiguresOptions opt;
  opt.out_dir = tmp.path() / "figs";
  opt.gnuplot = "";
  std::ostringstream log;
  const FiguresResult res = write_figures(*runs, opt, log);
  for (const FingeringClass& c : res.fingering) EXPECT_EQ(c.kind, FingeringKind::unknown);
  EXPECT_NEAR(res.beta.beta, 0.5, 1e-6);
  EXPECT_FALSE(res.beta_all_runs.ok);
  const nlohmann::json doc = nlohmann::json::parse(read_text(opt.out_dir / "figures.json"));
  EXPECT_EQ(doc.at("fingering").at("runs").at(0).at("class"), "unknown");
  EXPECT_FALSE(doc.contains("beta_fit_all_runs"));
}

}  // namespace
}  // namespace af::analysis
