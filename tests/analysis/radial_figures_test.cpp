// The figures of radial runs (issue P, item 4): from run folders made here, with known tips,
// dimensions and a last field whose fingers are drawn, the CSVs hold those values; radial and
// channel runs together are refused.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/radial_figures.hpp"
#include "analysis_test_util.hpp"
#include "figures/make_figures.hpp"
#include "io/atomic_file.hpp"

namespace af::analysis {
namespace {

constexpr double kR = 0.01, kHole = 0.001;

// A radial run folder: R_t = v t (v grows with P_I), dimensions 1.5 then 1.6, and, when `arms`,
// a last field of `arms` straight fingers 0.4 mm wide reaching 6 mm from the centre.
fs::path make_radial_run(const fs::path& root, double p, int seed, int arms) {
  const fs::path dir =
      root / ("r" + std::to_string(static_cast<int>(p)) + "_s" + std::to_string(seed));
  fs::create_directories(dir / "fields");
  std::ostringstream scene;
  scene << "[cell]\nshape = \"radial\"\nradius = " << kR << "\nhole_radius = " << kHole
        << "\nwidth = 0.02\nlength = 0.02\n\n[grains]\nrho_s0 = 0.42\n\n"
        << "[gas]\ninjection_pressure = " << p << "\n\n[run]\nseed = " << seed << "\n";
  write_text(dir / "scene.toml", scene.str());
  std::string csv =
      "t,step,kinetic_energy,max_overlap_rel,contacts_per_grain,gas_mass,gas_mass_in,"
      "gas_mass_out,mass_balance_rel,p_max,p_mean,gas_substeps,solver_iterations,"
      "solver_residual,tip_radius,invaded_area,finger_count,finger_width,compacted_radius,"
      "dimension_box,dimension_mass,rebuilds,wall_s\n";
  const double v = 2.0 * std::sqrt(p / 1e5) * (1.0 + 0.01 * seed);
  for (int k = 0; k <= 4; ++k) {
    const double t = 2.5e-4 * k;
    csv += std::to_string(t) + "," + std::to_string(100 * k) +
           ",0,0,4,1e-6,0,0,0,2e5,1.5e5,0,0,0," + fmt::format("{}", v * t) + ",1e-6," +
           (k < 2 ? "nan,nan" : "4,0.001") + ",0.008," + (k < 4 ? "nan" : "1.5") + "," +
           (k < 3    ? "nan"
            : k == 3 ? "1.5"
                     : "1.6") +
           ",1,0.1\n";
  }
  write_text(dir / "metrics.csv", csv);
  if (arms > 0) {
    const int n = 400;
    const double h = 2 * kR / n;
    std::vector<double> f(static_cast<std::size_t>(n) * n, 0.42);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = (i + 0.5) * h - kR, y = (j + 0.5) * h - kR, r = std::hypot(x, y);
        for (int m = 0; m < arms; ++m) {
          const double a = 2 * M_PI * m / arms;
          const double along = x * std::cos(a) + y * std::sin(a);
          const double across = std::abs(-x * std::sin(a) + y * std::cos(a));
          if (along > 0 && across < 2e-4 && r < 0.006)
            f[static_cast<std::size_t>(j) * n + i] = 0.02;
        }
        if (r < 0.0015) f[static_cast<std::size_t>(j) * n + i] = 0.02;
      }
    write_text(dir / "fields" / "solid_fraction_00004.npy", npy_bytes(f.data(), n, n));
  }
  return dir;
}

// Column `c` of the CSV's rows (after the header).
std::vector<double> column(const std::string& csv, int c) {
  std::vector<double> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int k = 0; k <= c; ++k) std::getline(row, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

TEST(RadialFigures, TheTipTheFingersAgainstRadiusAndTheDimensions) {
  TempDir tmp("radial_figures");
  std::vector<fs::path> dirs;
  for (double p : {5e4, 2e5})
    for (int seed : {1, 2}) dirs.push_back(make_radial_run(tmp.path(), p, seed, p > 1e5 ? 6 : 0));
  std::string error;
  auto runs = load_runs(dirs, &error);
  ASSERT_TRUE(runs) << error;
  ASSERT_TRUE(runs->front().radial);
  EXPECT_TRUE(runs->front().tip_y.empty());
  FiguresOptions opt;
  opt.out_dir = tmp.path() / "figures";
  opt.gnuplot = "";  // the data and scripts
  std::ostringstream log;
  const FiguresResult res = write_radial_figures(*runs, opt, log);
  EXPECT_EQ(res.exit_code, 0) << log.str();
  ASSERT_EQ(res.figures.size(), 4u);

  // R_t(t): a group per P_I, the seeds' mean.
  const std::string tip_t = read_text(opt.out_dir / "radial_tip_t.csv");
  const std::vector<double> group = column(tip_t, 0), mean = column(tip_t, 3);
  ASSERT_EQ(group.size(), 10u) << tip_t;              // 2 groups x 5 rows
  const double v200 = 2.0 * std::sqrt(2.0) * 1.015;   // the two seeds' mean speed, m/s
  EXPECT_NEAR(mean.back(), v200 * 1e-3 * 1e3, 1e-6);  // at t = 1 ms, in mm
  // R_t against P_I at the common end: a row per run.
  const std::string tip_pi = read_text(opt.out_dir / "radial_tip_pi.csv");
  EXPECT_EQ(column(tip_pi, 0), (std::vector<double>{50, 50, 200, 200}));
  EXPECT_NEAR(column(tip_pi, 3)[3], 2.0 * std::sqrt(2.0) * 1.02 * 1e-3 * 1e3, 1e-6);
  // The six drawn arms, crossed by every circle between the cavity and their tips; none
  // beyond. The runs without fields have no profile.
  const std::string fingers = read_text(opt.out_dir / "radial_fingers_r.csv");
  const std::vector<double> r = column(fingers, 2), count = column(fingers, 3);
  ASSERT_FALSE(r.empty()) << fingers;
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (r[k] > 2.0 && r[k] < 5.8) {
      EXPECT_EQ(count[k], 6.0) << "r = " << r[k] << " mm";
    }
    EXPECT_LE(r[k], 6.05) << "a circle beyond the tips";
  }
  EXPECT_EQ(column(fingers, 1), std::vector<double>(r.size(), 2e5));
  // The dimensions at the last row that has them: box 1.5 (only the last row), mass 1.6.
  const std::string dims = read_text(opt.out_dir / "radial_dimension.csv");
  EXPECT_EQ(column(dims, 2), std::vector<double>(4, 1.5));
  EXPECT_EQ(column(dims, 3), std::vector<double>(4, 1.6));
  const auto j = nlohmann::json::parse(read_text(opt.out_dir / "figures.json"));
  EXPECT_EQ(j.at("shape"), "radial");
  ASSERT_EQ(j.at("runs").size(), 4u);
  EXPECT_EQ(j.at("runs")[0].at("finger_count"), 4.0);
  EXPECT_TRUE(j.at("runs")[0].at("fields_profile_t_s").is_null());
  EXPECT_NEAR(j.at("runs")[3].at("fields_profile_t_s").get<double>(), 1e-3, 1e-9);
}

TEST(RadialFigures, RadialAndChannelRunsTogetherAreRefused) {
  TempDir tmp("radial_mixed");
  const fs::path radial = make_radial_run(tmp.path(), 1e5, 1, 0);
  const fs::path channel = tmp.path() / "channel";
  fs::create_directories(channel);
  write_text(channel / "scene.toml", "[gas]\ninjection_pressure = 1e5\n[run]\nseed = 1\n");
  write_text(channel / "metrics.csv", "t,tip_y,k_mean\n0,0,0\n1e-4,1e-3,0\n");
  figures::FiguresRequest req;
  req.runs = {radial, channel};
  req.out_dir = tmp.path() / "figures";
  req.gnuplot = "";
  std::ostringstream log;
  EXPECT_EQ(figures::make_figures(req, log), 2);
  EXPECT_NE(log.str().find("1 of the 2 runs are radial"), std::string::npos) << log.str();
  EXPECT_FALSE(fs::exists(req.out_dir / "figures.json"));
  // A radial table without its tip column names what it lacks.
  write_text(radial / "metrics.csv", "t,tip_y\n0,0\n");
  std::string error;
  EXPECT_FALSE(read_run(radial, &error));
  EXPECT_NE(error.find("no column 'tip_radius'"), std::string::npos) << error;
}

}  // namespace
}  // namespace af::analysis
