// resolve_scene: the one translation of a scene into what the physics runs with. Its numbers
// against the rules docs/model.md states, its modes against every choice the key table allows,
// and the Simulation built from it against the SceneSetup it was given.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <variant>

#include "coupling/simulation.hpp"
#include "scene/scene_keys.hpp"
#include "scene/scene_parser.hpp"
#include "setup/setup.hpp"

namespace af {
namespace {

SceneDef small_scene() {
  SceneDef d;
  d.cell.width = 0.003, d.cell.length = 0.004;
  return d;
}

TEST(SceneSetup, TheAutomaticValuesFollowTheirRules) {
  const SceneDef d = small_scene();
  const SceneSetup s = resolve_scene(d);
  // k = 300 h max(P_I, 1e5 Pa); W = 3 d; gas.dx = W; kappa_cap = h^2 / 12.
  EXPECT_DOUBLE_EQ(s.grains.stiffness, 300.0 * 1e-3 * 2e5);
  EXPECT_DOUBLE_EQ(s.gas.kernel_width, 3.0 * 140e-6);
  EXPECT_DOUBLE_EQ(s.grid.spacing, 3.0 * 140e-6);
  EXPECT_DOUBLE_EQ(s.gas.params.kappa_cap, 1e-6 / 12.0);
  // The grid fitted to the cell: round(3 mm / 0.42 mm) = 7, round(4 mm / 0.42 mm) = 10.
  EXPECT_EQ(s.grid.nx, 7);
  EXPECT_EQ(s.grid.ny, 10);
  EXPECT_DOUBLE_EQ(s.grid.dx, 0.003 / 7);
  EXPECT_DOUBLE_EQ(s.grid.dy, 0.004 / 10);
  EXPECT_DOUBLE_EQ(s.grid.cell_count, 70.0);
  EXPECT_DOUBLE_EQ(s.grains.skin, 0.2 * 140e-6);
  // Below 1e5 Pa the stiffness stops following P_I.
  SceneDef low = d;
  low.gas.injection_pressure = 5e4;
  EXPECT_DOUBLE_EQ(resolve_scene(low).grains.stiffness, 300.0 * 1e-3 * 1e5);
  // Given values are taken as they are.
  SceneDef given = d;
  given.grains.stiffness = 7e4, given.gas.kernel_width = 5e-4, given.gas.dx = 2.5e-4;
  const SceneSetup g = resolve_scene(given);
  EXPECT_EQ(g.grains.stiffness, 7e4);
  EXPECT_EQ(g.gas.kernel_width, 5e-4);
  EXPECT_EQ(g.grid.nx, 12);
  EXPECT_EQ(g.grid.ny, 16);
}

// The linear law's contact time between two grains of mass m, radius r is pi / sqrt(k / m_eff
// - zeta-term); the bound is that of the smallest grain the distribution allows.
TEST(SceneSetup, TheTimeStepBoundIsThatOfTheSmallestPossibleGrain) {
  const SceneDef d = small_scene();
  const SceneSetup s = resolve_scene(d);
  const double a = 0.5 * 140e-6 * (1.0 - 0.1);
  const double m = 2500.0 * grain_volume(a, 1e-3);
  const double k = s.grains.stiffness, z = s.grains.zeta;
  const double w0 = std::sqrt(k / (0.5 * m));
  const double tc = M_PI / (w0 * std::sqrt(1.0 - z * z));
  EXPECT_NEAR(s.grains.dt_bound, tc / 20.0, 1e-12 * tc);
  // A packing's smallest grain is at least that large: its dt is not below the bound.
  const Simulation sim(s);
  EXPECT_GE(sim.dt(), s.grains.dt_bound);
  EXPECT_LT(sim.dt(), 1.05 * s.grains.dt_bound);  // ~1,400 grains reach near the bound
}

TEST(SceneSetup, EveryChoiceOfEveryModeKeyResolves) {
  SceneDef def = small_scene();
  int keys = 0;
  for (const SceneKey& k : scene_keys(def)) {
    if (k.choices.empty() || k.name == "grains.from_kind") continue;
    for (const std::string& c : k.choices) {
      SceneDef d = small_scene();
      SceneDef probe = d;
      for (const SceneKey& kk : scene_keys(probe))
        if (kk.name == k.name) *std::get<std::string*>(kk.target) = c;
      EXPECT_NO_THROW((void)resolve_scene(probe)) << k.name << " = " << c;
    }
    ++keys;
  }
  // cell.shape, cell.rim, cell.curved_boundary, grains.mode, contact_law, plates.stress,
  // gas.mode, gas.solver, numerics.path, render
  EXPECT_EQ(keys, 10);
  SceneDef d = small_scene();
  d.grains.mode = "frozen", d.gas.mode = "linear", d.gas.solver = "implicit";
  d.plates.stress = "sphere", d.render.density_source = "grid", d.grains.contact_law = "hertz";
  const SceneSetup s = resolve_scene(d);
  EXPECT_EQ(s.grains.mode, GrainMode::frozen);
  EXPECT_FALSE(s.grains.moves());
  EXPECT_EQ(s.gas.mode, GasMode::linear);
  EXPECT_TRUE(s.gas.params.linear);
  EXPECT_TRUE(s.gas.implicit());
  EXPECT_EQ(s.grains.stress, PlateStress::sphere);
  EXPECT_EQ(s.density_source, DensitySource::grid);
  EXPECT_TRUE(std::holds_alternative<HertzTsuji>(s.grains.law));
  EXPECT_EQ(s.grains.sums, ContactSums::list_order);  // numerics.path = "reference"
  {
    SceneDef f = d;
    f.numerics.path = "fast";
    EXPECT_EQ(resolve_scene(f).grains.sums, ContactSums::pair_scatter);
  }
  EXPECT_EQ(s.domain.shape, DomainShape::channel);
  d.cell.shape = "radial", d.cell.rim = "closed";
  const SceneSetup r = resolve_scene(d);
  EXPECT_EQ(r.domain.shape, DomainShape::radial);
  EXPECT_FALSE(r.domain.outlet_open);
  EXPECT_EQ(r.domain.walls.circles.size(), 2u);
  d.cell.shape = "channel";
  d.gas.mode = "nonsense";
  EXPECT_THROW((void)resolve_scene(d), std::invalid_argument);
}

// The Simulation runs with what it was given: a SceneSetup edited after resolve_scene (a tool's
// change) is what it reads, not a second resolve of the def.
TEST(SceneSetup, TheSimulationReadsTheSetupItIsGiven) {
  SceneSetup s = resolve_scene(small_scene());
  const Simulation a(s);
  EXPECT_EQ(a.info().nx, s.grid.nx);
  EXPECT_EQ(a.info().stiffness, s.grains.stiffness);
  EXPECT_EQ(a.info().kernel_width, s.gas.kernel_width);
  s.grains.steps_per_contact = 40.0;
  const Simulation b(s);
  EXPECT_DOUBLE_EQ(b.dt(), 0.5 * a.dt());
  // Built from the scene or from its setup: the same state.
  const Simulation c(small_scene());
  EXPECT_EQ(c.state_hash(), a.state_hash());
  EXPECT_EQ(c.dt(), a.dt());
}

}  // namespace
}  // namespace af

