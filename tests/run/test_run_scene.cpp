// run_scene on the tiny scene of the exactness guard: the on_step hook (the watchdog test's way
// of making a run unstable), and the folder it writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "coupling/watchdog.hpp"
#include "io/checkpoint.hpp"
#include "io/grain_dump.hpp"
#include "io/run_files.hpp"
#include "io/run_folder.hpp"
#include "run/checkpoint_writer.hpp"
#include "run/figures_writer.hpp"
#include "run/metrics_row.hpp"
#include "run/metrics_writer.hpp"
#include "run/output_writers.hpp"
#include "run/preflight.hpp"
#include "run/run_log.hpp"
#include "run/run_scene.hpp"
#include "run/start_grains.hpp"
#include "run/summary.hpp"
#include "scene/scene_parser.hpp"
#include "setup/setup.hpp"

namespace af::run {
namespace {
namespace fs = std::filesystem;

SceneDef tiny_scene() {
  return load_scene(std::nullopt,
                    {"cell.width=0.004", "cell.length=0.004", "run.end_time=1e-4",
                     "run.output_interval=1e-4", "render.enabled=false", "render.movie=false"});
}

RunOptions options(const std::string& name) {
  RunOptions opt;
  opt.out_dir = fs::path(testing::TempDir()) / ("af-run-" + std::to_string(::getpid()) + name);
  fs::remove_all(opt.out_dir);
  opt.threads = 1, opt.quiet = true, opt.progress = Progress::off;
  return opt;
}

// A metrics table's lines without their last column, wall_s: what two runs of a scene share.
std::vector<std::string> rows_but_wall(const std::string& csv) {
  std::vector<std::string> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(RunScene, OnStepSeesEveryStepAndTheRunKeepsItsGoldenHash) {
  RunOptions opt = options("-hook");
  std::vector<long> seen;
  opt.on_step = [&](Simulation& sim) { seen.push_back(sim.steps()); };
  const RunResult r = run_scene(tiny_scene(), opt);
  ASSERT_GT(r.steps, 2);
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(r.steps));
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], static_cast<long>(i) + 1);
  // The exactness guard's scene and hash (frames off: they do not touch the physics).
  EXPECT_EQ(r.state_hash, 0x1a0599ea4f436f51ULL);
  EXPECT_EQ(r.stop_reason, "end_time");
  const std::string metrics = read(opt.out_dir / "metrics.csv");
  EXPECT_EQ(metrics.rfind(metrics_header(), 0), 0u);
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 1 + 2);  // header, t = 0 and 1e-4
  EXPECT_NE(read(opt.out_dir / "summary.json").find("\"state_hash\": \"1a0599ea4f436f51\""),
            std::string::npos);
  EXPECT_TRUE(read_checkpoint(opt.out_dir / "checkpoint.bin").header.finished);
  fs::remove_all(opt.out_dir);
}

