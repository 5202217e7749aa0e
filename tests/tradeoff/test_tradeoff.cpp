// The tradeoff study's parts without running it: each rung's settings resolved on a base scene,
// the ladder's names, the report's convergence sentence, and tradeoff.dat written and read back
// (the plot is always drawn from it, --replot too).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "scene/presets.hpp"
#include "scene/scene_parser.hpp"
#include "tradeoff/ladder.hpp"
#include "tradeoff/report.hpp"

namespace af::tradeoff {
namespace {

const Rung& rung_named(const std::vector<Rung>& l, const std::string& name) {
  for (const Rung& r : l)
    if (r.name == name) return r;
  throw std::runtime_error("no rung " + name);
}

TEST(TradeoffLadder, EachChangeIsResolvedOnTheBaseScene) {
  const std::vector<Rung> l = ladder();
  const std::vector<std::string> base = {"cell.width=0.004", "cell.length=0.004"};
  SceneDef s0 = load_scene(std::nullopt, base);
  s0.grains.diameter = 1.0e-4;  // W = 3 d = 3e-4 m
  // The mesh rung refines the grid below the kernel: gas.dx = W / 2, after the base and its own.
  RungSettings r = resolve_rung(rung_named(l, "dx_half"), base, s0);
  ASSERT_EQ(r.sets.size(), 4u);
  EXPECT_EQ(r.sets[0], base[0]);
  EXPECT_EQ(r.sets[2], "grains.steps_per_contact=20");
  EXPECT_EQ(r.sets[3], "gas.dx=0.00015");
  EXPECT_EQ(r.perturb, 0.0);
  EXPECT_EQ(resolve_rung(rung_named(l, "kernel_5d"), base, s0).sets.back(),
            "gas.kernel_width=0.0005");
  EXPECT_EQ(resolve_rung(rung_named(l, "grains_x2"), base, s0).sets.back(),
            "grains.diameter=0.0002");
  // The chaos floor: a rounding-size move of every grain, not a scene key.
  r = resolve_rung(rung_named(l, "perturbed"), base, s0);
  EXPECT_DOUBLE_EQ(r.perturb, 1e-9 * 1e-4);
  EXPECT_EQ(r.sets.back(), "grains.steps_per_contact=40");
  // A preset goes first, so that the user's keys still win over it.
  r = resolve_rung(rung_named(l, "preset_preview"), base, s0);
  const std::vector<std::string> preview = preset_overrides("preview");
  ASSERT_GE(r.sets.size(), preview.size() + base.size());
  EXPECT_TRUE(std::is_permutation(preview.begin(), preview.end(), r.sets.begin()));
  EXPECT_EQ(r.sets[preview.size()], base[0]);
  // Every rung's keys make a valid scene of the base.
  for (const Rung& g : l)
    EXPECT_NO_THROW((void)load_scene(std::nullopt, resolve_rung(g, base, s0).sets)) << g.name;
}

TEST(TradeoffLadder, TheReferenceComesFirstAndNamesAreDistinct) {
  const std::vector<std::string> names = rung_names();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "reference");
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const char* needed :
       {"finer", "perturbed", "n20", "fast_path", "implicit", "dx_half", "kernel_2d"})
    EXPECT_NE(std::find(names.begin(), names.end(), needed), names.end()) << needed;
}

Row row(const std::string& name, double wall, double e_tip, double b_tip, double b_prof) {
  Row r;
  r.rung.name = name;
  r.wall = wall, r.e_tip = e_tip, r.b_tip = b_tip, r.b_prof = b_prof;
  r.e_p = 0.01, r.e_rho = 0.02;
  return r;
}

TEST(TradeoffReport, TheConvergenceSentenceNamesTheFinerRunAndTheCheapestSetting) {
  const std::vector<Row> rows = {
      row("reference", 100, 0, 0, 0), row("finer", 200, 0.03, 0.004, 0.002),
      row("perturbed", 100, 0.05, 0.003, 0.001), row("n10", 25, 0.06, 0.02, 0.01),
      row("n20", 50, 0.05, 0.01, 0.005)};
  const std::string md = convergence_text(rows, 100);
  EXPECT_NE(md.find("changes Y_t by 0.03 pointwise and 0.004 in the ensemble mean, P(y) by 0.002"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("the cheapest setting (`n10`, 4.0x) by 0.06 / 0.02 and 0.01"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("The chaos floor (`perturbed`"), std::string::npos) << md;
  // Without the finer run there is nothing to say.
  EXPECT_EQ(convergence_text({rows[0], rows[3]}, 100), "");
  EXPECT_EQ(fmt_e(NAN), "-");
  EXPECT_EQ(fmt_e(1.23456e-5), "1.23e-05");
}

TEST(TradeoffReport, ThePlotDataReadsBackAndABadRowIsNamed) {
  const std::vector<PlotPoint> points = {{"finer", 200, 0.03, 0.02, 0.004, 0.002},
                                         {"n10", 25, 0.06, 0.05, 0.02, 0.01}};
  const std::string dat = plot_data(points, 100, 4);
  PlotData d;
  ASSERT_EQ(parse_plot_data(dat, "t.dat", &d), "");
  EXPECT_EQ(d.ref_wall, 100);
  EXPECT_EQ(d.seeds, 4u);
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[1].name, "n10");
  EXPECT_EQ(d.points[1].wall, 25);
  EXPECT_EQ(d.points[1].b_prof, 0.01);
  // The script from the data read back is the script from the points.
  EXPECT_EQ(plot_script(d.points, d.ref_wall, d.seeds), plot_script(points, 100, 4));
  EXPECT_EQ(parse_plot_data(dat + "1 2 three\n", "t.dat", &d),
            "t.dat:4: not a row of six fields (wall_s err_tip err_pressure setting bias_tip "
            "bias_profile)");
  EXPECT_NE(parse_plot_data("1 2 3 a 4 5\n", "t.dat", &d).find("no '# ... reference_wall_s"),
            std::string::npos);
}

}  // namespace
}  // namespace af::tradeoff
