// Thin cracks (issue I item 3): a straight crack 1, 2 and 4 grains wide carved from the inlet to
// the outlet of a frozen packing, its steady gas flux against the open-gap estimate
// w h^3 / (24 mu L) (P_in^2 - P_out^2) (a Hele-Shaw channel of width w: kappa = h^2 / 12 over
// the crack's cross-section w h, P^2 linear along it). What the model does is pinned: the
// averaging kernel spreads a crack narrower than itself over its width, so thin cracks carry
// far less gas than an open gap would.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coupling/simulation.hpp"
#include "scene/scene_parser.hpp"

namespace af {
namespace {

constexpr double kW = 4.2e-3, kL = 8.4e-3;  // cell (m)

SceneDef crack_scene(const std::string& dx) {
  return load_scene_text(
      "", "crack.toml",
      {"cell.width=" + std::to_string(kW), "cell.length=" + std::to_string(kL),
       "grains.mode=\"frozen\"", "render.enabled=false", "gas.solver=\"implicit\"",
       "gas.tolerance=1e-12", "gas.ramp_time=0", "gas.update_interval=1000000", "gas.dx=" + dx});
}

// Steady flux out of the outlet (Pa m^3/s) with the grains whose centres lie within w/2 of the
// cell's centre line taken out (their solid volume set to zero): w = 0 is the intact packing.
double steady_flux(const std::string& dx, double w) {
  Simulation sim(crack_scene(dx));
  Simulation::State s = sim.snapshot();
  for (std::size_t i = 0; i < s.volume.size(); ++i)
    if (std::abs(s.grains.x[i] - 0.5 * kW) < 0.5 * w) s.volume[i] = 0.0;
  sim.restore(s);
  sim.refresh_medium();
  // Backward Euler over windows of 1e6 grain steps (0.067 s, several diffusion times of the
  // packing): the field settles within a few; the flux of the last window is the steady one.
  const long window = sim.scene().gas.update_interval;
  double out0 = 0.0;
  for (int k = 0; k < 6; ++k) {
    out0 = sim.gas()->mass_out();
    for (long n = 0; n < window; ++n) sim.step();
  }
  return (sim.gas()->mass_out() - out0) / (static_cast<double>(window) * sim.dt());
}

double open_gap_flux(double w, const SceneDef& sc) {
  const double h = sc.cell.gap, mu = sc.gas.viscosity;
  const double pin = sc.gas.p0 + sc.gas.injection_pressure, pout = sc.gas.p0;
  return w * h * h * h / (24.0 * mu * kL) * (pin * pin - pout * pout);
}

// Measured (docs/convergence.md): on the default grid (dx = W = 3 d) a crack one or two grains
// wide carries about 1% of the open-gap flux, four grains 5%; on a grid three times finer at the
// same kernel 1.3%, 1.8% and 15%: a crack narrower than the kernel stays smeared over it
// whatever the mesh. The intact packing's flux is the same on both grids (0.5%).
TEST(Crack, ThinCracksCarryAFractionOfTheOpenGapFlux) {
  const SceneDef sc = crack_scene("0");
  const double d = sc.grains.diameter;
  struct Case {
    const char* dx;
    double ratio[3];  // 1, 2, 4 grains wide
  };
  const Case cases[] = {{"0", {0.01061, 0.01232, 0.04865}}, {"1.4e-4", {0.01304, 0.01788, 0.1451}}};
  double base[2];
  for (int c = 0; c < 2; ++c) {
    base[c] = steady_flux(cases[c].dx, 0.0);
    const double widths[3] = {1.0, 2.0, 4.0};
    for (int k = 0; k < 3; ++k) {
      const double w = widths[k] * d;
      const double ratio = (steady_flux(cases[c].dx, w) - base[c]) / open_gap_flux(w, sc);
      std::printf("crack %g d, gas.dx = %s: flux / open gap %.4g (packing alone %.4g Pa m^3/s)\n",
                  widths[k], cases[c].dx, ratio, base[c]);
      EXPECT_NEAR(ratio, cases[c].ratio[k], 0.15 * cases[c].ratio[k]) << widths[k] << " d";
      if (widths[k] < 3.0) {
        EXPECT_LT(ratio, 0.05);  // the known limit, see above
      }
    }
  }
  EXPECT_NEAR(base[1], base[0], 0.01 * base[0]);
  // The packing alone against Darcy with the Carman-Kozeny permeability of rho_s0: the same
  // P^2 profile over the whole cross-section W h.
  const double a = 0.5 * d * (1.0 + 0.1 * 0.1) / (1.0 + 0.1 * 0.1 / 3.0);  // <r^3>/<r^2>
  const double rho = sc.grains.rho_s0, phi = 1.0 - rho;
  const double kappa = a * a * phi * phi * phi / (45.0 * rho * rho);
  const double pin = sc.gas.p0 + sc.gas.injection_pressure, pout = sc.gas.p0;
  const double darcy =
      kW * sc.cell.gap * kappa / (2.0 * sc.gas.viscosity * kL) * (pin * pin - pout * pout);
  EXPECT_NEAR(base[0], darcy, 0.05 * darcy);
}

}  // namespace
}  // namespace af