TEST(RunScene, ANanFromTheHookStopsTheRunWithTheLastGoodStateAsCheckpoint) {
  RunOptions opt = options("-nan");
  long nan_step = 0;
  opt.on_step = [&](Simulation& sim) {
    if (nan_step == 0) nan_step = sim.steps() + 5;  // five steps in
    if (sim.steps() == nan_step) sim.grains().store().vx[0] = NAN;
  };
  try {
    (void)run_scene(tiny_scene(), opt);
    ADD_FAILURE() << "the run went on with a NaN";
  } catch (const WatchdogError& e) {
    EXPECT_NE(std::string(e.what()).find("unstable at t = "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is kept in"), std::string::npos) << e.what();
  }
  const CheckpointHeader h = read_checkpoint(opt.out_dir / "checkpoint.bin").header;
  EXPECT_LT(h.step, nan_step);
  EXPECT_FALSE(h.finished);
  fs::remove_all(opt.out_dir);
}

// run.metrics_interval: rows at its multiples and at every output, the state untouched, and a
// run stopped half-way and resumed writes the same rows (but the wall times) as one that was not.
TEST(RunScene, DenserMetricsRowsKeepTheStateAndSurviveAResume) {
  auto scene = [](double end) {
    return load_scene(std::nullopt, {"cell.width=0.004", "cell.length=0.004",
                                     "run.end_time=" + std::to_string(end),
                                     "run.output_interval=1e-4", "run.metrics_interval=2.5e-5",
                                     "render.enabled=false", "render.movie=false"});
  };
  RunOptions whole = options("-dense");
  const RunResult a = run_scene(scene(1e-4), whole);
  EXPECT_EQ(a.state_hash, 0x1a0599ea4f436f51ULL);  // the rows do not touch the physics
  const std::vector<std::string> rows = rows_but_wall(read(whole.out_dir / "metrics.csv"));
  ASSERT_EQ(rows.size(), 1u + 5u) << read(whole.out_dir / "metrics.csv");  // t = 0 .. 1e-4
  for (std::size_t k = 1; k < rows.size(); ++k)
    EXPECT_NEAR(std::stod(rows[k]), 2.5e-5 * static_cast<double>(k - 1), 1e-7) << rows[k];
  RunOptions parts = options("-dense-resumed");
  run_scene(scene(6e-5), parts);
  parts.resume = true;
  const RunResult b = run_scene(scene(1e-4), parts);
  EXPECT_EQ(b.state_hash, a.state_hash);
  // The end at 6e-5 is off both grids: its own row; the resumed run drops it (as for outputs).
  EXPECT_EQ(rows_but_wall(read(parts.out_dir / "metrics.csv")), rows);
  fs::remove_all(whole.out_dir);
  fs::remove_all(parts.out_dir);
}

// A radial run's table has the radial columns (issue P, item 3), the pattern growing from the
// hole, and a resume rebuilds it from the checkpoint (the stall rule reads its tip_radius).
TEST(RunScene, ARadialRunsTableHasTheRadialColumnsAndResumes) {
  auto scene = [](double end) {
    return load_scene(std::nullopt,
                      {"cell.shape=\"radial\"", "cell.radius=0.003", "cell.hole_radius=6e-4",
                       "gas.injection_pressure=2e5", "run.end_time=" + std::to_string(end),
                       "run.output_interval=1e-4", "render.enabled=false", "render.movie=false"});
  };
  RunOptions whole = options("-radial");
  run_scene(scene(3e-4), whole);
  const std::string table = read(whole.out_dir / "metrics.csv");
  ASSERT_EQ(table.rfind(metrics_header(MetricsTable::radial), 0), 0u) << table;
  EXPECT_EQ(table.find("tip_y"), std::string::npos);
  const std::vector<std::string> rows = rows_but_wall(table);
  ASSERT_EQ(rows.size(), 1u + 4u) << table;
  // tip_radius is column 15: the pattern has left the hole by the last row.
  auto column = [](const std::string& row, int k) {
    std::size_t at = 0;
    for (int c = 0; c < k; ++c) at = row.find(',', at) + 1;
    return std::stod(row.substr(at));
  };
  EXPECT_GT(column(rows.back(), 14), 2e-4) << rows.back();
  EXPECT_GE(column(rows.back(), 14), column(rows[1], 14));
  // The summary names the tip by its coordinate too.
  const std::string summary = read(whole.out_dir / "summary.json");
  EXPECT_NE(summary.find("\"final_tip_radius\""), std::string::npos);
  EXPECT_EQ(summary.find("\"final_tip_y\""), std::string::npos);
  RunOptions parts = options("-radial-resumed");
  run_scene(scene(1.5e-4), parts);
  parts.resume = true;
  run_scene(scene(3e-4), parts);
  EXPECT_EQ(rows_but_wall(read(parts.out_dir / "metrics.csv")), rows);
  fs::remove_all(whole.out_dir);
  fs::remove_all(parts.out_dir);
}

// The tip-slowed rule reads a radial run's R_t, in the uninterrupted run as in a resumed one
// (whose growth comes back from the checkpoint's table): once Y_t's column (0 in a radial run)
// fed the first and R_t the second, and only the resumed run stopped early.
TEST(RunScene, ARadialRunsTipSlowedRuleIsTheSameResumed) {
  auto scene = [](double end) {
    return load_scene(
        std::nullopt,
        {"cell.shape=\"radial\"", "cell.radius=0.003", "cell.hole_radius=6e-4",
         "gas.injection_pressure=2e5", "run.end_time=" + std::to_string(end),
         "run.output_interval=5e-5", "run.stop_after_tip_stall=3e-4", "run.tip_stall_fraction=0.99",
         "render.enabled=false", "render.movie=false"});
  };
  RunOptions whole = options("-slowed");
  const RunResult a = run_scene(scene(1.2e-3), whole);
  EXPECT_EQ(a.stop_reason, "tip_slowed") << "the rule should end this run before 1.2 ms";
  EXPECT_LT(a.sim_time, 1.1e-3);
  RunOptions parts = options("-slowed-resumed");
  run_scene(scene(1.5e-4), parts);
  parts.resume = true;
  const RunResult b = run_scene(scene(1.2e-3), parts);
  EXPECT_EQ(b.stop_reason, a.stop_reason);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.state_hash, a.state_hash);
  fs::remove_all(whole.out_dir);
  fs::remove_all(parts.out_dir);
}

// run.figures: the run draws its own figures at the end (a radial run's four, with the fingers
// against the radius from its last field), and a rerun over the folder replaces them: they are
// the run's files, not a user's.
TEST(RunScene, ARunWithFiguresDrawsItsOwnAndARerunReplacesThem) {
  const SceneDef sc = load_scene(
      std::nullopt,
      {"cell.shape=\"radial\"", "cell.radius=0.003", "cell.hole_radius=6e-4",
       "gas.injection_pressure=2e5", "run.end_time=3e-4", "run.output_interval=1e-4",
       "run.dump_fields=true", "run.figures=true", "render.enabled=false", "render.movie=false"});
  RunOptions opt = options("-figures");
  run_scene(sc, opt);
  const fs::path fig = opt.out_dir / "figures";
  for (const char* f : {"radial_tip_t.csv", "radial_tip_pi.csv", "radial_fingers_r.csv",
                        "radial_dimension.csv", "figures.json", "radial_tip_t.gp"})
    EXPECT_TRUE(fs::exists(fig / f)) << f;
  EXPECT_NE(read(fig / "figures.json").find("\"shape\": \"radial\""), std::string::npos);
  // The fingers' profile from the last field: at least one circle.
  const std::string fingers = read(fig / "radial_fingers_r.csv");
  EXPECT_GE(std::count(fingers.begin(), fingers.end(), '\n'), 2) << fingers;
  opt.restart = true;
  run_scene(sc, opt);
  EXPECT_TRUE(fs::exists(fig / "radial_tip_t.csv"));
  fs::remove_all(opt.out_dir);
}

// The preflight weighs a radial cell by the annulus it fills, not the box around it: its count of
// grains is the packing's within 3 %, as the channel's is, and its memory for grains follows.
TEST(RunScene, ThePreflightCountsTheGrainsOfTheDomain) {
  for (const std::vector<std::string>& keys :
       {std::vector<std::string>{"cell.width=0.008", "cell.length=0.008"},
        std::vector<std::string>{"cell.shape=\"radial\"", "cell.radius=0.004",
                                 "cell.hole_radius=8e-4"}}) {
    const SceneSetup setup = resolve_scene(load_scene(std::nullopt, keys));
    const Simulation sim(setup);
    const double n = static_cast<double>(sim.info().grains);
    EXPECT_NEAR(setup.grains.expected_count, n, 0.03 * n) << keys.front();
    const MemoryEstimate m = estimate_memory(setup);
    EXPECT_DOUBLE_EQ(m.grains / setup.grains.expected_count,
                     estimate_memory(resolve_scene(load_scene(std::nullopt, {}))).grains /
                         resolve_scene(load_scene(std::nullopt, {})).grains.expected_count);
  }
}

// A new output is one writer: a toy that writes toy/toy_NNNNN.txt (the output's time and the
// grain count) at every output, handed to the run, is called at each output of the schedule
// with the simulation at that output; with its one entry in the run-file list, the folder rules
// clear its files (without it they are foreign, and a rerun is refused).
class ToyWriter final : public OutputWriter {
 public:
  std::string files_of() const override { return "toy"; }
  void prepare(const fs::path& dir) override { fs::create_directories(dir / "toy"); }
  void write(const OutputContext& c) override {
    char name[32];
    std::snprintf(name, sizeof name, "toy/toy_%05d.txt", c.index);
    std::ofstream(c.dir / name) << c.sim.time() << " " << c.sim.grains().store().size() << "\n";
  }
};

TEST(RunScene, AToyWriterIsCalledAtEveryOutputAndItsFilesAreOneEntry) {
  RunOptions opt = options("-toy");
  opt.extra_writers.push_back(std::make_shared<ToyWriter>());
  const SceneDef sc = load_scene(
      std::nullopt, {"cell.width=0.003", "cell.length=0.003", "run.end_time=2e-5",
                     "run.output_interval=1e-5", "render.enabled=false", "render.movie=false"});
  const RunResult r = run_scene(sc, opt);
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "toy/toy_%05d.txt", k);
    std::ifstream in(opt.out_dir / name);
    double t = -1;
    std::size_t n = 0;
    ASSERT_TRUE(in >> t >> n) << name;
    EXPECT_NEAR(t, k * 1e-5, 1e-7) << name;
    EXPECT_GT(n, 100u);
  }
  EXPECT_FALSE(fs::exists(opt.out_dir / "toy" / "toy_00003.txt"));
  EXPECT_GT(r.steps, 0);
  EXPECT_EQ(foreign_files(opt.out_dir).size(), 1u);  // the toy/ folder: not the run's list
  const RunFileSet with_toy =
      run_files().with({"toy", R"(toy/toy_[0-9]+\.txt)", "the toy", "every output"});
  EXPECT_TRUE(foreign_files(opt.out_dir, with_toy).empty());
  fs::remove_all(opt.out_dir);
}

