// The gas in the radial cell (issue P, item 2): the solvers read the domain's face table, a
// staircase circle on the Cartesian grid (a cell is the domain's when its centre is). Checked
// against the two answers the radial cell has: the gas content changes only by what crosses
// the hole and the rim (to round-off, explicit and implicit, in a cell whose rim is closed and
// one whose rim is open, over a non-uniform medium), and the steady compressible profile through
// a uniform packing, P^2 linear in ln r between the hole (P0 + P_I) and the open rim (P0), at
// two grid spacings: the error and its order are printed and bounded (measured: 2.8% of P_I at
// dx = R/20, 1.3% at R/40, order 1.1: the staircase's first order).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <utility>

#include "coupling/simulation.hpp"
#include "coupling/watchdog.hpp"
#include "domain/domain.hpp"
#include "gas/pressure_solver.hpp"
#include "scene/scene_parser.hpp"

namespace af {
namespace {

constexpr double kR = 0.01, kHole = 0.0015;

GasParams params() {
  GasParams g;
  g.viscosity = 1.8e-5;
  g.grain_a = 70e-6;
  g.kappa_cap = 1e-6 / 12.0;
  g.gap = 1e-3;
  return g;
}

GasBoundary boundary() {
  GasBoundary b;
  b.p0 = 1e5;
  b.p_injection = 1e5;
  b.ramp_time = 0.0;
  return b;
}

MediumFields medium(int n, double rho_s, unsigned seed) {
  const double h = 2.0 * kR / n;
  MediumFields m{Field2D(n, n, h, h, rho_s), Field2D(n, n, h, h), Field2D(n, n, h, h)};
  if (seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.3, 0.6), v(-0.05, 0.05);
    for (double& r : m.rho_s.data) r = u(rng);
    for (double& x : m.ux.data) x = v(rng);
    for (double& y : m.uy.data) y = v(rng);
  }
  return m;
}

std::unique_ptr<PressureField> solver(bool implicit, int n, bool rim_open,
                                      bool at_distance = false) {
  Domain d = radial_domain(kR, kHole, rim_open);
  d.boundary_at_distance = at_distance;
  const double h = 2.0 * kR / n;
  FaceTable t = face_table(d, n, n);
  return implicit ? make_implicit_solver(n, n, h, h, params(), boundary(), 1.0, 1e-13, t)
                  : make_explicit_solver(n, n, h, h, params(), boundary(), 0.8, t);
}

// The mass balance after 20 updates of 2e-5 s over a random medium with random grain
// velocities, relative to the gas held and passed through.
double balance_after(PressureField& gas, int n) {
  const MediumFields m = medium(n, 0.45, 7);
  gas.set_medium(m.rho_s);
  const double m0 = gas.gas_mass();
  double t = 0.0;
  for (int k = 0; k < 20; ++k, t += 2e-5) gas.advance(m, t, 2e-5);
  EXPECT_GT(gas.mass_in(), 0.05 * m0) << "no gas came in";
  // Against the gas that went through: the running sums of the boundary fluxes take one
  // rounding an update or sub-step (some 1.5e5 explicit sub-steps here), so their error grows
  // with what crossed, not with what is held.
  return std::abs(gas.gas_mass() - (m0 + gas.mass_in() - gas.mass_out())) /
         (m0 + gas.mass_in() + gas.mass_out());
}

TEST(RadialGas, TheContentChangesOnlyByWhatCrossesTheHoleAndTheRim) {
  const int n = 31;
  const double h = 2.0 * kR / n;
  for (bool implicit : {false, true}) {
    auto channel = implicit ? make_implicit_solver(n, n, h, h, params(), boundary(), 1.0, 1e-13)
                            : make_explicit_solver(n, n, h, h, params(), boundary(), 0.8);
    const double yardstick = balance_after(*channel, n);
    for (bool open : {false, true}) {
      auto gas = solver(implicit, n, open);
      const double balance = balance_after(*gas, n);
      std::printf("%s, rim %s: mass balance %.2e (the channel's on the grid: %.2e)\n",
                  implicit ? "implicit" : "explicit", open ? "open" : "closed", balance, yardstick);
      if (open) {
        EXPECT_GT(gas->mass_out(), 0.0);
      } else {
        EXPECT_EQ(gas->mass_out(), 0.0);
      }
      // Round-off (explicit) or the solver's tolerance (implicit); measured 2e-12 and 8e-12 with
      // the rim open, 9e-14 and 6e-13 closed, the channel's 2e-13 and 7e-13.
      EXPECT_LT(balance, implicit ? 3e-11 : 1e-11);
      // The cells outside the domain never change.
      const FaceTable& ft = gas->faces();
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          if (!ft.in(i, j)) {
            ASSERT_EQ(gas->pressure()(i, j), 1e5);
          }
    }
  }
}

// The steady state of the full (compressible) equation through a uniform packing: with kappa
// uniform, div(P grad P) = 0 in the annulus gives P^2 = P_h^2 + (P_R^2 - P_h^2) ln(r/r_h) /
// ln(R/r_h). The staircase places the hole's and the rim's boundary faces up to half a cell off
// the circles: an error of first order in the spacing, measured here at two spacings.
double steady_error(int n, bool at_distance = false) {
  auto gas = solver(true, n, true, at_distance);
  const MediumFields m = medium(n, 0.5, 0);
  gas->set_medium(m.rho_s);
  // Diffusion time over R: phi mu R^2 / (kappa P0) ~ 1e-3 s; steps of 10 s are steady, and
  // the lagged coefficient converges in a few.
  for (int k = 0; k < 30; ++k) gas->advance(m, 10.0 * k, 10.0);
  const double h = 2.0 * kR / n, ph = 2e5, pr = 1e5;
  double worst = 0.0;
  const FaceTable& ft = gas->faces();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (!ft.in(i, j)) continue;
      const double r = std::hypot((i + 0.5) * h - kR, (j + 0.5) * h - kR);
      const double want =
          std::sqrt(ph * ph + (pr * pr - ph * ph) * std::log(r / kHole) / std::log(kR / kHole));
      worst = std::max(worst, std::abs(gas->pressure()(i, j) - want) / (ph - pr));
    }
  return worst;
}

