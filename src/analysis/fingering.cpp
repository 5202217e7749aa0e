#include "analysis/fingering.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace af::analysis {

FingeringClass classify_fingering(const RunData& r) {
  FingeringClass c;
  if (r.gap_depth.size() != r.t.size()) {
    c.reason = "metrics.csv has no gap_depth column (a run from before it)";
    return c;
  }
  const double y_max = r.tip_y.empty() ? 0.0 : *std::max_element(r.tip_y.begin(), r.tip_y.end());
  std::vector<double> fractions;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double y = r.tip_y[i];
    if (y >= 0.9 * y_max) break;  // from here on the tips are arresting
    if (!(y >= 0.1 * y_max) || !(y > 0.0) || !std::isfinite(r.gap_depth[i])) continue;
    fractions.push_back(r.gap_depth[i] / y);
  }
  c.rows = static_cast<int>(fractions.size());
  if (c.rows < kMinFingeringRows) {
    c.reason = "fewer than " + std::to_string(kMinFingeringRows) +
               " rows of growth with a gap_depth (Y_t between 0.1 and 0.9 of its largest value)";
    c.rows = 0;
    return c;
  }
  std::sort(fractions.begin(), fractions.end());
  const std::size_t n = fractions.size();
  c.gap_fraction = n % 2 ? fractions[n / 2] : 0.5 * (fractions[n / 2 - 1] + fractions[n / 2]);
  c.kind = c.gap_fraction >= kPushedGapFraction ? FingeringKind::pushed : FingeringKind::fingers;
  return c;
}

const char* fingering_name(FingeringKind k) {
  switch (k) {
    case FingeringKind::fingers:
      return "fingers";
    case FingeringKind::pushed:
      return "pushed";
    case FingeringKind::unknown:
      break;
  }
  return "unknown";
}

}  // namespace af::analysis
