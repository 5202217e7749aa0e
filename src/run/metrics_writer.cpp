#include "run/metrics_writer.hpp"

#include <algorithm>

#include "analysis/finger_shape.hpp"
#include "io/atomic_file.hpp"
#include "io/run_files.hpp"

namespace af::run {

namespace fs = std::filesystem;

MetricsWriter::MetricsWriter(const SceneDef& scene, const SimulationInfo& info)
    : rho_s0_(scene.grains.rho_s0),
      diameter_(scene.grains.diameter),
      interval_(scene.run.metrics_interval),
      dt_(info.dt),
      trigger_(scene.run.metrics_interval, info.dt, 0),
      growth_(scene.run.stop_after_tip_stall, 0.5 * info.dt),
      spectrum_(info.nx) {}

void MetricsWriter::start(const fs::path& dir, const LoopState& ls, long step) {
  write_file_atomic(dir / run_file::kMetrics, ls.metrics);
  // Every row up to the checkpoint's step is in its table: the next is the first after it.
  trigger_ = MetricsTrigger(interval_, dt_, step);
}

const MetricsSample& MetricsWriter::write(const fs::path& dir, Simulation& sim, LoopState& ls,
                                          double wall_s) {
  last_ = measure(sim, ls, wall_s);
  const std::string row = metrics_row(last_);
  append_file(dir / run_file::kMetrics, row);
  ls.metrics += row;
  growth_.add(last_.t, last_.tip_y);
  trigger_.due(sim.steps());
  return last_;
}

MetricsSample MetricsWriter::measure(Simulation& sim, LoopState& ls, double wall_s) {
  const GrainSystem& gs = sim.grains();
  const Simulation::GasCounters gc = sim.take_gas_counters();
  MetricsSample m;
  m.t = sim.time(), m.step = sim.steps();
  m.kinetic_energy = gs.kinetic_energy();
  m.max_overlap_rel = gs.max_overlap_rel();
  m.contacts_per_grain = gs.contacts_per_grain();
  if (const PressureField* gas = sim.gas()) {
    const auto& p = gas->pressure().data;
    m.gas_mass = gas->gas_mass();
    for (double v : p) m.p_max = std::max(m.p_max, v), m.p_mean += v;
    m.p_mean /= static_cast<double>(p.size());
    m.gas_mass_in = gas->mass_in(), m.gas_mass_out = gas->mass_out();
    const double expect = ls.mass0 + gas->mass_in() - gas->mass_out();
    m.mass_balance_rel = (m.gas_mass - expect) / ls.mass0;
  }
  m.gas_substeps = gc.substeps, m.solver_iterations = gc.iterations;
  m.solver_residual = gc.max_residual;
  Field2D rho = sim.medium().rho_s;
  const analysis::TipRegion region = analysis::inlet_region(rho, 0.5 * rho_s0_);
  ls.tip = m.tip_y = region.tip_y;
  if (ls.tip > ls.stall_tip + diameter_) ls.stall_tip = ls.tip, ls.stall_since = sim.time();
  const int tip_rows = analysis::rows_to_tip(region);
  if (tip_rows > 0) {
    const analysis::FingerSpectrum::Stats k = spectrum_.stats(rho, 0, tip_rows);
    m.k_mean = k.k_mean, m.k_peak = k.k_peak;
  }
  const analysis::FingerRows fingers = analysis::finger_rows_outer_half(region, rho);
  m.finger_count = fingers.count, m.finger_width = fingers.width;
  const analysis::FingerShape shape =
      analysis::finger_shape(region, rho.nx, rho.dx, rho.dy, fingers.width);
  m.gap_depth = shape.gap_depth, m.finger_length = shape.finger_length;
  m.branch_points = shape.branch_points;
  m.rebuilds = gs.rebuilds();
  m.wall_s = wall_s;
  return m;
}

}  // namespace af::run