// The writers and the run-file list agree: every writer's files are entries of the list (with a
// trigger said), and every entry is written by one of the run's writers or by the session
// itself (the scene at the start, the lock, the movies after the end). A writer renamed on one
// side only, or an entry no writer writes, fails here.
TEST(RunFiles, EveryWriterHasItsEntriesAndEveryEntryItsWriter) {
  std::set<std::string> listed;
  for (const RunFileKind& k : run_files().kinds()) {
    listed.insert(k.writer);
    EXPECT_FALSE(k.when.empty()) << k.writer << ": no trigger said";
  }
  const SceneSetup setup = resolve_scene(load_scene(std::nullopt, {}));
  std::set<std::string> writers = {RunLog::kFiles, MetricsWriter::kFiles, CheckpointWriter::kFiles,
                                   kSummaryFiles, FiguresWriter::kFiles};
  for (const auto& w : {make_frame_writer(setup, 1), make_grain_dump_writer(), make_field_writer()})
    writers.insert(w->files_of());
  for (const std::string& w : writers) EXPECT_EQ(listed.count(w), 1u) << w << " has no entry";
  std::set<std::string> by_session = listed;
  for (const std::string& w : writers) by_session.erase(w);
  EXPECT_EQ(by_session, (std::set<std::string>{"scene", "lock", "movies"}));
}

