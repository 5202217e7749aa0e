// The sweep file's format (parse_sweep: every error names file:line and key) and the plan.
#include <gtest/gtest.h>

#include <string>

#include "scene/scene_parser.hpp"
#include "sweep/sweep_file.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep_test_util.hpp"

namespace af::sweep {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::write_text;

// The message parse_sweep throws for a sweep file of `text` (in a folder with a.toml).
std::string error_of(const TempDir& tmp, const std::string& text) {
  write_text(tmp.path() / "a.toml", "[gas]\ninjection_pressure = 1e5\n");
  const fs::path f = tmp.path() / "s.toml";
  write_text(f, text);
  try {
    (void)parse_sweep(f);
  } catch (const SweepError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SweepFile, EachErrorNamesFileLineAndKey) {
  TempDir tmp("errors");
  const std::string f = (tmp.path() / "s.toml").string();
  struct Case {
    const char* text;
    std::string want;
  } cases[] = {
      {"cell = \"big\"\n", f + ":1: key 'cell': wrong type, expected a number"},
      {"scenes = [\"a.toml\"]\ncels = 0.003\n", f + ":2: unknown key 'cels' (sweep keys:"},
      {"scenes = [\"a.toml\"]\nset = [\"gas.nope=1\"]\n",
       f + ":2: key 'set': --set gas.nope=1: unknown key 'gas.nope'"},
      {"scenes = [\"a.toml\"]\ncell = 0.003\nset = [\"cell.width=0.004\"]\n",
       f + ":3: key 'set': 'cell.width' is already set by another sweep key"},
      {"scenes = [\"a.toml\",\n  \"missing.toml\"]\n",
       f + ":2: key 'scenes': cannot open the scene file " +
           (tmp.path() / "missing.toml").string()},
      {"scenes = []\n", f + ":1: key 'scenes': the list is empty"},
      {"scenes = [\"a.toml\"]\nend_time = -1\n", f + ":2: key 'end_time': "},
      {"scenes = [\"a.toml\"]\nseeds = [1, 2, 1]\n", f + ":2: key 'seeds': seed 1 is listed twice"},
      {"scenes = [\"a.toml\"]\nseeds = 0\n", f + ":2: key 'seeds': a seed count must be in"},
      {"scenes = [\"a.toml\"]\nseeds = [1, -2]\n", f + ":2: key 'seeds': wrong type"},
      {"scenes = [\"a.toml\"\n", f + ":"},
      {"scenes = [\"a.toml\"]\n[figures]\nfit_window = 1\n",
       f + ":3: unknown key 'figures.fit_window' (figures keys:"},
      {"scenes = [\"a.toml\"]\n[figures]\nfit_t_max = -1\n",
       f + ":3: key 'figures.fit_t_max': must not be negative"},
      {"scenes = [\"a.toml\"]\n[figures]\nmontage_times = [1e-3, 0]\n",
       f + ":3: key 'figures.montage_times': times must be positive (s)"},
      {"scenes = [\"a.toml\"]\nfigures = 1\n", f + ":2: key 'figures': expected a table"},
      // The fit window is checked here, not after the runs.
      {"scenes = [\"a.toml\"]\n[figures]\nfit_t_min = 0.02\nfit_t_max = 0.01\n",
       f + ":2: key 'figures': the fit window: fit_t_max (0.01) must be above fit_t_min (0.02)"},
      {"scenes = [\"a.toml\"]\n[figures]\nfit_y_max = 2\n",
       f + ":2: key 'figures': the fit window: fit_y_max (2) must be in [0, 1]"},
      {"scenes = [\"a.toml\"]\ncell = 0.003\nwidth = 0.002\n",
       f + ":2: key 'cell': give either cell (a square cell) or width and length, not both"},
  };
  for (const Case& c : cases) {
    const std::string got = error_of(tmp, c.text);
    EXPECT_EQ(got.rfind(c.want, 0), 0u) << c.text << "\n got: " << got;
  }
  // A missing file: the scene files' own message.
  try {
    (void)parse_sweep(tmp.path() / "none.toml");
    ADD_FAILURE() << "no error for a missing sweep file";
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the sweep file"), std::string::npos)
        << e.what();
  }
}

TEST(SweepFile, KeysBecomeOverridesAtTheirLines) {
  TempDir tmp("keys");
  write_text(tmp.path() / "a.toml", "[gas]\ninjection_pressure = 1e5\n");
  const fs::path f = tmp.path() / "s.toml";
  write_text(f,
             "scenes = [\"a.toml\"]\ncell = 0.003\nend_time = 2e-5\nseeds = 2\n"
             "set = [\"render.movie=false\"]\n[figures]\nfit_t_max = 0.004\n"
             "montage_times = [5e-4, 1e-3]\n");
  const SweepDef d = parse_sweep(f);
  ASSERT_EQ(d.scenes.size(), 1u);
  EXPECT_EQ(d.scenes[0].path, (tmp.path() / "a.toml").lexically_normal());
  EXPECT_EQ(d.scenes[0].at, f.string() + ":1");
  ASSERT_EQ(d.overrides.size(), 4u);
  EXPECT_EQ(d.overrides[0].assignment, "cell.width=0.003");
  EXPECT_EQ(d.overrides[1].assignment, "cell.length=0.003");
  EXPECT_EQ(d.overrides[1].at, f.string() + ":2");
  EXPECT_EQ(d.overrides[2].assignment, "run.end_time=2e-05");
  EXPECT_EQ(d.overrides[3].assignment, "render.movie=false");
  EXPECT_EQ(d.overrides[3].sweep_key, "set");
  EXPECT_EQ(d.seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(d.figures.fit_t_max, 0.004);
  EXPECT_FALSE(d.figures.fit_t_min);
  EXPECT_EQ(d.figures.montage_times, (std::vector<double>{5e-4, 1e-3}));
  // The keys given over the figures' defaults.
  const analysis::EarlyWindow w = d.figures.window();
  EXPECT_EQ(w.t_max, 0.004);
  EXPECT_EQ(w.t_min, analysis::EarlyWindow{}.t_min);
  EXPECT_EQ(w.y_max_fraction, analysis::EarlyWindow{}.y_max_fraction);
}

TEST(SweepPlan, ScenesTimesSeedsInOrderWithTheirOverrides) {
  TempDir tmp("plan");
  write_text(tmp.path() / "a.toml", "[gas]\ninjection_pressure = 1e5\n");
  write_text(tmp.path() / "b.toml", "[gas]\ninjection_pressure = 2e5\n");
  const fs::path f = tmp.path() / "s.toml";
  write_text(f, "scenes = [\"b.toml\", \"a.toml\"]\ncell = 0.003\nseeds = [7, 1]\n");
  const auto runs = plan_runs(parse_sweep(f), tmp.path() / "out", "");
  ASSERT_EQ(runs.size(), 4u);
  const char* names[] = {"b-s7", "b-s1", "a-s7", "a-s1"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].name, names[i]);
    EXPECT_EQ(runs[i].dir, tmp.path() / "out" / names[i]);
    EXPECT_EQ(runs[i].scene.cell.width, 0.003);
    EXPECT_EQ(runs[i].scene_text, resolved_scene_toml(runs[i].scene));
  }
  EXPECT_EQ(runs[0].scene.run.seed, 7u);
  EXPECT_EQ(runs[1].scene.run.seed, 1u);
  EXPECT_EQ(runs[0].scene.gas.injection_pressure, 2e5);
  EXPECT_EQ(runs[2].scene.gas.injection_pressure, 1e5);
}

TEST(SweepPlan, RefusesSharedFoldersReservedNamesAndFailedChecks) {
  TempDir tmp("planbad");
  write_text(tmp.path() / "a.toml", "[gas]\ninjection_pressure = 1e5\n");
  write_text(tmp.path() / "x" / "a.toml", "[gas]\ninjection_pressure = 2e5\n");
  write_text(tmp.path() / "figures.toml", "[run]\nseed = 0\n");
  const fs::path f = tmp.path() / "s.toml";
  auto plan_error = [&](const std::string& text, const SceneCheck& check = {}) {
    write_text(f, text);
    try {
      (void)plan_runs(parse_sweep(f), tmp.path() / "out", "", check);
    } catch (const SweepError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string e = plan_error("scenes = [\"a.toml\",\n\"x/a.toml\"]\n");
  EXPECT_EQ(e.rfind(f.string() + ":2: key 'scenes': two runs would share the folder a-s", 0), 0u)
      << e;
  // run.seed = 0 in figures.toml makes the folder "figures-s0": allowed; only the bare names
  // "figures" and "logs" are reserved, which <stem>-s<seed> can never be.
  EXPECT_EQ(plan_error("scenes = [\"figures.toml\"]\n"), "(no error)");
  e = plan_error("scenes = [\"a.toml\"]\n",
                 [](const SceneDef&) { throw SceneError("too many outputs"); });
  EXPECT_EQ(e, f.string() + ":1: key 'scenes': scene " + (tmp.path() / "a.toml").string() +
                   " with the sweep's overrides: too many outputs");
}

TEST(SweepFile, GridAndPointsErrorsNameFileLineAndKey) {
  TempDir tmp("griderrors");
  const std::string f = (tmp.path() / "s.toml").string();
  struct Case {
    const char* text;
    std::string want;
  } cases[] = {
      {"[grid]\n\"gas.viscoity\" = [1, 2]\n",
       f + ":2: key 'grid.gas.viscoity': --set gas.viscoity=1: unknown key 'gas.viscoity'"},
      {"[grid]\n\"gas.viscosity\" = [0.01, -1]\n",
       f + ":2: key 'grid.gas.viscosity': --set gas.viscosity=-1: key 'gas.viscosity': value -1 "
           "out of range"},
      {"[grid]\n\"gas.viscosity\" = 0.01\n",
       f + ":2: key 'grid.gas.viscosity': expected a non-empty list of values"},
      {"[grid]\n[grid.gas]\nviscosity = []\n",
       f + ":3: key 'grid.gas.viscosity': expected a non-empty list of values"},
      {"[grid]\n\"run.seed\" = [1, 2]\n",
       f + ":2: key 'grid.run.seed': the seeds are the sweep key seeds"},
      {"set = [\"gas.viscosity=0.02\"]\n[grid]\n\"gas.viscosity\" = [0.01]\n",
       f + ":3: key 'grid.gas.viscosity': 'gas.viscosity' is also set by another sweep key"},
      {"cell = 0.003\n[[points]]\n\"cell.width\" = 0.004\n",
       f + ":3: key 'points.cell.width': 'cell.width' is also set by another sweep key"},
      {"[[points]]\n\"gas.solver\" = \"fast\"\n",
       f + ":2: key 'points.gas.solver': --set gas.solver=fast: key 'gas.solver': value \"fast\" "
           "not allowed"},
      {"[[points]]\n\"gas.viscosity\" = [1, 2]\n",
       f + ":2: key 'points.gas.viscosity': expected one value (lists go in [grid])"},
      {"points = 3\n", f + ":1: key 'points': expected tables [[points]]"},
      {"grid = 3\n", f + ":1: key 'grid': expected a table of scene keys over lists"},
      {"[grid]\n\"gas.viscosity\" = [[1]]\n",
       f + ":2: key 'grid.gas.viscosity': wrong type, expected a number, a boolean or a string"},
  };
  for (const Case& c : cases) {
    const std::string got = error_of(tmp, c.text);
    EXPECT_EQ(got.rfind(c.want, 0), 0u) << c.text << "\n got: " << got;
  }
}

TEST(SweepPlan, GridTimesPointsTimesSeedsNamedAfterTheirValues) {
  TempDir tmp("grid");
  const fs::path f = tmp.path() / "s.toml";
  write_text(f,
             "cell = 0.003\nseeds = 2\n[grid]\n\"gas.viscosity\" = [0.018, 0.036]\n"
             "[grid.gas]\ninjection_pressure = [1e5, 2e5]\n[[points]]\n\"gas.viscosity\" = "
             "1.8e-5\n\"gas.solver\" = \"implicit\"\n\"grains.mode\" = \"frozen\"\n"
             "\"gas.mode\" = \"linear\"\n");
  const SweepDef d = parse_sweep(f);
  ASSERT_EQ(d.scenes.size(), 1u);
  EXPECT_TRUE(d.scenes[0].path.empty());  // no scenes with a grid: the built-in scene
  EXPECT_EQ(d.varied, (std::vector<std::string>{"gas.injection_pressure", "gas.viscosity",
                                                "gas.mode", "gas.solver", "grains.mode"}));
  const auto runs = plan_runs(d, tmp.path() / "out", "");
  ASSERT_EQ(runs.size(), 10u);  // (2 x 2 + 1) points x 2 seeds
  const char* names[] = {"injection_pressure=100000,viscosity=0.018-s1",
                         "injection_pressure=100000,viscosity=0.018-s2",
                         "injection_pressure=100000,viscosity=0.036-s1",
                         "injection_pressure=100000,viscosity=0.036-s2",
                         "injection_pressure=200000,viscosity=0.018-s1",
                         "injection_pressure=200000,viscosity=0.018-s2",
                         "injection_pressure=200000,viscosity=0.036-s1",
                         "injection_pressure=200000,viscosity=0.036-s2",
                         // two keys named mode: their whole names
                         "gas.mode=linear,solver=implicit,viscosity=1.8e-05,grains.mode=frozen-s1",
                         "gas.mode=linear,solver=implicit,viscosity=1.8e-05,grains.mode=frozen-s2"};
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].name, names[i]);
  EXPECT_EQ(runs[5].scene.gas.injection_pressure, 2e5);
  EXPECT_EQ(runs[5].scene.gas.viscosity, 0.018);
  EXPECT_EQ(runs[5].scene.run.seed, 2u);
  EXPECT_EQ(runs[5].scene.cell.width, 0.003);
  EXPECT_EQ(runs[8].scene.gas.solver, "implicit");
  EXPECT_EQ(runs[8].scene.gas.injection_pressure, 2e5);  // the built-in scene's own
  EXPECT_EQ(runs[4].point, (std::vector<std::pair<std::string, std::string>>{
                               {"gas.injection_pressure", "200000"}, {"gas.viscosity", "0.018"}}));
  // The same point twice shares a folder: refused at the point's line.
  write_text(f, "[[points]]\n\"gas.p0\" = 1e5\n[[points]]\n\"gas.p0\" = 100000.0\n");
  try {
    (void)plan_runs(parse_sweep(f), tmp.path() / "out", "");
    ADD_FAILURE();
  } catch (const SweepError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  f.string() + ":4: key 'points': two runs would share the folder p0=100000-s1", 0),
              0u)
        << e.what();
  }
}

TEST(SweepPlan, StartFilesAreFoundBesideTheSweepFile) {
  TempDir tmp("from");
  const fs::path f = tmp.path() / "s.toml";
  write_text(tmp.path() / "a.toml", "[gas]\ninjection_pressure = 1e5\n");
  write_text(f, "scenes = [\"a.toml\"]\nset = [\"grains.from=c.csv\"]\n");
  EXPECT_EQ(parse_sweep(f).overrides[0].assignment,
            "grains.from=" + (tmp.path() / "c.csv").string());
  write_text(f, "[grid]\n\"grains.from\" = [\"p/a.csv\", \"b.csv\"]\n");
  const auto runs = plan_runs(parse_sweep(f), tmp.path() / "out", "");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].scene.grains.from, (tmp.path() / "p" / "a.csv").string());
  EXPECT_EQ(runs[0].name, "from=a-s1");  // a path by its file name's stem
  EXPECT_EQ(runs[1].name, "from=b-s1");
}

}  // namespace
}  // namespace af::sweep
