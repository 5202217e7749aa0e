// The same scene gives bitwise the same state at 1, 2 and 4 threads, and that state is the
// pinned one.
//
// Golden hashes (the way Box2D and LAMMPS pin theirs): kGolden* are the state and gas hashes
// of each scene after its steps (a scene without gas has the hash of nothing,
// 0xcbf29ce484222325, FNV-1a's offset basis). A changed value means the physics changed:
// every state hash must stay bitwise unless a change of the physics is intended, and then the
// commit says so. To regenerate after such a change, run
//   build/release/tests/physics/physics_tests --gtest_filter='Determinism.*'
// copy the printed "golden" lines here, and check them in the portable build too
//   cmake --preset portable && cmake --build --preset portable -j2 --target physics_tests
//   build/portable/tests/physics/physics_tests --gtest_filter='Determinism.*'
// since only values that hold in both builds are pinned. Grain and explicit-gas results are
// bitwise equal in the release (-march=native) and the portable build (ARCHITECTURE.md,
// "Determinism"); implicit-gas ones are not (measured: the implicit scene below hashes to
// {0x14f0f00b060c0b05, 0x691dd119ce14817d} native on AVX-512, {0xd69c4dec1768dd4e,
// 0x39360bac433a3198} portable), so that scene is only compared across thread counts.
#include <gtest/gtest.h>
#include <omp.h>

#include <cinttypes>
#include <cstdio>

#include "coupling/simulation.hpp"

