#include "analysis/power_law_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace af::analysis {
namespace {

TEST(FitPowerLaw, ExactDataGivesTheExponent) {
  std::vector<double> p = {0.5e5, 1e5, 1.5e5, 2e5, 2.5e5, 3e5};
  std::vector<double> y;
  for (double x : p) y.push_back(3.0e-4 * std::pow(x, 0.7));
  PowerLawFit f = fit_power_law(p, y);
  EXPECT_NEAR(f.beta, 0.7, 1e-12);
  EXPECT_NEAR(f.prefactor, 3.0e-4, 1e-12);
  EXPECT_LT(f.beta_stderr, 1e-10);
  EXPECT_EQ(f.points, 6);
}

TEST(FitPowerLaw, StandardErrorMatchesTheTextbookFormula) {
  // log x = 0, 1, 2 and log y = 0, 2.3, 4: slope 2, intercept 0.1, residuals -0.1, 0.2, -0.1,
  // so stderr = sqrt(SSR / (n - 2) / Sxx) = sqrt(0.06 / 1 / 2).
  std::vector<double> x = {1.0, std::exp(1.0), std::exp(2.0)};
  std::vector<double> y = {1.0, std::exp(2.0 + 0.3), std::exp(4.0)};
  PowerLawFit f = fit_power_law(x, y);
  EXPECT_NEAR(f.beta, 2.0, 1e-12);
  EXPECT_NEAR(f.beta_stderr, std::sqrt((0.01 + 0.04 + 0.01) / 1.0 / 2.0), 1e-12);
}

TEST(FitPowerLaw, BadInputThrows) {
  std::vector<double> a = {1, 2}, b = {1, 2, 3}, z = {1, 0}, same = {2, 2};
  EXPECT_THROW(fit_power_law(a, b), std::invalid_argument);
  EXPECT_THROW(fit_power_law(a, z), std::invalid_argument);
  EXPECT_THROW(fit_power_law(same, a), std::invalid_argument);
  std::vector<double> one = {1};
  EXPECT_THROW(fit_power_law(one, one), std::invalid_argument);
  EXPECT_TRUE(std::isnan(fit_power_law(a, a).beta_stderr));  // 2 points: no error estimate
}

// Runs at the paper's six pressures, `seeds` each: Y = A P^beta f(t) with f growing linearly after
// a delay, capped at the cell length, times a log-normal noise of relative size `noise` that is
// fixed per run plus a smaller one per time.
std::vector<TipCurve> synthetic_runs(double beta, int seeds, double noise, double length,
                                     unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<TipCurve> runs;
  const double a = 0.03 / std::pow(3e5, beta) / 0.01;  // Y(3e5 Pa, 10 ms) ~ 3 cm
  for (int pi = 1; pi <= 6; ++pi)
    for (int s = 0; s < seeds; ++s) {
      TipCurve c;
      c.injection_pressure = 0.5e5 * pi;
      c.length = length;
      double run_factor = std::exp(noise * gauss(rng));
      for (int k = 0; k <= 80; ++k) {
        double t = 2.5e-4 * k;
        double f = std::max(0.0, t - 5e-4);
        double y = a * std::pow(c.injection_pressure, beta) * f * run_factor *
                   std::exp(0.3 * noise * gauss(rng));
        c.t.push_back(t);
        c.tip_y.push_back(std::min(y, length));
      }
      runs.push_back(std::move(c));
    }
  return runs;
}

class BetaRecovery : public ::testing::TestWithParam<double> {};

TEST_P(BetaRecovery, RecoversTheExponentWithinItsUncertainty) {
  const double beta = GetParam();
  const double length = 0.03;
  std::vector<TipCurve> runs = synthetic_runs(beta, 3, 0.05, length, 12345);
  BetaFit fit = fit_beta_early(runs);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_EQ(fit.runs, 18);
  EXPECT_EQ(fit.pressures, 6);
  EXPECT_NEAR(fit.beta, beta, 0.05);
  EXPECT_LT(std::abs(fit.beta - beta), 3.0 * fit.beta_uncertainty);
  EXPECT_GT(fit.beta_uncertainty, 0.0);
  EXPECT_LT(fit.beta_uncertainty, 0.1);
  EXPECT_NEAR(fit.pooled_beta, beta, 0.05);
  // The window: after every run has a finger (t > 0.5 ms), before any reaches 0.8 L, and
  // within 10 ms.
  EXPECT_GT(fit.t_begin, 5e-4);
  EXPECT_LE(fit.t_end, 0.01 + 1e-12);
  for (const TipCurve& c : runs)
    for (std::size_t k = 0; k < c.t.size(); ++k)
      if (c.t[k] >= fit.t_begin && c.t[k] <= fit.t_end) {
        EXPECT_GT(c.tip_y[k], 0.0);
        EXPECT_LT(c.tip_y[k], 0.8 * length);
      }
  EXPECT_EQ(fit.times.size(), fit.slopes.size());
  EXPECT_GE(fit.times.size(), 5u);
}

INSTANTIATE_TEST_SUITE_P(Exponents, BetaRecovery, ::testing::Values(0.5, 0.7));

// Issue Q 6: a beta once came from one output time. Fewer than kMinBetaTimes window times fit
// none, saying why; the same runs with one time more fit.
TEST(BetaFit, FewerThanThreeWindowTimesFitNoBeta) {
  std::vector<TipCurve> runs = synthetic_runs(0.5, 1, 0.0, 1.0, 1);
  EarlyWindow w;
  w.t_min = runs.front().t[8], w.t_max = runs.front().t[9];
  const BetaFit two = fit_beta_early(runs, w);
  EXPECT_FALSE(two.ok);
  EXPECT_NE(two.reason.find("only 2 output time(s) in the window"), std::string::npos)
      << two.reason;
  w.t_max = runs.front().t[10];
  const BetaFit three = fit_beta_early(runs, w);
  ASSERT_TRUE(three.ok) << three.reason;
  EXPECT_NEAR(three.beta, 0.5, 1e-10);
}

TEST(BetaFit, NoiselessSeparableCurvesGiveTheExactExponentEverywhere) {
  std::vector<TipCurve> runs = synthetic_runs(0.5, 1, 0.0, 1.0, 1);
  BetaFit fit = fit_beta_early(runs);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.beta, 0.5, 1e-10);
  EXPECT_LT(fit.beta_uncertainty, 1e-8);
  EXPECT_NEAR(fit.t_end, 0.01, 1e-12);  // L is far: the time bound ends the window
}