namespace af {
namespace {

// Each key is documented once, in the key table; scene_def.hpp carries each default's unit only.
// That unit must be the table's: every field of the def structs is a key of the table (and every
// key a field), and its comment starts with the table's unit, or with no unit where it has none.
TEST(SceneDefHeader, EveryFieldIsAKeyAndItsUnitIsTheKeyTables) {
  std::ifstream in(std::string(AEROFRAC_SOURCE_DIR) + "/src/scene/scene_def.hpp");
  ASSERT_TRUE(in) << "src/scene/scene_def.hpp";
  const std::map<std::string, std::string> section = {
      {"CellDef", "cell"},         {"GrainsDef", "grains"},     {"PlatesDef", "plates"},
      {"GasDef", "gas"},           {"NumericsDef", "numerics"}, {"RunDef", "run"},
      {"RenderSceneDef", "render"}};
  const std::map<std::string, std::string> units = scene_key_units();
  std::set<std::string> all_units;
  for (const auto& [k, u] : units)
    if (!u.empty()) all_units.insert(u);
  const std::regex open(R"(^struct (\w+) \{)");
  const std::regex field(R"(^  [\w:]+ (\w+)(?: = [^;]*)?;\s*(?://\s*(.*))?$)");
  std::string sec;
  std::set<std::string> seen;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, open)) {
      const auto it = section.find(m[1]);
      sec = it == section.end() ? "" : it->second;
      continue;
    }
    if (sec.empty() || !std::regex_match(line, m, field)) continue;
    const std::string key = sec + "." + m[1].str(), comment = m[2].str();
    seen.insert(key);
    const auto u = units.find(key);
    ASSERT_NE(u, units.end()) << key << " is a field of scene_def.hpp but no key of the table";
    auto starts_with_unit = [&](const std::string& unit) {
      return comment.rfind(unit, 0) == 0 &&
             (comment.size() == unit.size() || comment[unit.size()] == ',' ||
              comment[unit.size()] == ' ');
    };
    if (!u->second.empty()) {
      EXPECT_TRUE(starts_with_unit(u->second))
          << key << ": the comment \"" << comment << "\" should start with " << u->second;
    } else {
      for (const std::string& other : all_units)
        EXPECT_FALSE(starts_with_unit(other))
            << key << " has no unit in the key table, its comment says " << other;
    }
  }
  EXPECT_EQ(seen.size(), units.size()) << "keys of the table missing from scene_def.hpp";
}

}  // namespace
}  // namespace af
