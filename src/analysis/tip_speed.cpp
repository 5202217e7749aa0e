#include "analysis/tip_speed.hpp"

#include <cmath>
#include <vector>

#include "analysis/power_law_fit.hpp"

namespace af::analysis {

TipSpeed tip_speed(std::span<const double> t, std::span<const double> tip_y, double t_begin,
                   double t_end, double start_fraction) {
  TipSpeed s;
  const double y_end = interpolate(t, tip_y, t_end, time_tolerance(t));
  if (!(y_end > 0.0)) return s;
  std::vector<double> ts, ys;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_begin && t[i] <= t_end && std::isfinite(tip_y[i]) &&
        tip_y[i] >= start_fraction * y_end)
      ts.push_back(t[i]), ys.push_back(tip_y[i]);
  if (ts.size() < 3) return s;
  // Output times increase strictly (read_run checks), so three of them always have a slope.
  s.speed = fit_line(ts, ys, "tip_speed").slope;
  s.ok = true;
  s.t_first = ts.front(), s.t_last = ts.back();
  s.points = static_cast<int>(ts.size());
  return s;
}

}  // namespace af::analysis
