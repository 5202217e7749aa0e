// The coupling's averaging kernel apart from the gas grid (issue I): normalisation (also next
// to walls and on grids narrower than the kernel), symmetry (it is its own transpose), the
// composite kernel's width independent of the mesh, and the exact force balance on fine grids.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"
#include "coupling/deposit.hpp"
#include "coupling/kernel_filter.hpp"
#include "coupling/simulation.hpp"
#include "scene/scene_parser.hpp"

namespace af {
namespace {

TEST(Kernel, TapsAreTheDiscreteTentAndAtDxEqualWItIsTheIdentity) {
  EXPECT_TRUE(KernelFilter(1.0).identity());
  EXPECT_TRUE(KernelFilter(1.0 + 1e-12).identity());
  const auto t2 = KernelFilter(2.0).taps();
  ASSERT_EQ(t2.size(), 2u);
  EXPECT_EQ(t2[0], 0.5);
  EXPECT_EQ(t2[1], 0.25);
  const auto t3 = KernelFilter(3.0).taps();
  ASSERT_EQ(t3.size(), 3u);
  EXPECT_DOUBLE_EQ(t3[0], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(t3[1], 2.0 / 9.0);
  EXPECT_DOUBLE_EQ(t3[2], 1.0 / 9.0);
}

// Rows sum to one: a constant stays constant in every cell, the wall cells included, also where
// the kernel is wider than the grid (images folded more than once).
TEST(Kernel, WeightsSumToOneAlsoNextToWalls) {
  for (double q : {2.0, 3.0, 4.5, 9.0})
    for (int n : {1, 2, 3, 7, 40}) {
      Field2D f(n, n + 1, 1.0, 1.0, 0.37);
      KernelFilter(q).apply(f);
      for (double v : f.data) ASSERT_NEAR(v, 0.37, 1e-15) << "q " << q << ", n " << n;
    }
}

// Columns sum to one (the deposited volume is kept) and the matrix is symmetric:
// a . F(m) == F(a) . m for any fields, so the interpolation is the deposit's transpose.
TEST(Kernel, ConservesTheDepositAndIsItsOwnTranspose) {
  Rng rng(7);
  for (double q : {2.0, 3.0, 5.0}) {
    Field2D a(13, 9, 1.0, 1.0), m(13, 9, 1.0, 1.0);
    for (auto& v : a.data) v = rng.uniform() - 0.5;
    for (auto& v : m.data) v = rng.uniform();
    double sum_m = 0;
    for (double v : m.data) sum_m += v;
    Field2D fa = a, fm = m;
    KernelFilter k(q);
    k.apply(fa);
    k.apply(fm);
    double sum_fm = 0, a_fm = 0, fa_m = 0;
    for (std::size_t c = 0; c < a.size(); ++c)
      sum_fm += fm.data[c], a_fm += a.data[c] * fm.data[c], fa_m += fa.data[c] * m.data[c];
    EXPECT_NEAR(sum_fm, sum_m, 1e-13 * sum_m) << q;
    EXPECT_NEAR(a_fm, fa_m, 1e-14 * a.size()) << q;
  }
}

// One grain deposited far from the walls: the composite kernel (cloud-in-cell, then the
// filter) has the variance of a tent of half-width W, W^2 / 6 per axis, at dx = W, W/2, W/3:
// the averaging no longer follows the mesh.
TEST(Kernel, CompositeWidthIsTheKernelsOnEveryMesh) {
  const double w = 4.2e-4, gap = 1e-3;
  for (int q : {1, 2, 3, 4}) {
    const double dx = w / q;
    const int n = 24 * q;
    Field2D rho(n, n, dx, dx);
    Field2D ux(n, n, dx, dx), uy(n, n, dx, dx);
    Depositor dep;
    dep.set_kernel(KernelFilter(static_cast<double>(q)));
    const double x = 0.5 * n * dx + 0.37 * dx, y = 0.5 * n * dx - 0.21 * dx;
    const double vx = 0.3, vy = -0.2, vol = 1e-12;
    dep.deposit(&x, &y, &vx, &vy, &vol, 1, gap, rho, &ux, &uy);
    double m0 = 0, mx = 0, my = 0, sxx = 0, syy = 0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double m = rho(i, j), cx = (i + 0.5) * dx, cy = (j + 0.5) * dx;
        m0 += m, mx += m * cx, my += m * cy, sxx += m * (cx - x) * (cx - x);
        syy += m * (cy - y) * (cy - y);
        if (m > 0) {
          EXPECT_NEAR(ux(i, j), vx, 1e-12);
          EXPECT_NEAR(uy(i, j), vy, 1e-12);
        }
      }
    EXPECT_NEAR(m0 * dx * dx * gap, vol, 1e-12 * vol) << q;
    EXPECT_NEAR(mx / m0, x, 1e-12 * x) << q;
    EXPECT_NEAR(my / m0, y, 1e-12 * y) << q;
    // Cloud-in-cell's own variance depends on where the grain sits in its cell; averaged over a
    // cell it is dx^2 / 6. Here: t (1 - t) dx^2 + the filter's.
    const double tx = 0.37 + 0.5 - std::floor(0.37 + 0.5), ty = 0.5 - 0.21;
    const double k_var = w * w / 6.0 - dx * dx / 6.0;  // the filter's part
    EXPECT_NEAR(sxx / m0, tx * (1 - tx) * dx * dx + k_var, 1e-9 * w * w) << q;
    EXPECT_NEAR(syy / m0, ty * (1 - ty) * dx * dx + k_var, 1e-9 * w * w) << q;
  }
}

SceneDef frozen_cell(const std::string& dx) {
  return load_scene_text("", "kernel.toml",
                         {"cell.width=6e-3", "cell.length=8e-3", "grains.mode=\"frozen\"",
                          "render.enabled=false", "gas.dx=" + dx});
}

// The force balance of Coupling.FluidForcesSumToBoundaryIntegralOfPressure, on grids two and
// three times finer than the kernel: the sum of F_f over the grains is minus the pressure force
// on the gas, exactly (to rounding), because the interpolation is the deposit's transpose.
TEST(Kernel, ForcesBalanceOnFineGrids) {
  for (const char* dx : {"2.1e-4", "1.4e-4"}) {
    Simulation sim(frozen_cell(dx));
    ASSERT_FALSE(KernelFilter(sim.info().kernel_width / std::stod(dx)).identity());
    for (int k = 0; k < 300; ++k) sim.step();
    sim.compute_fluid_forces();
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i < sim.fluid_fx().size(); ++i)
      sx += sim.fluid_fx()[i], sy += sim.fluid_fy()[i];
    for (double r : sim.medium().rho_s.data) ASSERT_GT(r, sim.scene().gas.rho_s_floor);
    const Field2D& p = sim.gas()->pressure();
    const double h = sim.scene().cell.gap;
    const double p_in = sim.gas()->boundary().inlet_pressure(sim.time());
    double bx = 0, by = 0;
    for (int j = 0; j < p.ny; ++j) bx += (p(p.nx - 1, j) - p(0, j)) * p.dy;
    for (int i = 0; i < p.nx; ++i) by += (sim.scene().gas.p0 - p_in) * p.dx;
    bx *= h, by *= h;
    EXPECT_NEAR(sx, -bx, 1e-12 * std::abs(by)) << dx;
    EXPECT_NEAR(sy, -by, 1e-12 * std::abs(by)) << dx;
  }
}

// The mean solid fraction does not depend on the mesh, and the fine grids see the same
// averaged packing: its cell-to-cell fluctuation stays near the dx = W value instead of
// growing as (W / dx) as a finer cloud-in-cell alone would make it.
TEST(Kernel, FineGridsSeeTheSameAveragedPacking) {
  double mean[3], fluct[3];
  const char* dxs[3] = {"0", "2.1e-4", "1.4e-4"};
  for (int k = 0; k < 3; ++k) {
    Simulation sim(frozen_cell(dxs[k]));
    mean[k] = sim.info().rho_s_mean;
    fluct[k] = sim.info().rho_s_fluctuation_interior;
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_NEAR(mean[k], mean[0], 1e-12) << dxs[k];
    EXPECT_LT(fluct[k], 1.5 * fluct[0]) << dxs[k];
    EXPECT_GT(fluct[k], 0.5 * fluct[0]) << dxs[k];
  }
}

}  // namespace
}  // namespace af
