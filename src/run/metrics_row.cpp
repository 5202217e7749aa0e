#include "run/metrics_row.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string_view>
#include <vector>

namespace af::run {
namespace {

using S = MetricsSample;

// The formats are those of the first metrics tables: a change of one changes every row written
// from then on, and the checkpoint's rows would no longer match a rerun's.
constexpr MetricsColumn kMetricsColumns[] = {
    {"t", "s", "{}", &S::t},  // shortest round trip: full precision, as the fields JSON
    {"step", "1", "{}", &S::step},
    {"kinetic_energy", "J", "{:.9g}", &S::kinetic_energy},
    {"max_overlap_rel", "1", "{:.6g}", &S::max_overlap_rel},
    {"contacts_per_grain", "1", "{:.4f}", &S::contacts_per_grain},
    {"gas_mass", "kg", "{:.12g}", &S::gas_mass},
    {"gas_mass_in", "kg", "{:.9g}", &S::gas_mass_in},
    {"gas_mass_out", "kg", "{:.9g}", &S::gas_mass_out},
    {"mass_balance_rel", "1", "{:.3e}", &S::mass_balance_rel},
    {"p_max", "Pa", "{:.9g}", &S::p_max},
    {"p_mean", "Pa", "{:.9g}", &S::p_mean},
    {"gas_substeps", "1", "{}", &S::gas_substeps},
    {"solver_iterations", "1", "{}", &S::solver_iterations},
    {"solver_residual", "1", "{:.3e}", &S::solver_residual},
    {"tip_y", "m", "{:.6g}", &S::tip_y},
    {"k_mean", "1/m", "{:.6g}", &S::k_mean},
    {"k_peak", "1/m", "{:.6g}", &S::k_peak},
    {"finger_count", "1", "{:.4g}", &S::finger_count},
    {"finger_width", "m", "{:.4g}", &S::finger_width},
    {"gap_depth", "m", "{:.6g}", &S::gap_depth},
    {"finger_length", "m", "{:.6g}", &S::finger_length},
    {"branch_points", "1", "{}", &S::branch_points},
    {"rebuilds", "1", "{}", &S::rebuilds},
    {"wall_s", "s", "{:.3f}", &S::wall_s},
};

// The channel's first 14 columns, the pattern in the distance from the hole, the last two.
constexpr MetricsColumn kRadialColumns[] = {
    kMetricsColumns[0],
    kMetricsColumns[1],
    kMetricsColumns[2],
    kMetricsColumns[3],
    kMetricsColumns[4],
    kMetricsColumns[5],
    kMetricsColumns[6],
    kMetricsColumns[7],
    kMetricsColumns[8],
    kMetricsColumns[9],
    kMetricsColumns[10],
    kMetricsColumns[11],
    kMetricsColumns[12],
    kMetricsColumns[13],
    {"tip_radius", "m", "{:.6g}", &S::tip_radius},
    {"invaded_area", "m^2", "{:.6g}", &S::invaded_area},
    {"finger_count", "1", "{:.4g}", &S::finger_count},
    {"finger_width", "m", "{:.4g}", &S::finger_width},
    {"compacted_radius", "m", "{:.6g}", &S::compacted_radius},
    {"dimension_box", "1", "{:.4g}", &S::dimension_box},
    {"dimension_mass", "1", "{:.4g}", &S::dimension_mass},
    kMetricsColumns[22],
    kMetricsColumns[23],
};

std::string header_of(std::span<const MetricsColumn> cols) {
  std::string h;
  for (const MetricsColumn& c : cols) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h + "\n";
}

}  // namespace

MetricsTable metrics_table_for(const std::string& shape) {
  return shape == "radial" ? MetricsTable::radial : MetricsTable::channel;
}

std::span<const MetricsColumn> metrics_columns(MetricsTable t) {
  if (t == MetricsTable::radial) return kRadialColumns;
  return kMetricsColumns;
}

const std::string& metrics_header(MetricsTable t) {
  static const std::string channel = header_of(kMetricsColumns);
  static const std::string radial = header_of(kRadialColumns);
  return t == MetricsTable::radial ? radial : channel;
}

const char* metrics_tip_column(MetricsTable t) {
  return t == MetricsTable::radial ? "tip_radius" : "tip_y";
}

namespace {

std::vector<std::string> split_commas(std::string_view line) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t comma = line.find(',', at);
    out.emplace_back(line.substr(at, comma == std::string_view::npos ? line.npos : comma - at));
    if (comma == std::string_view::npos) return out;
    at = comma + 1;
  }
}

// Today's header without the columns added since: the headers of earlier tables, newest first.
std::vector<std::string> earlier_headers() {
  static const std::vector<std::vector<std::string_view>> added = {
      {"gap_depth", "finger_length", "branch_points"},
      {"gap_depth", "finger_length", "branch_points", "k_peak"},
  };
  std::vector<std::string> out;
  for (const auto& cols : added) {
    std::string h;
    for (const MetricsColumn& c : kMetricsColumns) {
      if (std::find(cols.begin(), cols.end(), std::string_view(c.name)) != cols.end()) continue;
      if (!h.empty()) h += ',';
      h += c.name;
    }
    out.push_back(h + "\n");
  }
  return out;
}

}  // namespace

bool upgrade_metrics_table(std::string& table) {
  const std::string& now = metrics_header();
  if (table.rfind(now, 0) == 0) return true;
  if (table.rfind(metrics_header(MetricsTable::radial), 0) == 0) return true;
  static const std::vector<std::string> earlier = earlier_headers();
  const auto old = std::find_if(earlier.begin(), earlier.end(),
                                [&](const std::string& h) { return table.rfind(h, 0) == 0; });
  if (old == earlier.end()) return false;
  // Each of today's columns from the old column of its name, or "nan".
  const std::vector<std::string> old_names =
      split_commas(std::string_view(*old).substr(0, old->size() - 1));
  std::vector<int> from;
  for (const MetricsColumn& c : kMetricsColumns) {
    const auto it = std::find(old_names.begin(), old_names.end(), c.name);
    from.push_back(it == old_names.end() ? -1 : static_cast<int>(it - old_names.begin()));
  }
  std::string out = now;
  std::size_t at = old->size();
  while (at < table.size()) {
    std::size_t end = table.find('\n', at);
    const bool newline = end != std::string::npos;
    end = newline ? end : table.size();
    const std::vector<std::string> fields =
        split_commas(std::string_view(table).substr(at, end - at));
    if (fields.size() != old_names.size()) return false;
    std::string row;
    for (int k : from) {
      if (!row.empty()) row += ',';
      row += k < 0 ? std::string("nan") : fields[static_cast<std::size_t>(k)];
    }
    out += row + (newline ? "\n" : "");
    at = newline ? end + 1 : end;
  }
  table = std::move(out);
  return true;
}

std::string metrics_row(const MetricsSample& s, MetricsTable t) {
  std::string row;
  for (const MetricsColumn& c : metrics_columns(t)) {
    if (!row.empty()) row += ',';
    std::visit([&](auto member) { row += fmt::format(fmt::runtime(c.format), s.*member); },
               c.field);
  }
  return row + "\n";
}

}  // namespace af::run
