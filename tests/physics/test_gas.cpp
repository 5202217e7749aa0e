// The pressure field against known answers (docs/model.md section 7).
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/simulation.hpp"
#include "gas/permeability.hpp"
#include "gas/pressure_solver.hpp"
#include "scene/scene_def.hpp"

namespace af {
namespace {

constexpr double kA = 70e-6, kCap = 1e-6 / 12.0, kH = 1e-3;

MediumFields uniform_medium(int nx, int ny, double dx, double rho_s) {
  MediumFields m;
  m.rho_s = Field2D(nx, ny, dx, dx, rho_s);
  m.ux = Field2D(nx, ny, dx, dx);
  m.uy = Field2D(nx, ny, dx, dx);
  return m;
}

std::unique_ptr<PressureField> solver(const std::string& kind, int nx, int ny, double dx, double mu,
                                      double p_i, bool linear, double theta = 1.0) {
  GasParams gp{mu, kA, kCap, kH, linear};
  GasBoundary bc{1e5, p_i, 0.0, true, true};
  auto s = kind == "implicit" ? make_implicit_solver(nx, ny, dx, dx, gp, bc, theta, 1e-12)
                              : make_explicit_solver(nx, ny, dx, dx, gp, bc, 0.8);
  s->set_medium(uniform_medium(nx, ny, dx, 0.42).rho_s);
  return s;
}

// P^2 linear in y: exact for this face average (D_f (P_a - P_b) = kappa/(2 mu) (P_a^2 - P_b^2)).
TEST(Gas, FrozenUniformPackingRelaxesToSteadySquareRootProfile) {
  const int nx = 8, ny = 48;
  const double dx = 4.2e-4, L = ny * dx, p0 = 1e5, pi = 2e5;
  for (std::string kind : {"explicit", "implicit"}) {
    auto s = solver(kind, nx, ny, dx, 18e-3, pi, false);
    const MediumFields m = uniform_medium(nx, ny, dx, 0.42);
    const double D = carman_kozeny(0.42, kA, kCap) * (p0 + pi) / (0.58 * 18e-3);
    const double t_end = 3.0 * L * L / D;
    const int n = kind == "implicit" ? 200 : 40;
    for (int k = 0; k < n; ++k) s->advance(m, k * t_end / n, t_end / n);
    double worst = 0;
    for (int j = 0; j < ny; ++j) {
      const double y = (j + 0.5) * dx;
      const double exact =
          std::sqrt((p0 + pi) * (p0 + pi) - ((p0 + pi) * (p0 + pi) - p0 * p0) * y / L);
      for (int i = 0; i < nx; ++i)
        worst = std::max(worst, std::abs(s->pressure()(i, j) - exact) / exact);
    }
    EXPECT_LT(worst, 1e-3) << kind;
    std::printf("steady profile (%s): max relative error %.2e\n", kind.c_str(), worst);
  }
}

// Linear diffusion from a small step at the inlet against the Fourier series of the finite cell.
double diffusion_error(int ny) {
  const double L = 0.01, dx = L / ny, p0 = 1e5, dp = 1e3, mu = 18e-3;
  auto s = solver("explicit", 2, ny, dx, mu, dp, true);
  const MediumFields m = uniform_medium(2, ny, dx, 0.42);
  const double D0 = carman_kozeny(0.42, kA, kCap) * p0 / (0.58 * mu);
  const double t = 0.05 * L * L / D0;
  // Fixed small steps, well under the limit, so that the time error is negligible.
  const int n = 4000;
  for (int k = 0; k < n; ++k) s->advance(m, k * t / n, t / n);
  double err = 0;
  for (int j = 0; j < ny; ++j) {
    const double y = (j + 0.5) * dx;
    double u = 1.0 - y / L;
    for (int q = 1; q < 2000; ++q)
      u -= 2.0 / (q * M_PI) * std::sin(q * M_PI * y / L) *
           std::exp(-D0 * q * q * M_PI * M_PI * t / (L * L));
    err += std::pow((s->pressure()(0, j) - p0) / dp - u, 2);
  }
  return std::sqrt(err / ny);
}

TEST(Gas, LinearDiffusionMatchesFourierSeriesSecondOrder) {
  const double e1 = diffusion_error(20), e2 = diffusion_error(40), e3 = diffusion_error(80);
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  std::printf("diffusion: rms error %.3e %.3e %.3e on 20/40/80 cells, order %.2f %.2f\n", e1, e2,
              e3, o1, o2);
  EXPECT_LT(e3, 2e-3);
  EXPECT_GT(o1, 1.7);
  EXPECT_GT(o2, 1.7);
}

TEST(Gas, ExplicitAndImplicitAgreeOnSharedCase) {
  const int nx = 6, ny = 40;
  const double dx = 2.5e-4, mu = 18e-3;
  auto ex = solver("explicit", nx, ny, dx, mu, 2e5, false);
  auto im = solver("implicit", nx, ny, dx, mu, 2e5, false, 0.5);
  const MediumFields m = uniform_medium(nx, ny, dx, 0.42);
  const double limit = ex->explicit_limit(m);
  const double dt = 20 * limit;
  for (int k = 0; k < 200; ++k) {
    ex->advance(m, k * dt, dt);
    im->advance(m, k * dt, dt);
  }
  double worst = 0;
  for (std::size_t c = 0; c < ex->pressure().size(); ++c)
    worst = std::max(worst, std::abs(ex->pressure().data[c] - im->pressure().data[c]) / 2e5);
  std::printf("explicit vs implicit (theta 0.5, dt = 20 explicit limits): max |dP|/P_I = %.2e\n",
              worst);
  EXPECT_LT(worst, 2e-3);
}

TEST(Gas, ImplicitBackwardEulerBoundedAtAirViscosityWith100xStep) {
  const int nx = 10, ny = 40;
  const double dx = 4.2e-4, mu = 1.8e-5, p0 = 1e5, pi = 3e5;
  auto s = solver("implicit", nx, ny, dx, mu, pi, false, 1.0);
  MediumFields m = uniform_medium(nx, ny, dx, 0.42);
  // A fracture: an open channel (rho_s = 0, kappa at the h^2/12 cap) from the inlet.
  for (int j = 0; j < ny / 2; ++j) m.rho_s(nx / 2, j) = 0.0;
  auto ex = solver("explicit", nx, ny, dx, mu, pi, false);
  ex->set_medium(m.rho_s);
  const double dt = 100.0 * ex->explicit_limit(m);
  s->set_medium(m.rho_s);
  for (int k = 0; k < 50; ++k) {
    s->advance(m, k * dt, dt);
    for (double p : s->pressure().data) {
      ASSERT_GE(p, p0 * (1 - 1e-9));
      ASSERT_LE(p, (p0 + pi) * (1 + 1e-9));
    }
  }
}

SceneDef closed_box(const std::string& solver_kind) {
  SceneDef sc;
  sc.cell.width = sc.cell.length = 4e-3;
  sc.gas.inlet_open = sc.gas.outlet_open = false;
  sc.gas.solver = solver_kind;
  sc.gas.tolerance = 1e-12;
  sc.plates.friction = false;
  sc.grains.initial_speed = 0.5;
  sc.render.enabled = false;
  return sc;
}

TEST(Gas, ClosedBoxWithMovingGrainsKeepsGasMass) {
  for (std::string kind : {"explicit", "implicit"}) {
    Simulation sim(closed_box(kind));
    const double m0 = sim.gas()->gas_mass();
    double worst = 0;
    for (int k = 0; k < 400; ++k) {
      sim.step();
      worst = std::max(worst, std::abs(sim.gas()->gas_mass() - m0) / m0);
    }
    std::printf("closed box (%s): max relative gas-mass change %.2e\n", kind.c_str(), worst);
    EXPECT_LT(worst, kind == "explicit" ? 1e-13 : 1e-9) << kind;
    // The grains did move and compress the gas locally.
    double pmax = 0;
    for (double p : sim.gas()->pressure().data) pmax = std::max(pmax, p);
    EXPECT_GT(pmax, 1e5 * (1 + 1e-6));
  }
}

TEST(Coupling, FluidForcesSumToBoundaryIntegralOfPressure) {
  SceneDef sc;
  sc.cell.width = 6e-3, sc.cell.length = 8e-3;
  sc.grains.mode = "frozen";
  sc.render.enabled = false;
  Simulation sim(sc);
  for (int k = 0; k < 300; ++k) sim.step();  // a non-trivial field
  sim.compute_fluid_forces();
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < sim.fluid_fx().size(); ++i)
    sx += sim.fluid_fx()[i], sy += sim.fluid_fy()[i];
  // Minus the pressure-gradient force on the whole cell: h times the boundary integral of P n,
  // with the wall values the gradient uses (inlet and outlet Dirichlet, sealed sides the cell's).
  for (double r : sim.medium().rho_s.data) ASSERT_GT(r, sc.gas.rho_s_floor);
  const Field2D& p = sim.gas()->pressure();
  const double h = sc.cell.gap, p_in = sim.gas()->boundary().inlet_pressure(sim.time());
  double bx = 0, by = 0;
  for (int j = 0; j < p.ny; ++j) bx += (p(p.nx - 1, j) - p(0, j)) * p.dy;
  for (int i = 0; i < p.nx; ++i) by += (sc.gas.p0 - p_in) * p.dx;
  bx *= h, by *= h;
  EXPECT_NEAR(sx, -bx, 1e-12 * std::abs(by));
  EXPECT_NEAR(sy, -by, 1e-12 * std::abs(by));
  EXPECT_GT(std::abs(sy), 0.0);
}

}  // namespace
}  // namespace af

namespace af {
namespace {

// With moving grains (advection of the gas content, changing porosity) the two solvers must
// still agree: the implicit theta = 1 step at the grain step against the sub-stepped explicit
// one. (A missing 1/h on the implicit advective flux once made them differ by half of P_I.)
TEST(Gas, ExplicitAndImplicitAgreeWithMovingGrains) {
  Field2D p[2];
  for (int k = 0; k < 2; ++k) {
    SceneDef sc;
    sc.cell.width = sc.cell.length = 6e-3;
    sc.gas.solver = k ? "implicit" : "explicit";
    sc.gas.tolerance = 1e-12;
    sc.render.enabled = false;
    Simulation sim(sc);
    for (int s = 0; s < 3000; ++s) sim.step();
    p[k] = sim.gas()->pressure();
  }
  double num = 0, den = 0;
  for (std::size_t c = 0; c < p[0].size(); ++c) {
    num += std::pow(p[1].data[c] - p[0].data[c], 2);
    den += std::pow(p[0].data[c] - 1e5, 2);
  }
  const double err = std::sqrt(num / den);
  std::printf("explicit vs implicit, moving grains: relative L2 of P - P0: %.3e\n", err);
  EXPECT_LT(err, 0.05);
}

}  // namespace
}  // namespace af
