// The watchdog: a healthy run passes; NaN, a grain outside the cell, a deep overlap and energy
// from nowhere are each caught with a message saying what broke.
#include <gtest/gtest.h>

#include <limits>

#include "coupling/watchdog.hpp"
#include "extremes_util.hpp"

namespace af {
namespace {

SceneDef small_scene(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = extremes::overrides(extremes::Case{});
  o.insert(o.end(), extra.begin(), extra.end());
  return load_scene_text("", "watchdog.toml", o);
}

std::string problem_after(Simulation& sim, const Watchdog& dog) {
  try {
    dog.check(sim);
  } catch (const WatchdogError& e) {
    return e.what();
  }
  return "";
}

TEST(Watchdog, HealthyRunPasses) {
  Simulation sim(small_scene());
  Watchdog dog(sim);
  for (int i = 0; i < 200; ++i) sim.step();
  EXPECT_EQ(problem_after(sim, dog), "");
}

TEST(Watchdog, CatchesNaNInGrains) {
  Simulation sim(small_scene());
  Watchdog dog(sim);
  sim.step();
  Simulation::State s = sim.snapshot();
  s.grains.vx[3] = std::numeric_limits<double>::quiet_NaN();
  sim.restore(s);
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("unstable at t = "), std::string::npos) << m;
  EXPECT_NE(m.find("NaN or Inf"), std::string::npos) << m;
}

TEST(Watchdog, CatchesNaNInPressure) {
  Simulation sim(small_scene());
  Watchdog dog(sim);
  sim.step();
  sim.gas()->pressure().data[5] = std::numeric_limits<double>::infinity();
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("gas pressure is NaN or Inf"), std::string::npos) << m;
}

TEST(Watchdog, CatchesAGrainOutsideTheCell) {
  Simulation sim(small_scene());
  Watchdog dog(sim);
  Simulation::State s = sim.snapshot();
  s.grains.y[0] = -1e-3;
  sim.restore(s);
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("left the cell"), std::string::npos) << m;
}

TEST(Watchdog, CatchesADeepOverlap) {
  Simulation sim(small_scene());
  Watchdog dog(sim, WatchdogLimits{0.25, 2.0});
  Simulation::State s = sim.snapshot();
  // Put grain 1 on top of grain 0, half a diameter apart.
  s.grains.x[1] = s.grains.x[0] + s.grains.radius[0];
  s.grains.y[1] = s.grains.y[0];
  sim.restore(s);
  sim.step();
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("overlaps by"), std::string::npos) << m;
  EXPECT_NE(m.find("grains.stiffness"), std::string::npos) << m;
}

TEST(Watchdog, CatchesEnergyFromNowhere) {
  // No gas, no initial speed: nothing can feed the grains' energy.
  Simulation sim(small_scene({"gas.mode=\"off\""}));
  Watchdog dog(sim);
  Simulation::State s = sim.snapshot();
  for (auto& v : s.grains.vx) v = 0.5;
  sim.restore(s);
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("grew beyond what could feed it"), std::string::npos) << m;
  EXPECT_NE(m.find("grains.steps_per_contact"), std::string::npos) << m;
}

}  // namespace
}  // namespace af