TEST(RadialGas, TheSteadyProfileIsPSquaredLinearInLogR) {
  const double coarse = steady_error(40), fine = steady_error(80);
  const double order = std::log2(coarse / fine);
  std::printf(
      "steady radial profile, max |P - P_exact| / P_I: %.4f at R/20, %.4f at R/40 "
      "(order %.2f)\n",
      coarse, fine, order);
  EXPECT_LT(fine, coarse);
  EXPECT_LT(fine, 0.05);
  EXPECT_GT(order, 0.5);
}

// The alternative to the staircase (cell.curved_boundary = "distance"): the hole's and the
// rim's values at the circles' own distance along each open face. The same steady profile at
// the same two spacings, against the staircase's (measured: 0.42 % and 0.71 % of P_I against
// 2.84 % and 1.31 %; at R/10, R/30, R/60 and R/80 too it is 1.8 to 6.7 times lower, and
// neither converges smoothly in this norm, the error following how the circles cut the grid:
// docs/model.md section 9); and the content still changes only by what crosses the hole and the
// rim, explicit and implicit.
TEST(RadialGas, TheBoundaryAtTheCirclesDistance) {
  const double coarse = steady_error(40, true), fine = steady_error(80, true);
  const double stair_coarse = steady_error(40), stair_fine = steady_error(80);
  std::printf(
      "steady radial profile, max |P - P_exact| / P_I: at the circles' distance %.4f at R/20, "
      "%.4f at R/40; the staircase %.4f and %.4f\n",
      coarse, fine, stair_coarse, stair_fine);
  EXPECT_LT(coarse, 0.5 * stair_coarse);
  EXPECT_LT(fine, 0.75 * stair_fine);
  EXPECT_LT(std::max(coarse, fine), 0.01);
  for (bool implicit : {false, true}) {
    auto gas = solver(implicit, 40, true, true);
    EXPECT_LT(balance_after(*gas, 40), implicit ? 1e-10 : 1e-11)
        << (implicit ? "implicit" : "explicit");
  }
}

