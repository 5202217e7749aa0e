// Simulation::snapshot / restore: a simulation restored from a snapshot taken after step k
// continues bit for bit as the one it was taken from, whatever k (between gas updates, right
// after a neighbour-list rebuild), for every kind of scene.
#include <gtest/gtest.h>

#include <cstring>

#include "coupling/simulation.hpp"
#include "scene/scene_parser.hpp"

namespace af {
namespace {

SceneDef scene_of(const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {"cell.width=0.003", "cell.length=0.003",
                                   "grains.initial_speed=1.0", "render.enabled=false"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scene(std::nullopt, sets);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
bool same_bits(const Field2D& a, const Field2D& b) {
  return a.nx == b.nx && a.ny == b.ny && same_bits(a.data, b.data);
}

// Every part of the state except the wall-clock timers.
void expect_same_state(const Simulation& a, const Simulation& b) {
  const Simulation::State s = a.snapshot(), t = b.snapshot();
  const GrainStore &g = s.grains, &h = t.grains;
  EXPECT_TRUE(same_bits(g.x, h.x) && same_bits(g.y, h.y) && same_bits(g.vx, h.vx) &&
              same_bits(g.vy, h.vy));
  EXPECT_TRUE(same_bits(g.fx, h.fx) && same_bits(g.fy, h.fy) && same_bits(g.f_el, h.f_el));
  EXPECT_TRUE(same_bits(g.radius, h.radius) && same_bits(g.mass, h.mass) && same_bits(g.id, h.id));
  EXPECT_TRUE(same_bits(g.x_ref, h.x_ref) && same_bits(g.y_ref, h.y_ref));
  EXPECT_EQ(s.rebuilds, t.rebuilds);
  EXPECT_TRUE(same_bits(s.volume, t.volume) && same_bits(s.ffx, t.ffx) && same_bits(s.ffy, t.ffy));
  EXPECT_TRUE(same_bits(s.ax, t.ax) && same_bits(s.ay, t.ay));
  EXPECT_TRUE(same_bits(s.gx, t.gx) && same_bits(s.gy, t.gy));
  EXPECT_TRUE(same_bits(s.medium.rho_s, t.medium.rho_s) && same_bits(s.medium.ux, t.medium.ux) &&
              same_bits(s.medium.uy, t.medium.uy));
  EXPECT_TRUE(same_bits(s.p, t.p) && same_bits(s.phi, t.phi) && same_bits(s.kappa, t.kappa));
  EXPECT_EQ(std::memcmp(&s.mass_in, &t.mass_in, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&s.mass_out, &t.mass_out, sizeof(double)), 0);
  EXPECT_EQ(s.counters.updates, t.counters.updates);
  EXPECT_EQ(s.counters.substeps, t.counters.substeps);
  EXPECT_EQ(s.counters.iterations, t.counters.iterations);
  EXPECT_EQ(s.counters.max_residual, t.counters.max_residual);
  EXPECT_EQ(s.t, t.t);
  EXPECT_EQ(s.steps, t.steps);
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(a.gas_hash(), b.gas_hash());
  // The neighbour lists: the same pairs in the same order.
  EXPECT_TRUE(same_bits(a.grains().neighbors().offset, b.grains().neighbors().offset));
  EXPECT_TRUE(same_bits(a.grains().neighbors().index, b.grains().neighbors().index));
}

struct Case {
  const char* name;
  std::vector<std::string> sets;
};

class SnapshotRestore : public ::testing::TestWithParam<Case> {};

TEST_P(SnapshotRestore, ContinuesBitForBit) {
  const SceneDef scene = scene_of(GetParam().sets);
  Simulation a(scene);
  // Snapshot points: after step 1, in the middle of a gas update interval, and right after a
  // neighbour-list rebuild (found by stepping), then 250 steps on each side.
  std::vector<long> points = {1, 7};
  {
    Simulation probe(scene);
    const long r0 = probe.grains().rebuilds();
    while (probe.steps() < 3000 && probe.grains().rebuilds() == r0) probe.step();
    if (probe.grains().rebuilds() != r0) points.push_back(probe.steps());
  }
  for (long k : points) {
    SCOPED_TRACE("snapshot after step " + std::to_string(k));
    Simulation ref(scene);
    while (ref.steps() < k) ref.step();
    const Simulation::State snap = ref.snapshot();
    Simulation b(scene);
    for (int i = 0; i < 3; ++i) b.step();  // restore must overwrite everything, not add to it
    b.restore(snap);
    expect_same_state(ref, b);
    const long r = ref.grains().rebuilds();
    for (int i = 0; i < 250; ++i) ref.step(), b.step();
    expect_same_state(ref, b);
    if (scene.grains.mode == "moving" && k == 1) {
      EXPECT_GT(ref.grains().rebuilds(), r);
    }
    const Simulation::GasCounters ca = ref.take_gas_counters(), cb = b.take_gas_counters();
    EXPECT_EQ(ca.substeps, cb.substeps);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SnapshotRestore,
    ::testing::Values(Case{"explicit", {}},
                      Case{"implicit_every_3", {"gas.solver=implicit", "gas.update_interval=3"}},
                      Case{"linear_sealed", {"gas.mode=linear", "gas.outlet_open=false"}},
                      Case{"gas_off", {"gas.mode=off"}}, Case{"frozen", {"grains.mode=frozen"}},
                      Case{"no_friction", {"plates.friction=false", "gas.update_interval=4"}},
                      Case{"radial",
                           {"cell.shape=radial", "cell.radius=0.0015", "cell.hole_radius=5e-4"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SnapshotRestore, AStateOfAnotherSceneIsRefused) {
  Simulation a(scene_of({}));
  a.step();
  const Simulation::State s = a.snapshot();
  Simulation bigger(scene_of({"cell.width=0.004"}));
  EXPECT_THROW(bigger.restore(s), std::invalid_argument);
  Simulation no_gas(scene_of({"gas.mode=off"}));
  EXPECT_THROW(no_gas.restore(s), std::invalid_argument);
  Simulation::State bad_ids = s;
  bad_ids.grains.id[0] = bad_ids.grains.id[1];
  Simulation c(scene_of({}));
  EXPECT_THROW(c.restore(bad_ids), std::invalid_argument);
  Simulation::State short_p = s;
  short_p.p.data.pop_back();
  EXPECT_THROW(c.restore(short_p), std::invalid_argument);
}

}  // namespace
}  // namespace af