namespace af {
namespace {

struct Hashes {
  std::uint64_t state = 0, gas = 0;
  bool operator==(const Hashes&) const = default;
};

void PrintTo(const Hashes& h, std::ostream* os) {
  char b[64];
  std::snprintf(b, sizeof b, "{0x%016" PRIx64 ", 0x%016" PRIx64 "}", h.state, h.gas);
  *os << b;
}

Hashes run_at(const SceneDef& sc, int threads, int steps) {
  omp_set_num_threads(threads);
  Simulation sim(sc);
  for (int k = 0; k < steps; ++k) sim.step();
  return {sim.state_hash(), sim.gas_hash()};
}

// The hashes at 1 thread, after checking that 2 and 4 threads give the same.
Hashes same_at_1_2_4(const char* name, const SceneDef& sc, int steps) {
  const Hashes h1 = run_at(sc, 1, steps), h2 = run_at(sc, 2, steps), h4 = run_at(sc, 4, steps);
  EXPECT_EQ(h1, h2) << name;
  EXPECT_EQ(h1, h4) << name;
  omp_set_num_threads(2);
  std::printf("golden %s: {0x%016" PRIx64 ", 0x%016" PRIx64 "}\n", name, h1.state, h1.gas);
  return h1;
}

// The golden scenes name the reference path (numerics.path = "reference", today's default):
// whatever the default becomes, these hashes keep pinning the exact arithmetic of every result
// made before the fast path existed.
SceneDef reference_scene() {
  SceneDef sc;
  sc.numerics.path = "reference";
  return sc;
}

// Pinned values; see the comment at the top before changing one.
constexpr Hashes kGoldenGrainsOnly{0x8a57ebfc690774d5, 0xcbf29ce484222325};
constexpr Hashes kGoldenCoupledExplicit{0x6229577738f98b97, 0xb7686902ec51f877};
constexpr Hashes kGoldenFineGridKernel{0xccec363d6759be76, 0xe80959d81bf7d074};
constexpr Hashes kGoldenThreadedGridKernel{0xf9342fad2eb50b4b, 0x514cdc5ac396f7f1};
constexpr Hashes kGoldenRadialExplicit{0x9c55d8c595fb85d2, 0x3a06ba118b2ee76b};

TEST(Determinism, GrainsOnlyAt124Threads) {
  SceneDef sc = reference_scene();
  sc.cell.width = sc.cell.length = 5e-3;
  sc.gas.mode = "off";
  sc.grains.initial_speed = 0.3;
  sc.render.enabled = false;
  EXPECT_EQ(same_at_1_2_4("grains only", sc, 600), kGoldenGrainsOnly);
}

TEST(Determinism, CoupledExplicitAndImplicitAt124Threads) {
  for (std::string solver : {"explicit", "implicit"}) {
    SceneDef sc = reference_scene();
    sc.cell.width = sc.cell.length = 6e-3;
    sc.gas.solver = solver;
    sc.render.enabled = false;
    const Hashes h = same_at_1_2_4(solver.c_str(), sc, 800);
    if (solver == "explicit") {
      EXPECT_EQ(h, kGoldenCoupledExplicit);
    }
  }
}

// The radial cell: the gas over its face table (rows of masked cells and open faces taken face
// by face), the grains against circular walls; explicit and implicit. The implicit state is
// compared across thread counts only, as the channel's is (the top of this file): pinned once,
// it hashed to {0x4dee3e021b564c50, 0xda5de36f6e704644} on one 2-core Zen 5 VM and to
// {0xe66455df3ad77aac, 0x247244a8a579d040} on another, each stable there, the same GCC and
// Eigen, -march=native resolving to other feature sets.
TEST(Determinism, RadialCellAt124Threads) {
  for (std::string solver : {"explicit", "implicit"}) {
    SceneDef sc = reference_scene();
    sc.cell.shape = "radial";
    sc.cell.radius = 3e-3, sc.cell.hole_radius = 6e-4;
    sc.cell.width = sc.cell.length = 6e-3;
    sc.gas.solver = solver;
    sc.render.enabled = false;
    const Hashes h = same_at_1_2_4(("radial " + solver).c_str(), sc, 800);
    if (solver == "explicit") {
      EXPECT_EQ(h, kGoldenRadialExplicit);
    }
  }
}

// A kernel wider than the grid (gas.dx = W/3) on 143 x 143 cells: below kParallelCells, so on
// more than one thread the gas runs on one of them beside the contact loop.
TEST(Determinism, KernelOnAFineGridAt124Threads) {
  SceneDef sc = reference_scene();
  sc.cell.width = sc.cell.length = 0.02;
  sc.gas.dx = 1.4e-4;
  sc.render.enabled = false;
  EXPECT_EQ(same_at_1_2_4("fine-grid kernel", sc, 150), kGoldenFineGridKernel);
}

// The same kernel on 286 x 286 cells (gas.dx = W/6), above kParallelCells: the gas's, the
// filter's and the deposit's grid loops run on all threads.
TEST(Determinism, KernelOnAGridAboveTheThreadThresholdAt124Threads) {
  SceneDef sc = reference_scene();
  sc.cell.width = sc.cell.length = 0.02;
  sc.gas.dx = 7e-5;
  sc.render.enabled = false;
  {
    Simulation sim(sc);
    ASSERT_GE(sim.info().nx * sim.info().ny, kParallelCells);
  }
  EXPECT_EQ(same_at_1_2_4("threaded-grid kernel", sc, 40), kGoldenThreadedGridKernel);
}

// Where the gas runs beside the contact loop: on more than one thread, for the explicit solver
// on a grid below kParallelCells, at every gas update; never on one thread or for the implicit
// solver. (The golden tests above then pin its bits: at 2 and 4 threads they take this path.)
// The fast path (numerics.path = "fast", grains/contacts_scatter.hpp): its own golden hashes, as
// deterministic at 1, 2 and 4 threads as the reference's, and not the reference's bits (the key
// takes effect). docs/numerics.md: re-pinned with the reason in the commit whenever the fast
// path's arithmetic changes, which needs a new seed study.
constexpr Hashes kGoldenFastGrainsOnly{0x761a3f308f48aff0, 0xcbf29ce484222325};
constexpr Hashes kGoldenFastCoupledExplicit{0xfe1c8834f5840163, 0xb7686902ec51f877};

TEST(Determinism, FastPathAt124Threads) {
  SceneDef sc;
  sc.numerics.path = "fast";
  sc.cell.width = sc.cell.length = 5e-3;
  sc.gas.mode = "off";
  // Denser than the reference's grains-only scene: there, few grains touch more than two
  // others, and a sum of two terms has one order (the same bits on both paths).
  sc.grains.rho_s0 = 0.52;
  sc.grains.initial_speed = 0.3;
  sc.render.enabled = false;
  const Hashes grains = same_at_1_2_4("fast grains only", sc, 600);
  EXPECT_EQ(grains, kGoldenFastGrainsOnly);
  SceneDef ref = sc;
  ref.numerics.path = "reference";
  EXPECT_NE(grains.state, run_at(ref, 2, 600).state);
  SceneDef co;
  co.numerics.path = "fast";
  co.cell.width = co.cell.length = 6e-3;
  co.render.enabled = false;
  const Hashes coupled = same_at_1_2_4("fast coupled explicit", co, 800);
  EXPECT_EQ(coupled, kGoldenFastCoupledExplicit);
  // The grains' bits differ; after 800 steps the pressure's do not yet (a last-bit change of a
  // position is below the last bit of its cloud-in-cell weights).
  EXPECT_NE(coupled.state, kGoldenCoupledExplicit.state);
}

TEST(Determinism, TheGasRunsBesideTheContactsWhereItShould) {
  SceneDef sc;
  sc.cell.width = sc.cell.length = 4e-3;
  sc.render.enabled = false;
  auto beside = [&](int threads, const char* solver, int interval) {
    omp_set_num_threads(threads);
    sc.gas.solver = solver;
    sc.gas.update_interval = interval;
    Simulation sim(sc);
    for (int k = 0; k < 12; ++k) sim.step();
    omp_set_num_threads(2);
    return sim.gas_beside_updates();
  };
  EXPECT_EQ(beside(2, "explicit", 1), 12);
  EXPECT_EQ(beside(4, "explicit", 3), 4);
  EXPECT_EQ(beside(1, "explicit", 1), 0);
  EXPECT_EQ(beside(2, "implicit", 1), 0);
}

}  // namespace
}  // namespace af

namespace af {
namespace {

// Sleeping grains are skipped exactly: the same state with sleeping on and off, and the skip
// really happens (a test that skipped nothing would prove nothing).
// On either numerics path.
TEST(Sleeping, SameStateHashWithSleepingOnAndOff) {
  for (std::string path : {"reference", "fast"}) {
    SceneDef sc;
    sc.numerics.path = path;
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
    std::printf("sleeping (%s): %.1f%% of grain-steps skipped\n", path.c_str(), 100 * fraction);
    EXPECT_EQ(h[0], h[1]) << path;
    EXPECT_EQ(g[0], g[1]) << path;
    EXPECT_GT(fraction, 0.05) << path;
  }
}

}  // namespace
}  // namespace af
