// The pressure field against known answers (docs/model.md section 7).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "coupling/simulation.hpp"
#include "gas/permeability.hpp"
#include "gas/pressure_solver.hpp"
#include "scene/scene_def.hpp"
#include "scene/scene_parser.hpp"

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

// ---- the verification scenes of configs/verify/, loaded from their files ----

SceneDef verify_scene(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_scene(
      std::filesystem::path(AEROFRAC_SOURCE_DIR) / "configs" / "verify" / (name + ".toml"), sets);
}

// The scene's gas (its grid refined `refine` times, its solver, boundaries and parameters) on a
// uniform packing at its rho_s0: the medium the known answers of docs/model.md section 7 are
// exact for. `info` is the scene's Simulation (its grid and its grains' a = <r^3>/<r^2>).
// `columns` > 0 replaces the grid's columns (the answers do not depend on x).
struct UniformCase {
  std::unique_ptr<PressureField> gas;
  MediumFields medium;
};
UniformCase uniform_case(const SceneDef& sc, const SimulationInfo& info, int refine = 1,
                         int columns = 0) {
  const int nx = columns > 0 ? columns : info.nx * refine, ny = info.ny * refine;
  const double dx = info.dx / refine, dy = info.dy / refine;
  GasParams gp{sc.gas.viscosity, info.grain_a, kappa_cap(sc), sc.cell.gap, sc.gas.mode == "linear"};
  GasBoundary bc{sc.gas.p0, sc.gas.injection_pressure, sc.gas.ramp_time, sc.gas.inlet_open,
                 sc.gas.outlet_open};
  UniformCase u;
  u.gas = sc.gas.solver == "implicit"
              ? make_implicit_solver(nx, ny, dx, dy, gp, bc, sc.gas.theta, sc.gas.tolerance)
              : make_explicit_solver(nx, ny, dx, dy, gp, bc, sc.gas.safety);
  u.medium.rho_s = Field2D(nx, ny, dx, dy, sc.grains.rho_s0);
  u.medium.ux = Field2D(nx, ny, dx, dy);
  u.medium.uy = Field2D(nx, ny, dx, dy);
  u.gas->set_medium(u.medium.rho_s);
  return u;
}

// Advances to the scene's end time in steps of its output interval (the explicit solver
// sub-steps each under its limit).
void run_to_end(const SceneDef& sc, UniformCase& u) {
  const int n = static_cast<int>(std::lround(sc.run.end_time / sc.run.output_interval));
  for (int k = 0; k < n; ++k)
    u.gas->advance(u.medium, k * sc.run.output_interval, sc.run.output_interval);
}

// steady_profile.toml: P^2 linear in y, exact for this face average
// (D_f (P_a - P_b) = kappa/(2 mu) (P_a^2 - P_b^2)) on a uniform packing, by both solvers.
TEST(VerifyScenes, SteadyProfileUniformPackingIsTheSquareRootProfile) {
  for (std::string kind : {"implicit", "explicit"}) {
    const SceneDef sc = verify_scene("steady_profile", {"gas.solver=\"" + kind + "\""});
    ASSERT_EQ(sc.grains.mode, "frozen");
    ASSERT_EQ(sc.gas.ramp_time, 0.0);
    UniformCase u = uniform_case(sc, Simulation(sc).info());
    run_to_end(sc, u);
    const Field2D& p = u.gas->pressure();
    const double pin = sc.gas.p0 + sc.gas.injection_pressure, p0 = sc.gas.p0;
    double worst = 0;
    for (int j = 0; j < p.ny; ++j) {
      const double y = (j + 0.5) * p.dy;
      const double exact = std::sqrt(pin * pin - (pin * pin - p0 * p0) * y / sc.cell.length);
      for (int i = 0; i < p.nx; ++i) worst = std::max(worst, std::abs(p(i, j) - exact) / exact);
    }
    std::printf("steady profile (%s, %d x %d): max relative error %.2e\n", kind.c_str(), p.nx, p.ny,
                worst);
    // The implicit solver stops at the scene's CG tolerance (1e-10: 1.5e-8 in P, measured).
    EXPECT_LT(worst, kind == "explicit" ? 1e-12 : 1e-7) << kind;
  }
}

