#include "run/metrics_writer.hpp"

#include <algorithm>

#include "analysis/finger_shape.hpp"
#include "analysis/radial_pattern.hpp"
#include "io/atomic_file.hpp"
#include "io/run_files.hpp"

namespace af::run {

namespace fs = std::filesystem;

MetricsWriter::MetricsWriter(const SceneDef& scene, const SimulationInfo& info)
    : table_(metrics_table_for(scene.cell.shape)),
      rho_s0_(scene.grains.rho_s0),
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
  const std::string row = metrics_row(last_, table_);
  append_file(dir / run_file::kMetrics, row);
  ls.metrics += row;
  growth_.add(last_.t, ls.tip);  // the tip in the table's coordinate: Y_t or R_t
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
    // Over the domain's cells (all of the channel's; a radial cell's outside keeps P0).
    const std::vector<std::uint8_t>& inside = gas->faces().inside;
    double cells = 0.0;
    for (std::size_t c = 0; c < p.size(); ++c) {
      if (c < inside.size() && !inside[c]) continue;
      m.p_max = std::max(m.p_max, p[c]), m.p_mean += p[c], cells += 1.0;
    }
    m.p_mean /= cells;
    m.gas_mass_in = gas->mass_in(), m.gas_mass_out = gas->mass_out();
    const double expect = ls.mass0 + gas->mass_in() - gas->mass_out();
    m.mass_balance_rel = (m.gas_mass - expect) / ls.mass0;
  }
  m.gas_substeps = gc.substeps, m.solver_iterations = gc.iterations;
  m.solver_residual = gc.max_residual;
  const Field2D& rho = sim.medium().rho_s;
  if (table_ == MetricsTable::radial)
    measure_radial(sim, rho, m);
  else
    measure_channel(rho, m);
  ls.tip = table_ == MetricsTable::radial ? m.tip_radius : m.tip_y;
  if (ls.tip > ls.stall_tip + diameter_) ls.stall_tip = ls.tip, ls.stall_since = sim.time();
  m.rebuilds = gs.rebuilds();
  m.wall_s = wall_s;
  return m;
}

void MetricsWriter::measure_channel(const Field2D& rho, MetricsSample& m) {
  const analysis::TipRegion region = analysis::inlet_region(rho, 0.5 * rho_s0_);
  m.tip_y = region.tip_y;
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
}

// A ring is compacted when its mean solid fraction is 2 % over rho_s0: a ring of a hundred cells
// averages a fresh packing's 5 % cell-to-cell fluctuation down to about 0.5 %.
void MetricsWriter::measure_radial(const Simulation& sim, const Field2D& rho,
                                   MetricsSample& m) const {
  const Domain& d = sim.setup().domain;
  const analysis::RadialFrame frame{d.cx, d.cy, d.hole_radius, d.outer_radius};
  const analysis::RadialMeasures r =
      analysis::measure_radial(rho, frame, 0.5 * rho_s0_, 1.02 * rho_s0_);
  m.tip_radius = r.tip_radius, m.invaded_area = r.invaded_area;
  m.finger_count = r.finger_count, m.finger_width = r.finger_width;
  m.compacted_radius = r.compacted_radius;
  m.dimension_box = r.dimension_box, m.dimension_mass = r.dimension_mass;
}

}  // namespace af::run