// The grain dump's total force against the plate friction's known answer (docs/model.md,
// section 2): with no gas and no contacts, a sliding grain feels only F_max = gamma pi a^2
// rho_m g h against its velocity, and a grain at rest feels nothing. The first output (t = 0)
// has no step before it: NaN.
TEST(RunScene, TheGrainDumpsTotalForceIsThePlateFrictionOfALoneGrain) {
  RunOptions opt = options("-force");
  fs::create_directories(opt.out_dir.parent_path());
  const fs::path csv = opt.out_dir.string() + "-grains.csv";
  std::ofstream(csv) << "x,y,radius,vx,vy\n0.001,0.002,7e-5,0.3,0.4\n0.003,0.002,7e-5,0,0\n";
  SceneDef sc =
      load_scene(std::nullopt, {"cell.width=0.004", "cell.length=0.004", "gas.mode=\"off\"",
                                "grains.from=\"" + csv.string() + "\"", "run.dump_grains=true",
                                "run.end_time=1e-4", "run.output_interval=5e-5",
                                "render.enabled=false", "render.movie=false"});
  resolve_start_file(sc);
  run_scene(sc, opt);
  const double a = 7e-5;
  const double f_max =
      sc.plates.gamma * M_PI * a * a * sc.grains.density * sc.plates.gravity * sc.cell.gap;
  const GrainFrame first = read_grain_dump(opt.out_dir / "grains" / "grains_00000.afg");
  EXPECT_TRUE(std::isnan(first.fx[0]) && std::isnan(first.fy[1]));
  for (const char* name : {"grains_00001.afg", "grains_00002.afg"}) {
    const GrainFrame f = read_grain_dump(opt.out_dir / "grains" / name);
    ASSERT_EQ(f.size(), 2u);
    const double v = std::hypot(f.vx[0], f.vy[0]);
    ASSERT_GT(v, 0.49);  // still sliding: it loses F_max / m t = 7.4e-4 m/s by 1e-4 s
    EXPECT_NEAR(f.fx[0], -f_max * f.vx[0] / v, 1e-6 * f_max) << name;
    EXPECT_NEAR(f.fy[0], -f_max * f.vy[0] / v, 1e-6 * f_max) << name;
    EXPECT_NEAR(std::hypot(f.fx[0], f.fy[0]), f_max, 1e-6 * f_max) << name;
    EXPECT_EQ(f.fx[1], 0.0) << name;
    EXPECT_EQ(f.fy[1], 0.0) << name;
    EXPECT_EQ(f.ffx[0], 0.0) << name;  // no gas
  }
  fs::remove_all(opt.out_dir);
  fs::remove(csv);
}

}  // namespace
}  // namespace af::run
