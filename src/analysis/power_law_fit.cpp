#include "analysis/power_law_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace af::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_pressure(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}
}  // namespace

LineFit fit_line(std::span<const double> x, std::span<const double> y, const char* what) {
  if (x.size() != y.size())
    throw std::invalid_argument(std::string(what) + ": x and y differ in length");
  const std::size_t n = x.size();
  if (n < 2) throw std::invalid_argument(std::string(what) + ": needs at least 2 points");
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument(std::string(what) + ": all x are equal");
  LineFit f;
  f.points = static_cast<int>(n);
  f.slope = sxy / sxx;
  f.mean_x = mx, f.mean_y = my;
  if (n < 3) {
    f.slope_stderr = kNaN;
  } else {
    double ssr = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double r = y[i] - my - f.slope * (x[i] - mx);
      ssr += r * r;
    }
    f.slope_stderr = std::sqrt(ssr / (n - 2) / sxx);
  }
  return f;
}

PowerLawFit fit_power_law(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_power_law: x and y differ in length");
  const std::size_t n = x.size();
  if (n < 2) throw std::invalid_argument("fit_power_law: needs at least 2 points");
  std::vector<double> lx(n), ly(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] > 0.0 && y[i] > 0.0))
      throw std::invalid_argument("fit_power_law: values must be finite and positive");
    lx[i] = std::log(x[i]);
    ly[i] = std::log(y[i]);
  }
  const LineFit line = fit_line(lx, ly, "fit_power_law");
  PowerLawFit f;
  f.points = line.points;
  f.beta = line.slope;
  f.beta_stderr = line.slope_stderr;
  f.prefactor = std::exp(line.mean_y - f.beta * line.mean_x);
  return f;
}

std::optional<std::string> window_error(const EarlyWindow& w, const WindowNames& n) {
  if (!(w.t_max > w.t_min))
    return fmt::format("{} ({}) must be above {} ({})", n.t_max, w.t_max, n.t_min, w.t_min);
  if (!(w.y_max_fraction >= 0.0 && w.y_max_fraction <= 1.0))
    return fmt::format("{} ({}) must be in [0, 1]", n.y_max, w.y_max_fraction);
  if (!(w.stall_fraction > 0.0))
    return fmt::format("{} ({}) must be positive", n.stall, w.stall_fraction);
  return std::nullopt;
}

double time_tolerance(std::span<const double> t) {
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > t[i - 1]) spacing = std::min(spacing, t[i] - t[i - 1]);
  return std::isfinite(spacing) ? 0.05 * spacing : 0.0;
}

double interpolate(std::span<const double> t, std::span<const double> v, double x,
                   double tolerance) {
  if (t.empty() || t.size() != v.size() ||
      !(x >= t.front() - tolerance && x <= t.back() + tolerance))
    return kNaN;
  if (x <= t.front()) return v.front();
  if (x >= t.back()) return v.back();
  auto it = std::lower_bound(t.begin(), t.end(), x);
  std::size_t k = static_cast<std::size_t>(it - t.begin());
  if (t[k] == x) return v[k];
  double t0 = t[k - 1], t1 = t[k];
  double w = (x - t0) / (t1 - t0);
  return v[k - 1] + w * (v[k] - v[k - 1]);
}

namespace {

// The value at the output nearest to x.
double nearest_value(std::span<const double> t, std::span<const double> v, double x) {
  auto it = std::lower_bound(t.begin(), t.end(), x);
  std::size_t k = static_cast<std::size_t>(it - t.begin());
  if (k == t.size() || (k > 0 && x - t[k - 1] < t[k] - x)) --k;
  return v[k];
}

// beta as the mean of beta(t) over the window, its spread and mean standard error.
void slope_statistics(BetaFit& out) {
  const std::size_t nt = out.times.size();
  double mean = 0.0;
  for (double s : out.slopes) mean += s;
  mean /= nt;
  double var = 0.0;
  for (double s : out.slopes) var += (s - mean) * (s - mean);
  out.beta = mean;
  out.beta_spread = nt > 1 ? std::sqrt(var / (nt - 1)) : 0.0;
  double se = 0.0;
  int se_n = 0;
  for (double s : out.stderrs)
    if (std::isfinite(s)) {
      se += s;
      ++se_n;
    }
  out.beta_stderr_mean = se_n > 0 ? se / se_n : kNaN;
  out.beta_uncertainty = std::sqrt(out.beta_spread * out.beta_spread +
                                   (se_n > 0 ? out.beta_stderr_mean * out.beta_stderr_mean : 0.0));
}

// One least-squares fit of log Y_t = beta log P_I + c(t) over all window times: pooled_y[k][r]
// is run r's Y_t at window time k.
void pooled_fit(const std::vector<double>& p, const std::vector<std::vector<double>>& pooled_y,
                BetaFit& out) {
  const std::size_t nt = out.times.size();
  // Pooled fit with one intercept per time: the same runs at every time, so the centred
  // log P_I is the same at every time.
  const std::size_t nr = p.size();
  double mx = 0.0;
  std::vector<double> lx(nr);
  for (std::size_t r = 0; r < nr; ++r) mx += (lx[r] = std::log(p[r]));
  mx /= nr;
  double sxx = 0.0;
  for (std::size_t r = 0; r < nr; ++r) sxx += (lx[r] - mx) * (lx[r] - mx);
  std::vector<double> my(nt, 0.0);
  double sxy = 0.0;
  for (std::size_t k = 0; k < nt; ++k) {
    for (std::size_t r = 0; r < nr; ++r) my[k] += std::log(pooled_y[k][r]);
    my[k] /= nr;
    for (std::size_t r = 0; r < nr; ++r) sxy += (lx[r] - mx) * (std::log(pooled_y[k][r]) - my[k]);
  }
  out.pooled_beta = sxy / (sxx * nt);
  const double dof = static_cast<double>(nr * nt) - nt - 1.0;
  if (dof > 0) {
    double ssr = 0.0;
    for (std::size_t k = 0; k < nt; ++k)
      for (std::size_t r = 0; r < nr; ++r) {
        double res = std::log(pooled_y[k][r]) - my[k] - out.pooled_beta * (lx[r] - mx);
        ssr += res * res;
      }
    out.pooled_stderr = std::sqrt(ssr / dof / (sxx * nt));
  } else {
    out.pooled_stderr = kNaN;
  }
}

}  // namespace

