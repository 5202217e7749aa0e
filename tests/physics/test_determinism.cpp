// The same scene gives bitwise the same state at 1, 2 and 4 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include "coupling/simulation.hpp"

namespace af {
namespace {

std::pair<std::uint64_t, std::uint64_t> run_at(const SceneDef& sc, int threads, int steps) {
  omp_set_num_threads(threads);
  Simulation sim(sc);
  for (int k = 0; k < steps; ++k) sim.step();
  return {sim.state_hash(), sim.gas_hash()};
}

void expect_same_at_1_2_4(const SceneDef& sc, int steps) {
  const auto h1 = run_at(sc, 1, steps), h2 = run_at(sc, 2, steps), h4 = run_at(sc, 4, steps);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h1, h4);
  omp_set_num_threads(2);
}

TEST(Determinism, GrainsOnlyAt124Threads) {
  SceneDef sc;
  sc.cell.width = sc.cell.length = 5e-3;
  sc.gas.mode = "off";
  sc.grains.initial_speed = 0.3;
  sc.render.enabled = false;
  expect_same_at_1_2_4(sc, 600);
}

TEST(Determinism, CoupledExplicitAndImplicitAt124Threads) {
  for (std::string solver : {"explicit", "implicit"}) {
    SceneDef sc;
    sc.cell.width = sc.cell.length = 6e-3;
    sc.gas.solver = solver;
    sc.render.enabled = false;
    expect_same_at_1_2_4(sc, 800);
  }
}

// A kernel wider than the grid (gas.dx = W/3), on a grid large enough (143 x 143 cells) for the
// filter's and the deposit's parallel loops to run.
TEST(Determinism, KernelOnAFineGridAt124Threads) {
  SceneDef sc;
  sc.cell.width = sc.cell.length = 0.02;
  sc.gas.dx = 1.4e-4;
  sc.render.enabled = false;
  expect_same_at_1_2_4(sc, 150);
}

}  // namespace
}  // namespace af

namespace af {
namespace {

// Sleeping grains are skipped exactly: the same state with sleeping on and off, and the skip
// really happens (a test that skipped nothing would prove nothing).
TEST(Sleeping, SameStateHashWithSleepingOnAndOff) {
  SceneDef sc;
  sc.cell.width = 6e-3, sc.cell.length = 8e-3;
  sc.render.enabled = false;
  omp_set_num_threads(2);
  std::uint64_t h[2], g[2];
  double fraction = 0;
  for (int on = 0; on < 2; ++on) {
    sc.grains.sleeping = on;
    Simulation sim(sc);
    for (int k = 0; k < 3000; ++k) sim.step();
    h[on] = sim.state_hash(), g[on] = sim.gas_hash();
    if (on) fraction = double(sim.grains().skipped()) / double(sim.grains().evaluated());
  }
  std::printf("sleeping: %.1f%% of grain-steps skipped\n", 100 * fraction);
  EXPECT_EQ(h[0], h[1]);
  EXPECT_EQ(g[0], g[1]);
  EXPECT_GT(fraction, 0.05);
}

}  // namespace
}  // namespace af
