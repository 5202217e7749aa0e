#pragma once
// RUN/metrics.csv, the run's table (io/run_files.hpp's "metrics"): one row at every output and
// every run.metrics_interval between, each the simulation measured (run/metrics_row.hpp's
// columns). The rows also live in the loop state, so that a checkpoint carries the table up to
// its step and a resume rewrites it from there; Y_t's growth (run.tip_stall_fraction) and the
// last time it grew (run.stop_after_tip_stall) are kept from the rows.
#include <filesystem>

#include "analysis/finger_analysis.hpp"
#include "coupling/simulation.hpp"
#include "run/checkpoint_state.hpp"
#include "run/metrics_row.hpp"
#include "run/schedule.hpp"
#include "run/tip_growth.hpp"

namespace af::run {

class MetricsWriter {
 public:
  static constexpr const char* kFiles = "metrics";  // its entry in io/run_files.hpp
  MetricsWriter(const SceneDef& scene, const SimulationInfo& info);

  // The table as the loop state holds it: a new run's header, or on a resume the rows up to the
  // checkpoint (later ones are dropped and measured again); the next row between outputs is the
  // first after `step`.
  void start(const std::filesystem::path& dir, const LoopState& ls, long step);
  // A resume: the checkpoint's rows' Y_t into the growth; throws std::runtime_error on a table
  // without Y_t.
  void take_rows(const LoopState& ls) { growth_.add_table(ls.metrics, metrics_tip_column(table_)); }
  // A row between outputs is due (never with run.metrics_interval = 0).
  bool due(long step) const { return trigger_.next_step() >= 0 && step >= trigger_.next_step(); }
  // Measures `sim` and appends its row: one row appended, not the table rewritten, so a crash
  // leaves at most a torn last row, which a resume replaces with the checkpoint's rows. Y_t
  // goes into the loop state (and its stall reference). A row due at this step too is this one.
  const MetricsSample& write(const std::filesystem::path& dir, Simulation& sim, LoopState& ls,
                             double wall_s);
  const MetricsSample& last() const { return last_; }
  const TipGrowth& growth() const { return growth_; }

 private:
  MetricsSample measure(Simulation& sim, LoopState& ls, double wall_s);
  // The pattern's columns: the channel's from the inlet, a radial run's from the hole.
  void measure_channel(const Field2D& rho, MetricsSample& m);
  void measure_radial(const Simulation& sim, const Field2D& rho, MetricsSample& m) const;

  MetricsTable table_;
  double rho_s0_, diameter_;
  double interval_, dt_;
  MetricsTrigger trigger_;
  TipGrowth growth_;
  analysis::FingerSpectrum spectrum_;
  MetricsSample last_;
};

}  // namespace af::run