TEST(BetaFit, TheCellLengthEndsTheWindow) {
  // At beta 0.5 the fastest run reaches 0.8 x 1 cm near 3.2 ms.
  std::vector<TipCurve> runs = synthetic_runs(0.5, 1, 0.0, 0.01, 1);
  BetaFit fit = fit_beta_early(runs);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_LT(fit.t_end, 3.3e-3);
  EXPECT_GT(fit.t_end, 2.5e-3);
  EXPECT_NEAR(fit.beta, 0.5, 1e-10);
}

TEST(BetaFit, StoppedFingersEndTheWindow) {
  // Growth as P_I^0.5 until the packing is compacted, then plateaus at heights that go as
  // P_I^0.2 (higher P_I stops earlier relative to its speed), well below 0.8 L: the plateaus
  // must not pull beta towards 0.2.
  std::vector<TipCurve> runs;
  for (int pi = 1; pi <= 6; ++pi) {
    TipCurve c;
    c.injection_pressure = 0.5e5 * pi;
    c.length = 0.05;
    for (int k = 0; k <= 80; ++k) {
      double t = 2.5e-4 * k;
      double grow = 2.0 * std::sqrt(c.injection_pressure / 1e5) * std::max(0.0, t - 5e-4);
      c.t.push_back(t);
      c.tip_y.push_back(std::min(grow, 0.006 * std::pow(c.injection_pressure / 1e5, 0.2)));
    }
    runs.push_back(std::move(c));
  }
  BetaFit fit = fit_beta_early(runs);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.beta, 0.5, 1e-9);
  // The fastest run stops first: 2 sqrt(3) (t - 0.5 ms) = 0.9 x 0.006 x 3^0.2 at t = 2.4 ms.
  EXPECT_LT(fit.t_end, 2.4e-3);
  EXPECT_GE(fit.t_end, 2.0e-3);

  EarlyWindow no_stall;
  no_stall.stall_fraction = 2.0;
  BetaFit biased = fit_beta_early(runs, no_stall);
  ASSERT_TRUE(biased.ok);
  EXPECT_LT(biased.beta, 0.45);  // what the plateaus do to it
}

TEST(BetaFit, RunsAtOnePressureCannotGiveBeta) {
  std::vector<TipCurve> runs = synthetic_runs(0.5, 3, 0.05, 0.03, 7);
  runs.resize(3);  // three seeds of P_I = 0.5e5 Pa only
  BetaFit fit = fit_beta_early(runs);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.reason.find("2 or more"), std::string::npos);
}

