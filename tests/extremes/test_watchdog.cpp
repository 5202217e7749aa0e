// The watchdog: a healthy run passes; NaN, a grain outside the cell, a deep overlap, energy
// from nowhere, a pressure outside its bounds, more solid in a cell than it holds and
// a gas mass balance gone off are each caught with a message saying what broke. And the two
// gas-step defects the bounds exposed (issue M items 6 and 7) stay fixed.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>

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

// Frozen grains: diffusion alone, so P stays within [P0, P0 + P_I] up to rounding.
TEST(Watchdog, CatchesAPressureAboveTheInlet) {
  Simulation sim(small_scene({"grains.mode=\"frozen\""}));
  Watchdog dog(sim);
  for (int i = 0; i < 20; ++i) sim.step();
  EXPECT_EQ(problem_after(sim, dog), "");
  const SceneDef& sc = sim.scene();
  sim.gas()->pressure().data[7] = 1.01 * (sc.gas.p0 + sc.gas.injection_pressure);
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("outside the range the boundaries and the packing allow"), std::string::npos)
      << m;
}

TEST(Watchdog, CatchesAPressureBelowP0WithFrozenGrains) {
  Simulation sim(small_scene({"grains.mode=\"frozen\""}));
  Watchdog dog(sim);
  sim.step();
  sim.gas()->pressure().data[3] = 0.99 * sim.scene().gas.p0;
  EXPECT_NE(problem_after(sim, dog).find("gas pressure is 9.9e+04 Pa"), std::string::npos);
}

// Moving grains compress and expand the pores: a pressure 20% above the inlet is within the
// packing's bound (1 / phi_min = 3.4 of it at W = 3 d), 4x the inlet is not.
TEST(Watchdog, PressureBoundWithMovingGrainsAllowsThePoresCompression) {
  Simulation sim(small_scene());
  Watchdog dog(sim);
  sim.step();
  const double top = sim.scene().gas.p0 + sim.scene().gas.injection_pressure;
  const double keep = sim.gas()->pressure().data[4];
  sim.gas()->pressure().data[4] = 1.2 * top;
  // (the mass balance then fails instead; the pressure bound itself must not)
  EXPECT_EQ(problem_after(sim, dog).find("gas pressure"), std::string::npos);
  sim.gas()->pressure().data[4] = 4.0 * top;
  EXPECT_NE(problem_after(sim, dog).find("gas pressure is"), std::string::npos);
  sim.gas()->pressure().data[4] = keep;
  EXPECT_EQ(problem_after(sim, dog), "");
}

TEST(Watchdog, CatchesGasMadeFromNothing) {
  Simulation sim(small_scene({"grains.mode=\"frozen\""}));
  Watchdog dog(sim);
  for (int i = 0; i < 10; ++i) sim.step();
  // One part in ten thousand more gas in one cell, well inside the pressure bounds (the
  // balance's bound is 1e-9 of the gas handled).
  sim.gas()->pressure().data[10] *= 1.0 + 1e-4;
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("gas mass balance is off"), std::string::npos) << m;
}

TEST(Watchdog, CatchesMoreSolidThanTheCellHolds) {
  Simulation sim(small_scene({"gas.mode=\"off\""}));
  Watchdog dog(sim);
  EXPECT_EQ(problem_after(sim, dog), "");
  Simulation::State s = sim.snapshot();
  s.medium.rho_s.data[2] = 0.75;
  sim.restore(s);
  const std::string m = problem_after(sim, dog);
  EXPECT_NE(m.find("the solid fraction is 0.75 in grid cell (2, 0)"), std::string::npos) << m;
}

// Issue M item 6: Crank-Nicolson over a gas step 30x its positivity limit reached 5e5 Pa with
// the inlet at 3e5 Pa. The theta step is now cut to that limit: P stays within the inlet's.
TEST(GasStep, CrankNicolsonWithALongStepStaysWithinTheBoundaryValues) {
  Simulation sim(
      small_scene({"grains.mode=\"frozen\"", "gas.solver=\"implicit\"", "gas.theta=0.5",
                   "gas.update_interval=2000", "gas.ramp_time=0", "gas.injection_pressure=2e5"}));
  Watchdog dog(sim);
  sim.step();  // one window of 2000 grain steps
  const double top = sim.scene().gas.p0 + sim.scene().gas.injection_pressure;
  double p_max = 0.0;
  for (double v : sim.gas()->pressure().data) p_max = std::max(p_max, v);
  EXPECT_LE(p_max, top * (1.0 + 1e-9));
  EXPECT_GT(p_max, sim.scene().gas.p0 + 0.5 * sim.scene().gas.injection_pressure);
  EXPECT_EQ(problem_after(sim, dog), "");
}

// Issue M item 7: a gas window may not reach past the sync step (the next output): with
// gas.update_interval = 1e6 the gas at the output must be where a run updating every step has
// it (within the explicit sub-steps' time error), not 1e6 steps ahead.
TEST(GasStep, AGasWindowEndsAtTheSyncStep) {
  auto mass_in_after = [](int interval, long steps) {
    Simulation sim(
        small_scene({"grains.mode=\"frozen\"", "gas.update_interval=" + std::to_string(interval)}));
    sim.set_gas_sync_step(steps);
    while (sim.steps() < steps) sim.step();
    return sim.gas()->mass_in();
  };
  const double every = mass_in_after(1, 600), long_window = mass_in_after(1000000, 600);
  EXPECT_GT(every, 0.0);
  EXPECT_NEAR(long_window / every, 1.0, 0.05) << long_window << " vs " << every;
}

}  // namespace
}  // namespace af