BetaFit fit_beta_early(std::span<const TipCurve> curves_in, const EarlyWindow& window) {
  BetaFit out;
  std::vector<const TipCurve*> curves;
  for (const TipCurve& c : curves_in)
    if (c.injection_pressure > 0.0 && !c.t.empty() && c.t.size() == c.tip_y.size())
      curves.push_back(&c);
  out.runs = static_cast<int>(curves.size());
  std::vector<double> distinct;
  for (const TipCurve* c : curves)
    if (std::none_of(distinct.begin(), distinct.end(),
                     [&](double p) { return same_pressure(p, c->injection_pressure); }))
      distinct.push_back(c->injection_pressure);
  out.pressures = static_cast<int>(distinct.size());
  if (out.pressures < 2) {
    out.reason = "needs runs at 2 or more injection pressures (P_I > 0), got " +
                 std::to_string(out.pressures);
    return out;
  }

  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (const TipCurve* c : curves) {
    lo = std::max(lo, c->t.front());
    hi = std::min(hi, c->t.back());
  }
  const double tol = time_tolerance(curves.front()->t);
  lo = std::max(lo - tol, window.t_min);
  hi = std::min(hi + tol, window.t_max);

  std::vector<double> p(curves.size()), y(curves.size()), y_top(curves.size(), 0.0);
  for (std::size_t r = 0; r < curves.size(); ++r)
    for (double v : curves[r]->tip_y)
      if (std::isfinite(v)) y_top[r] = std::max(y_top[r], v);
  for (std::size_t r = 0; r < curves.size(); ++r) p[r] = curves[r]->injection_pressure;
  bool started = false;
  // Rows of the pooled fit: y values per window time, in run order.
  std::vector<std::vector<double>> pooled_y;
  for (double t : curves.front()->t) {
    if (t < lo || t > hi) continue;
    bool usable = true;
    for (std::size_t r = 0; r < curves.size() && usable; ++r) {
      const TipCurve& c = *curves[r];
      y[r] = interpolate(c.t, c.tip_y, t, tol);
      // A run with no finger yet at its own output of this time is not usable there, even if
      // interpolating towards its next output gives a sliver of a tip (seeds write their
      // outputs a step apart: a grid time just after a run's Y_t = 0 output gave Y_t of 1e-9 m,
      // and beta(t) = 1.45 from the logarithm of it).
      usable = std::isfinite(y[r]) && y[r] > 0.0 && nearest_value(c.t, c.tip_y, t) > 0.0 &&
               (c.length <= 0.0 || y[r] < window.y_max_fraction * c.length) &&
               y[r] < window.stall_fraction * y_top[r];
    }
    if (!usable) {
      if (started) break;
      continue;
    }
    started = true;
    PowerLawFit f = fit_power_law(p, y);
    out.times.push_back(t);
    out.slopes.push_back(f.beta);
    out.stderrs.push_back(f.beta_stderr);
    pooled_y.push_back(y);
  }
  if (out.times.empty()) {
    out.reason = "no output time where every run has 0 < Y_t < " +
                 std::to_string(window.y_max_fraction) + " L and Y_t < " +
                 std::to_string(window.stall_fraction) + " of its largest, within the time window";
    return out;
  }
  out.t_begin = out.times.front();
  out.t_end = out.times.back();
  if (out.times.size() < static_cast<std::size_t>(kMinBetaTimes)) {
    // One or two times give a slope at a point, not an exponent of the growth.
    out.reason = "only " + std::to_string(out.times.size()) +
                 " output time(s) in the window where every run has a tip, fewer than " +
                 std::to_string(kMinBetaTimes) +
                 ": give the runs denser outputs "
                 "(run.output_interval) or a longer run.end_time";
    return out;
  }

  slope_statistics(out);
  pooled_fit(p, pooled_y, out);
  out.ok = true;
  return out;
}

SeedBetas fit_beta_by_seed(std::span<const TipCurve> curves, std::span<const std::uint64_t> seed_of,
                           const EarlyWindow& window) {
  SeedBetas out;
  std::vector<std::uint64_t> seeds(
      seed_of.begin(),
      seed_of.begin() + static_cast<std::ptrdiff_t>(std::min(seed_of.size(), curves.size())));
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  for (std::uint64_t s : seeds) {
    std::vector<TipCurve> mine;
    for (std::size_t r = 0; r < curves.size() && r < seed_of.size(); ++r)
      if (seed_of[r] == s) mine.push_back(curves[r]);
    const BetaFit f = fit_beta_early(mine, window);
    if (!f.ok) {
      out.unfitted.push_back(s);
      continue;
    }
    out.seeds.push_back(s);
    out.betas.push_back(f.beta);
  }
  const std::size_t n = out.betas.size();
  if (n == 0) return out;
  double sum = 0.0;
  for (double b : out.betas) sum += b;
  out.mean = sum / static_cast<double>(n);
  double ss = 0.0;
  for (double b : out.betas) ss += (b - out.mean) * (b - out.mean);
  out.stddev = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  return out;
}

}  // namespace af::analysis