TEST(BetaFit, NoCommonFingerTimeGivesNoWindow) {
  std::vector<TipCurve> runs = synthetic_runs(0.5, 1, 0.0, 0.03, 1);
  for (double& y : runs[0].tip_y) y = 0.0;  // one run never fingers
  BetaFit fit = fit_beta_early(runs);
  EXPECT_FALSE(fit.ok);
}

TEST(Interpolate, LinearInsideNanOutside) {
  std::vector<double> t = {0.0, 1.0, 3.0}, v = {0.0, 2.0, 6.0};
  EXPECT_DOUBLE_EQ(interpolate(t, v, 2.0), 4.0);
  EXPECT_DOUBLE_EQ(interpolate(t, v, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(interpolate(t, v, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(interpolate(t, v, 3.5)));
  EXPECT_TRUE(std::isnan(interpolate(t, v, -0.1)));
  EXPECT_DOUBLE_EQ(interpolate(t, v, 3.05, 0.1), 6.0);  // within the tolerance: the end value
  EXPECT_DOUBLE_EQ(interpolate(t, v, -0.05, 0.1), 0.0);
  EXPECT_TRUE(std::isnan(interpolate(t, v, 3.2, 0.1)));
  EXPECT_DOUBLE_EQ(time_tolerance(t), 0.05);
  EXPECT_EQ(time_tolerance(std::vector<double>{1.0}), 0.0);
}

// Three packings with exponents 0.4, 0.5 and 0.6 (noiseless): each seed's own fit finds its
// exponent, their mean is 0.5 and their spread 0.1; a seed run at one pressure only is reported
// as unfitted, not averaged in.
TEST(BetaFit, SeedBySeedFitsGiveTheSpreadOverPackings) {
  std::vector<TipCurve> curves;
  std::vector<std::uint64_t> seed_of;
  const double exponents[] = {0.4, 0.5, 0.6};
  for (int s = 0; s < 3; ++s)
    for (TipCurve& c : synthetic_runs(exponents[s], 1, 0.0, 1.0, 1)) {
      curves.push_back(c);
      seed_of.push_back(static_cast<std::uint64_t>(7 - s));  // 7, 6, 5: out of order
    }
  curves.push_back(synthetic_runs(0.9, 1, 0.0, 1.0, 1).front());
  seed_of.push_back(9);
  const BetaFit all = fit_beta_early(curves);
  ASSERT_TRUE(all.ok) << all.reason;
  EarlyWindow w;
  w.t_min = all.t_begin, w.t_max = all.t_end;
  const SeedBetas sb = fit_beta_by_seed(curves, seed_of, w);
  ASSERT_EQ(sb.seeds, (std::vector<std::uint64_t>{5, 6, 7}));
  EXPECT_NEAR(sb.betas[0], 0.6, 1e-10);
  EXPECT_NEAR(sb.betas[1], 0.5, 1e-10);
  EXPECT_NEAR(sb.betas[2], 0.4, 1e-10);
  EXPECT_NEAR(sb.mean, 0.5, 1e-10);
  EXPECT_NEAR(sb.stddev, 0.1, 1e-10);
  EXPECT_EQ(sb.unfitted, (std::vector<std::uint64_t>{9}));
  const SeedBetas one = fit_beta_by_seed(std::span(curves).first(6), seed_of, w);
  ASSERT_EQ(one.betas.size(), 1u);
  EXPECT_EQ(one.stddev, 0.0);
}

// A run whose finger starts late writes Y_t = 0 at an output a hair before the first run's
// (seeds' outputs are a step apart): the window must not start there, where interpolating to
// its next output would give a sliver of a tip and a wild log.
TEST(BetaFit, ARunWithoutAFingerAtItsNearestOutputIsNotUsedThere) {
  std::vector<TipCurve> runs = synthetic_runs(0.5, 1, 0.0, 1.0, 1);
  TipCurve& late = runs[1];  // 100 kPa: no tip yet at 0.75 ms, its outputs 1e-9 s early
  for (std::size_t k = 0; k < late.t.size(); ++k) {
    if (late.t[k] <= 7.5e-4) late.tip_y[k] = 0.0;
    if (k > 0) late.t[k] -= 1e-9;
  }
  const BetaFit fit = fit_beta_early(runs);
  ASSERT_TRUE(fit.ok) << fit.reason;
  EXPECT_NEAR(fit.t_begin, 1e-3, 1e-12);  // the first output where every run has a tip
  for (double b : fit.slopes) EXPECT_NEAR(b, 0.5, 1e-6);
  EXPECT_NEAR(fit.beta, 0.5, 1e-6);
}

}  // namespace
}  // namespace af::analysis
