#pragma once
// The metrics table (RUN/metrics.csv): one row per output time. One table of columns makes both
// the header and every row, so they cannot drift apart; a new column is one line in
// kMetricsColumns (metrics_row.cpp) and one field here. A radial run's table has its own
// columns for the pattern (kRadialColumns: R_t, the fingers on circles, the compacted annulus,
// the fractal dimensions) in place of the channel's rows and spectrum; the rest are shared.
#include <cstdint>
#include <span>
#include <string>
#include <variant>

namespace af::run {

// What one output measures.
struct MetricsSample {
  double t = 0.0;
  std::int64_t step = 0;
  double kinetic_energy = 0.0, max_overlap_rel = 0.0, contacts_per_grain = 0.0;
  double gas_mass = 0.0, gas_mass_in = 0.0, gas_mass_out = 0.0, mass_balance_rel = 0.0;
  double p_max = 0.0, p_mean = 0.0;
  std::int64_t gas_substeps = 0, solver_iterations = 0;
  double solver_residual = 0.0;
  double tip_y = 0.0, k_mean = 0.0, k_peak = 0.0, finger_count = 0.0, finger_width = 0.0;
  double gap_depth = 0.0, finger_length = 0.0;  // analysis/finger_shape.hpp
  std::int64_t branch_points = 0;
  // A radial run's pattern (analysis/radial_pattern.hpp's RadialMeasures).
  double tip_radius = 0.0, invaded_area = 0.0, compacted_radius = 0.0;
  double dimension_box = 0.0, dimension_mass = 0.0;
  std::int64_t rebuilds = 0;
  double wall_s = 0.0;
};

struct MetricsColumn {
  const char* name;    // the header's name
  const char* unit;    // SI unit, "1" for a pure number
  const char* format;  // {fmt} replacement field of the value
  std::variant<double MetricsSample::*, std::int64_t MetricsSample::*> field;
};

// Which table: the domain's shape's (a scene's cell.shape).
enum class MetricsTable { channel, radial };
MetricsTable metrics_table_for(const std::string& shape);

std::span<const MetricsColumn> metrics_columns(MetricsTable t = MetricsTable::channel);

// "t,step,...,wall_s\n".
const std::string& metrics_header(MetricsTable t = MetricsTable::channel);

// The column the tip's advance is read from: tip_y, or a radial table's tip_radius.
const char* metrics_tip_column(MetricsTable t);

// One row, "\n"-terminated, in the columns of metrics_header(t).
std::string metrics_row(const MetricsSample& s, MetricsTable t = MetricsTable::channel);

// A metrics table (header and rows, as a checkpoint keeps it) written before a column was added,
// brought to today's columns so that the run resumes: each added column reads "nan" in the rows
// from before it existed. Returns false, leaving the table alone, for a header that is neither
// today's (either table's) nor an earlier channel one (before k_peak; before gap_depth,
// finger_length, branch_points).
bool upgrade_metrics_table(std::string& table);

}  // namespace af::run