// steady_profile.toml as it is, on its own frozen packing: at the steady state the gas that
// enters leaves (inflow = outflow over the last output interval), whatever the packing, and
// P^2 is linear in y up to the packing's fluctuation of the permeability.
TEST(VerifyScenes, SteadyProfileOwnPackingConservesTheFlux) {
  const SceneDef sc = verify_scene("steady_profile");
  Simulation sim(sc);
  const long steps = std::lround(sc.run.end_time / sim.dt());
  const long last = std::lround(sc.run.output_interval / sim.dt());
  for (long k = 0; k < steps - last; ++k) sim.step();
  const double in0 = sim.gas()->mass_in(), out0 = sim.gas()->mass_out();
  for (long k = 0; k < last; ++k) sim.step();
  const double in = sim.gas()->mass_in() - in0, out = sim.gas()->mass_out() - out0;
  ASSERT_GT(in, 0.0);
  EXPECT_NEAR(out / in, 1.0, 1e-6);
  const Field2D& p = sim.gas()->pressure();
  const double pin = sc.gas.p0 + sc.gas.injection_pressure, p0 = sc.gas.p0;
  double worst = 0;
  for (int j = 0; j < p.ny; ++j) {
    double p2 = 0;
    for (int i = 0; i < p.nx; ++i) p2 += p(i, j) * p(i, j) / p.nx;
    const double y = (j + 0.5) * p.dy;
    const double exact = pin * pin - (pin * pin - p0 * p0) * y / sc.cell.length;
    worst = std::max(worst, std::abs(p2 - exact) / (pin * pin - p0 * p0));
  }
  std::printf(
      "steady profile (own packing): out/in - 1 = %.2e, row-mean P^2 off linear by %.2e "
      "of its drop\n",
      out / in - 1.0, worst);
  EXPECT_LT(worst, 0.03);  // 1.3e-2 measured
}

// linear_diffusion.toml on a uniform packing: linear diffusion from the inlet step with
// D0 = kappa P0 / (phi mu), against the Fourier series of the finite cell at the scene's end
// time, second order in dx (the scene's rows refined 2 and 4 times; two columns, as the answer
// does not depend on x: 16 times less work at the finest grid. The explicit sub-step limit
// counts a cell's x neighbours, so the time error differs from the 12-column grid's: 3.8e-6
// against 3.9e-5 rms at the scene's grid, both second order).
double diffusion_error(const SceneDef& sc, const SimulationInfo& info, int refine) {
  UniformCase u = uniform_case(sc, info, refine, 2);
  run_to_end(sc, u);
  const double L = sc.cell.length, p0 = sc.gas.p0, dp = sc.gas.injection_pressure;
  const double rho = sc.grains.rho_s0;
  const double D0 =
      carman_kozeny(rho, info.grain_a, kappa_cap(sc)) * p0 / ((1.0 - rho) * sc.gas.viscosity);
  const double t = sc.run.end_time;
  const Field2D& p = u.gas->pressure();
  double err = 0;
  for (int j = 0; j < p.ny; ++j) {
    const double y = (j + 0.5) * p.dy;
    double v = 1.0 - y / L;
    for (int q = 1; q < 2000; ++q)
      v -= 2.0 / (q * M_PI) * std::sin(q * M_PI * y / L) *
           std::exp(-D0 * q * q * M_PI * M_PI * t / (L * L));
    err += std::pow((p(0, j) - p0) / dp - v, 2);
  }
  return std::sqrt(err / p.ny);
}

TEST(VerifyScenes, LinearDiffusionUniformPackingMatchesFourierSeriesSecondOrder) {
  const SceneDef sc = verify_scene("linear_diffusion");
  ASSERT_EQ(sc.gas.mode, "linear");
  ASSERT_EQ(sc.gas.ramp_time, 0.0);
  const SimulationInfo info = Simulation(sc).info();
  const double e1 = diffusion_error(sc, info, 1), e2 = diffusion_error(sc, info, 2),
               e3 = diffusion_error(sc, info, 4);
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  std::printf("diffusion: rms error %.3e %.3e %.3e on %d/%d/%d rows, order %.2f %.2f\n", e1, e2, e3,
              info.ny, 2 * info.ny, 4 * info.ny, o1, o2);
  EXPECT_LT(e3, 1e-5);  // 2.4e-6 measured
  EXPECT_GT(o1, 1.7);
  EXPECT_GT(o2, 1.7);
}

// closed_box.toml: no inlet, no outlet, moving grains: the gas mass stays what it was (to
// rounding with the explicit solver, to the CG tolerance with the implicit one), while the
// grains do compress the gas locally. The first 600 of the scene's 7,468 steps (the whole run
// would add half a minute to the suite).
TEST(VerifyScenes, ClosedBoxWithMovingGrainsKeepsGasMass) {
  for (std::string kind : {"explicit", "implicit"}) {
    const SceneDef sc =
        verify_scene("closed_box", {"gas.solver=\"" + kind + "\"", "gas.tolerance=1e-12"});
    ASSERT_FALSE(sc.gas.inlet_open || sc.gas.outlet_open);
    Simulation sim(sc);
    const double m0 = sim.gas()->gas_mass();
    double worst = 0;
    for (int k = 0; k < 600 && sim.time() < sc.run.end_time; ++k) {
      sim.step();
      worst = std::max(worst, std::abs(sim.gas()->gas_mass() - m0) / m0);
    }
    std::printf("closed box (%s, %ld steps): max relative gas-mass change %.2e\n", kind.c_str(),
                sim.steps(), worst);
    EXPECT_LT(worst, kind == "explicit" ? 1e-13 : 1e-9) << kind;
    double pmax = 0;
    for (double p : sim.gas()->pressure().data) pmax = std::max(pmax, p);
    EXPECT_GT(pmax, sc.gas.p0 * (1 + 1e-6));
  }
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
