#include "run/metrics_row.hpp"

#include <fmt/format.h>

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
    {"rebuilds", "1", "{}", &S::rebuilds},
    {"wall_s", "s", "{:.3f}", &S::wall_s},
};

}  // namespace

std::span<const MetricsColumn> metrics_columns() {
  return kMetricsColumns;
}

const std::string& metrics_header() {
  static const std::string header = [] {
    std::string h;
    for (const MetricsColumn& c : kMetricsColumns) {
      if (!h.empty()) h += ',';
      h += c.name;
    }
    return h + "\n";
  }();
  return header;
}

bool upgrade_metrics_table(std::string& table) {
  const std::string& now = metrics_header();
  if (table.rfind(now, 0) == 0) return true;
  // Until k_peak came, after k_mean (the 16th column).
  static const std::string before_k_peak = [] {
    std::string h = metrics_header();
    h.erase(h.find(",k_peak"), 7);
    return h;
  }();
  if (table.rfind(before_k_peak, 0) != 0) return false;
  std::string out = now;
  std::size_t at = before_k_peak.size();
  while (at < table.size()) {
    std::size_t end = table.find('\n', at);
    end = end == std::string::npos ? table.size() : end + 1;
    std::string row = table.substr(at, end - at);
    std::size_t comma = 0;
    for (int k = 0; k < 16 && comma != std::string::npos; ++k) comma = row.find(',', comma + 1);
    if (comma == std::string::npos) return false;
    row.insert(comma, ",nan");
    out += row;
    at = end;
  }
  table = std::move(out);
  return true;
}

std::string metrics_row(const MetricsSample& s) {
  std::string row;
  for (const MetricsColumn& c : kMetricsColumns) {
    if (!row.empty()) row += ',';
    std::visit([&](auto member) { row += fmt::format(fmt::runtime(c.format), s.*member); },
               c.field);
  }
  return row + "\n";
}

}  // namespace af::run
