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

}  // namespace
}  // namespace af