// The grains of a radial cell under the gas stay in the annulus: no grain leaks through the rim
// or into the hole while the injection opens a cavity (a scene a third of the quick one's size,
// 0.6 ms at P_I = 2e5 Pa, the hole's grains pushed outward hardest), and the wall overlaps stay
// those of contacts (under 5% of a diameter).
TEST(RadialGas, TheGrainsStayInTheAnnulusUnderPressure) {
  const SceneDef def = load_scene(std::nullopt, {"cell.shape=\"radial\"", "cell.radius=0.0035",
                                                 "cell.hole_radius=6e-4", "run.end_time=6e-4"});
  EXPECT_EQ(def.cell.width, 0.007);
  Simulation sim(def);
  const double c = def.cell.radius, d = def.grains.diameter;
  auto worst = [&] {
    const GrainStore& g = sim.grains().store();
    double w = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double r = std::hypot(g.x[i] - c, g.y[i] - c);
      w = std::max(
          {w, g.radius[i] - (def.cell.radius - r), g.radius[i] - (r - def.cell.hole_radius)});
    }
    return w / d;
  };
  EXPECT_LT(worst(), 0.01);
  const long steps = std::lround(def.run.end_time / sim.dt());
  std::vector<double> x0_by_id(sim.grains().store().size()), y0_by_id(x0_by_id.size());
  for (std::size_t i = 0; i < x0_by_id.size(); ++i) {
    x0_by_id[sim.grains().store().id[i]] = sim.grains().store().x[i];
    y0_by_id[sim.grains().store().id[i]] = sim.grains().store().y[i];
  }
  for (long k = 0; k < steps; ++k) {
    sim.step();
    if (k % 500 == 0) {
      ASSERT_LT(worst(), 0.05) << "step " << k;
    }
  }
  EXPECT_LT(worst(), 0.05);
  // The cavity: grains near the hole pushed out by several diameters (grain order is the
  // store's, kept by the cell-list sort only between rebuilds: the largest move is taken over
  // the grains' ids).
  const GrainStore& g = sim.grains().store();
  double moved = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::size_t k = g.id[i];
    moved = std::max(moved, std::hypot(g.x[i] - x0_by_id[k], g.y[i] - y0_by_id[k]));
  }
  EXPECT_GT(moved, 3.0 * d) << "the gas moved no grain";
  EXPECT_GT(sim.gas()->mass_in(), 0.0);
}

// The watchdog's cell is the domain: a grain moved into the hole, or beyond the rim but inside
// the box, has left the radial cell, and the report says where it is against the annulus.
// The packing's report is over the domain's cells: the box's corners outside the rim (about a
// fifth of the box) would pull the mean solid fraction down to 0.79 rho_s0 and report a 50 %
// "fluctuation" of a uniform packing.
TEST(RadialGas, ThePackingsSolidFractionIsReportedOverTheDisk) {
  const SceneDef def = load_scene(std::nullopt, {"cell.shape=\"radial\"", "cell.radius=0.008",
                                                 "cell.hole_radius=1e-3", "run.end_time=1e-4"});
  Simulation sim(def);
  const SimulationInfo& info = sim.info();
  EXPECT_NEAR(info.rho_s_mean, def.grains.rho_s0, 0.05 * def.grains.rho_s0);
  EXPECT_LT(info.rho_s_fluctuation, 0.2);
  EXPECT_LT(info.rho_s_fluctuation_interior, 0.12);
}

TEST(RadialGas, TheWatchdogSeesAGrainLeaveTheAnnulus) {
  const SceneDef def = load_scene(std::nullopt, {"cell.shape=\"radial\"", "cell.radius=0.003",
                                                 "cell.hole_radius=6e-4", "gas.mode=\"off\""});
  Simulation sim(def);
  const Watchdog dog(sim);
  EXPECT_TRUE(dog.inspect(sim).ok()) << dog.inspect(sim).problem;
  GrainStore& g = sim.grains().store();
  const double x = g.x[0], y = g.y[0];
  for (auto [px, py] : {std::pair{0.003 + 2e-4, 0.003}, std::pair{1e-4, 1e-4}}) {
    g.x[0] = px, g.y[0] = py;
    const HealthReport h = dog.inspect(sim);
    EXPECT_FALSE(h.ok());
    EXPECT_NE(h.problem.find("left the cell"), std::string::npos) << h.problem;
    EXPECT_NE(h.problem.find("annulus is 0.0006 to 0.003 m"), std::string::npos) << h.problem;
  }
  g.x[0] = x, g.y[0] = y;
  EXPECT_TRUE(dog.inspect(sim).ok());
}

}  // namespace
}  // namespace af
