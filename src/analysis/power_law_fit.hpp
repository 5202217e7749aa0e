#pragma once
// analysis/ may include core/ and its own headers only.
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace af::analysis {

// y = mean_y + slope (x - mean_x), fitted by least squares (centred sums: x values that sit
// close together, as log P_I do, would cancel in raw sums of squares).
struct LineFit {
  double slope = 0.0;
  double slope_stderr = 0.0;  // NaN with fewer than 3 points
  double mean_x = 0.0, mean_y = 0.0;
  int points = 0;
};
// Throws std::invalid_argument when the spans differ in length, hold fewer than 2 points, or all
// x are equal (`what` names the caller in the message).
LineFit fit_line(std::span<const double> x, std::span<const double> y,
                 const char* what = "fit_line");

// y = prefactor x^beta, fitted by least squares on (log x, log y).
struct PowerLawFit {
  double beta = 0.0;
  double beta_stderr = 0.0;  // standard error of the slope; NaN with fewer than 3 points
  double prefactor = 0.0;
  int points = 0;
};

// Throws std::invalid_argument when the spans differ in length, hold fewer than 2 points, a value
// is not finite and positive, or all x are equal.
PowerLawFit fit_power_law(std::span<const double> x, std::span<const double> y);

// One run's tip curve Y_t(t).
struct TipCurve {
  double injection_pressure = 0.0;  // Pa, P_I
  double length = 0.0;              // m, cell length L; <= 0 when unknown
  std::vector<double> t;            // s, increasing
  std::vector<double> tip_y;        // m
};

// Which times count as "early" for beta. A time t counts when t_min <= t <= t_max and every run
// has 0 < Y_t(t) < y_max_fraction L (runs with unknown L skip that bound) and Y_t(t) <
// stall_fraction max_t Y_t: before that some run has no finger yet; after it the finite cell
// bends the curves (the paper's Fig. 5), or some run's fingers have nearly stopped in the
// compacted packing, and the plateau heights then set the slope instead of the growth.
// The window is the first unbroken stretch of such times on the time grid.
struct EarlyWindow {
  double t_min = 0.0;           // s
  double t_max = 0.01;          // s; the paper's f(t) is almost linear below 0.01 s
  double y_max_fraction = 0.8;  // of L
  double stall_fraction = 0.9;  // of the run's own largest Y_t; above 1 turns the bound off
};

// The names the bounds of a window go by in a message: the figures command's options, or the
// keys of a sweep file's [figures] table.
struct WindowNames {
  const char* t_min = "--fit-t-min";
  const char* t_max = "--fit-t-max";
  const char* y_max = "--fit-y-max";
  const char* stall = "--fit-stall";
};

// Why a window cannot be fitted over (t_max not above t_min, y_max_fraction outside [0, 1],
// stall_fraction not positive), naming the bound; nullopt when it can.
std::optional<std::string> window_error(const EarlyWindow& w, const WindowNames& names = {});

// beta of Y_t ~ P_I^beta at early times, from several runs (seeds of one P_I may repeat).
//
// Method. The time grid is the output times of the first curve, restricted to the range every
// curve covers (give or take time_tolerance); the other curves are interpolated linearly onto
// it. At each window time, all runs'
// (log P_I, log Y_t) points are fitted by a line: its slope beta(t) and standard error. The
// result is the mean of beta(t) over the window; its uncertainty combines in quadrature the
// spread (standard deviation) of beta(t) over the window, which says how far Y_t is from
// separating as P_I^beta f(t), and the mean standard error of beta(t), which carries the scatter
// of seeds and pressures about the power law at one time. The latter is not divided by the
// square root of the number of times: successive times of one run are strongly correlated.
// A pooled fit log Y = beta log P_I + c(t) with one intercept per time is given beside it.
struct BetaFit {
  bool ok = false;
  std::string reason;  // why ok is false
  double beta = 0.0;
  double beta_uncertainty = 0.0;
  double beta_spread = 0.0;       // standard deviation of beta(t) over the window
  double beta_stderr_mean = 0.0;  // mean standard error of beta(t)
  double pooled_beta = 0.0;
  double pooled_stderr = 0.0;
  double t_begin = 0.0;  // s, first window time
  double t_end = 0.0;    // s, last window time
  int runs = 0;
  int pressures = 0;            // distinct P_I among the runs used
  std::vector<double> times;    // s, the window times
  std::vector<double> slopes;   // beta(t)
  std::vector<double> stderrs;  // standard error of beta(t); NaN with 2 runs
};

// The fewest window times a beta is fitted over (issue Q 6: a beta once came from one time).
inline constexpr int kMinBetaTimes = 3;

BetaFit fit_beta_early(std::span<const TipCurve> curves, const EarlyWindow& window = {});

// beta seed by seed: the runs of each seed (seed_of[r] for curves[r]; across the pressures)
// fitted alone by fit_beta_early over `window` (give it the ensemble fit's [t_begin, t_end] so
// that every seed is fitted over the same times), then the mean and the sample standard
// deviation over the seeds that could be fitted. That spread is how much beta moves from one
// packing to another, which the ensemble fit's uncertainty (the scatter at each time about one
// power law) does not say. Seeds in increasing order.
struct SeedBetas {
  std::vector<std::uint64_t> seeds;  // the seeds fitted
  std::vector<double> betas;
  double mean = 0.0, stddev = 0.0;      // stddev with n - 1; 0 for one seed
  std::vector<std::uint64_t> unfitted;  // seeds whose runs gave no fit (fewer than 2 P_I, ...)
};
SeedBetas fit_beta_by_seed(std::span<const TipCurve> curves, std::span<const std::uint64_t> seed_of,
                           const EarlyWindow& window);

// Linear interpolation of (t, v) at time x; NaN outside [t.front() - tolerance,
// t.back() + tolerance], the end values within `tolerance` beyond the ends.
double interpolate(std::span<const double> t, std::span<const double> v, double x,
                   double tolerance = 0.0);

// How far apart two runs' "same" output times may be: 5% of the smallest output spacing of t.
// Output times land on the first grain step past each multiple of the output interval, and the
// grain step differs between seeds (it follows the lightest pair), so seeds of one scene write
// times a step or so apart. 0 for fewer than 2 times.
double time_tolerance(std::span<const double> t);

}  // namespace af::analysis
