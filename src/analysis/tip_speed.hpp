#pragma once
// analysis/ may include core/ and its own headers only.
#include <span>

namespace af::analysis {

// The tip's speed on the linear stretch of Y_t(t): the least-squares slope of Y_t against t over
// the times in [t_begin, t_end] where Y_t is at least start_fraction of its value at t_end.
// The lower bound leaves out the start-up, while the tips are shorter than a few finger widths
// and still accelerate; t_end is the end of the fit window (before the arrest). The paper's
// claim Y_t = sqrt(P_I) f(t) with f nearly linear makes this speed grow as P_I^(1/2).
struct TipSpeed {
  bool ok = false;
  double speed = 0.0;    // m/s
  double t_first = 0.0;  // s, the first time fitted
  double t_last = 0.0;   // s, the last time fitted
  int points = 0;
};
inline constexpr double kSpeedStartFraction = 0.2;

TipSpeed tip_speed(std::span<const double> t, std::span<const double> tip_y, double t_begin,
                   double t_end, double start_fraction = kSpeedStartFraction);

}  // namespace af::analysis
