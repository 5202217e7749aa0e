// Micro-benchmarks of the parts of one coupled step (docs/model.md section 5), each on the
// default scene's packing in square cells of a few sizes (Arg: the cell side in mm; 5 mm holds
// about 1,000 grains, 20 mm about 16,000). Run single-threaded to compare code changes:
//   OMP_NUM_THREADS=1 build/release/bench/micro/aerofrac_micro --benchmark_filter=Contacts
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "coupling/deposit.hpp"
#include "coupling/kernel_filter.hpp"
#include "coupling/simulation.hpp"
#include "gas/pressure_solver.hpp"
#include "grains/cell_list.hpp"
#include "scene/scene_def.hpp"

namespace af {
namespace {

// One simulation per cell size, built once (the packing takes longer than a benchmark). The
// grains move (initial speed) and sleeping is off, so the contact pass always computes.
Simulation& simulation(int side_mm) {
  static std::map<int, std::unique_ptr<Simulation>> sims;
  auto& s = sims[side_mm];
  if (!s) {
    SceneDef sc;
    sc.cell.width = sc.cell.length = side_mm * 1e-3;
    sc.grains.initial_speed = 0.05;
    sc.grains.sleeping = false;
    sc.render.enabled = false;
    s = std::make_unique<Simulation>(sc);
    s->step();  // lists built, forces and the gas field set
  }
  return *s;
}

void set_counters(benchmark::State& state, const Simulation& sim) {
  state.counters["grains"] = static_cast<double>(sim.grains().store().size());
  state.SetItemsProcessed(state.iterations() * static_cast<long>(sim.grains().store().size()));
}

// The cell list and the neighbour list (full CSR, then its half list) from the positions.
void BM_NeighborListBuild(benchmark::State& state) {
  Simulation& sim = simulation(static_cast<int>(state.range(0)));
  const GrainStore& g = sim.grains().store();
  const double skin = sim.scene().grains.skin * sim.scene().grains.diameter;
  double r_max = 0;
  for (double r : g.radius) r_max = std::max(r_max, r);
  CellList cells;
  NeighborList nl;
  for (auto _ : state) {
    cells.build(g.x.data(), g.y.data(), g.size(), sim.scene().cell.width, sim.scene().cell.length,
                2.0 * r_max + skin);
    nl.build(cells, g.x.data(), g.y.data(), g.radius.data(), g.size(), skin);
    nl.build_pairs();
    benchmark::DoNotOptimize(nl.index.data());
  }
  state.counters["pairs"] = static_cast<double>(nl.pairs());
  set_counters(state, sim);
}

// The contact pass: grain-grain and wall forces and the elastic stress, on a fixed state.
void BM_Contacts(benchmark::State& state) {
  Simulation& sim = simulation(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    sim.grains().compute_forces();
    benchmark::DoNotOptimize(sim.grains().store().fx.data());
  }
  set_counters(state, sim);
}

// The deposit of solid volume and momentum on the gas grid (cloud-in-cell, then the kernel).
void BM_Deposit(benchmark::State& state) {
  Simulation& sim = simulation(static_cast<int>(state.range(0)));
  const GrainStore& g = sim.grains().store();
  const SimulationInfo& info = sim.info();
  Depositor dep;
  dep.set_kernel(KernelFilter(info.kernel_width / info.dx));
  Field2D rho(info.nx, info.ny, info.dx, info.dy), ux = rho, uy = rho;
  for (auto _ : state) {
    dep.deposit(g.x.data(), g.y.data(), g.vx.data(), g.vy.data(), sim.solid_volume().data(),
                g.size(), sim.scene().cell.gap, rho, &ux, &uy);
    benchmark::DoNotOptimize(rho.data.data());
  }
  set_counters(state, sim);
}

// One explicit gas update over a grain step (its sub-steps included), on the packing's medium.
void BM_ExplicitGasStep(benchmark::State& state) {
  Simulation& sim = simulation(static_cast<int>(state.range(0)));
  double t = sim.time();
  long substeps = 0;
  for (auto _ : state) {
    substeps += sim.gas()->advance(sim.medium(), t, sim.dt()).substeps;
    t += sim.dt();
  }
  state.counters["cells"] = static_cast<double>(sim.gas()->pressure().size());
  state.counters["substeps"] =
      benchmark::Counter(static_cast<double>(substeps), benchmark::Counter::kAvgIterations);
}

// One explicit gas update on a bare N x N grid (Arg: N; 167 is the paper cell's grid at the
// default W = 3 d), no grains: a packed medium (rho_s 0.55) with an open finger (0.05) up the
// middle third and a grain flow along it, the pressure already raised in the finger, advanced
// by four times the stability limit (four sub-steps, as the late paper runs take a grain step).
// Times the gas alone at one grid size and thread count: where its threads start to pay.
void BM_ExplicitGasGrid(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double side = 0.07, d = side / n;
  GasParams gp;
  gp.grain_a = 70e-6;
  gp.kappa_cap = 1e-6 / 12.0;
  GasBoundary bc;
  bc.p_injection = 3e5;
  auto gas = make_explicit_solver(n, n, d, d, gp, bc, 0.8);
  MediumFields m{Field2D(n, n, d, d, 0.55), Field2D(n, n, d, d), Field2D(n, n, d, d)};
  for (int j = 0; j < n; ++j)
    for (int i = n / 3; i < 2 * n / 3; ++i)
      if (j < 2 * n / 3) m.rho_s(i, j) = 0.05, m.uy(i, j) = 0.1;
  gas->set_medium(m.rho_s);
  for (int j = 0; j < 2 * n / 3; ++j)
    for (int i = n / 3; i < 2 * n / 3; ++i) gas->pressure()(i, j) = bc.p0 + bc.p_injection;
  const double dt = 4.0 * 0.8 * gas->explicit_limit(m) * 0.999;
  double t = 1.0;
  long substeps = 0;
  for (auto _ : state) {
    substeps += gas->advance(m, t, dt).substeps;
    t += dt;
  }
  state.counters["cells"] = static_cast<double>(n) * n;
  state.counters["substeps"] =
      benchmark::Counter(static_cast<double>(substeps), benchmark::Counter::kAvgIterations);
}

BENCHMARK(BM_NeighborListBuild)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Contacts)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Deposit)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExplicitGasStep)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExplicitGasGrid)
    ->Arg(96)
    ->Arg(128)
    ->Arg(167)
    ->Arg(240)
    ->Arg(334)
    ->Arg(500)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace af

BENCHMARK_MAIN();
