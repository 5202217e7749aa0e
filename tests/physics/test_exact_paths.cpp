// The speed work of issue H changes how the coupled step computes, never what: each new path
// against the plain one it replaced, bitwise. The references below are the replaced code, kept
// here verbatim as oracles (the stencil, the deposit row by row over the grain bins, the fluid
// force from freshly computed stencils, the explicit gas sub-step as three sweeps).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "coupling/deposit.hpp"
#include "coupling/simulation.hpp"
#include "gas/permeability.hpp"
#include "gas/pressure_solver.hpp"
#include "scene/scene_def.hpp"

namespace af {
namespace {

// The stencil as the deposit computed it before it kept the compact CicPoint.
CicStencil reference_stencil(double x, double y, const Field2D& grid) {
  double fx = x / grid.dx - 0.5, fy = y / grid.dy - 0.5;
  fx = fx > -1.0 ? (fx < grid.nx ? fx : grid.nx) : -1.0;
  fy = fy > -1.0 ? (fy < grid.ny ? fy : grid.ny) : -1.0;
  const int ix = static_cast<int>(fx + 1.0) - 1;
  const int iy = static_cast<int>(fy + 1.0) - 1;
  const double tx = fx - ix, ty = fy - iy;
  auto clampi = [](int v, int n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); };
  return {clampi(ix, grid.nx),
          clampi(ix + 1, grid.nx),
          clampi(iy, grid.ny),
          clampi(iy + 1, grid.ny),
          1.0 - tx,
          tx,
          1.0 - ty,
          ty};
}

// The deposit before the one-sweep gather: grains binned by lower row in grain order, and each
// row summing bin j - 1, then bin j, each grain's row weight formed for that row (serial here).
void reference_deposit(const double* x, const double* y, const double* vx, const double* vy,
                       const double* volume, std::size_t n, double gap, const KernelFilter& kernel,
                       Field2D& rho_s, Field2D* ux, Field2D* uy) {
  const int nx = rho_s.nx, ny = rho_s.ny;
  std::vector<CicStencil> st(n);
  for (std::size_t i = 0; i < n; ++i) st[i] = reference_stencil(x[i], y[i], rho_s);
  std::vector<std::vector<std::size_t>> bins(static_cast<std::size_t>(ny));
  for (std::size_t i = 0; i < n; ++i) bins[st[i].j0].push_back(i);
  const double inv_cell = 1.0 / (rho_s.dx * rho_s.dy * gap);
  const bool vel = ux && uy;
  const bool smooth = !kernel.identity();
  std::vector<double> v(nx), px(nx), py(nx);
  for (int j = 0; j < ny; ++j) {
    std::fill(v.begin(), v.end(), 0.0);
    std::fill(px.begin(), px.end(), 0.0);
    std::fill(py.begin(), py.end(), 0.0);
    for (int bj = std::max(0, j - 1); bj <= j; ++bj)
      for (std::size_t g : bins[bj]) {
        const CicStencil& s = st[g];
        const double wy = (s.j0 == j ? s.wy0 : 0.0) + (s.j1 == j ? s.wy1 : 0.0);
        if (wy == 0.0) continue;
        const double w0 = s.wx0 * wy * volume[g], w1 = s.wx1 * wy * volume[g];
        v[s.i0] += w0;
        v[s.i1] += w1;
        if (vel) {
          px[s.i0] += w0 * vx[g], px[s.i1] += w1 * vx[g];
          py[s.i0] += w0 * vy[g], py[s.i1] += w1 * vy[g];
        }
      }
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = rho_s.index(i, j);
      rho_s.data[c] = v[i] * inv_cell;
      if (vel && smooth) {
        ux->data[c] = px[i] * inv_cell;
        uy->data[c] = py[i] * inv_cell;
      } else if (vel) {
        ux->data[c] = v[i] > 0.0 ? px[i] / v[i] : 0.0;
        uy->data[c] = v[i] > 0.0 ? py[i] / v[i] : 0.0;
      }
    }
  }
  if (!smooth) return;
  kernel.apply(rho_s);
  if (!vel) return;
  kernel.apply(*ux);
  kernel.apply(*uy);
  for (std::size_t c = 0; c < rho_s.data.size(); ++c) {
    const double r = rho_s.data[c];
    ux->data[c] = r > 0.0 ? ux->data[c] / r : 0.0;
    uy->data[c] = r > 0.0 ? uy->data[c] / r : 0.0;
  }
}

std::uint64_t bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Grains crowded into a few rows (a band of rows left empty, as the open fingers leave them,
// so that a split by grain count differs from one by row count), plus the awkward ones: on and
// beyond every wall, exactly on cell centres (a zero weight), and one at NaN.
struct Cloud {
  std::vector<double> x, y, vx, vy, vol;
};
Cloud uneven_cloud(const Field2D& grid, std::size_t n) {
  const double w = grid.nx * grid.dx, l = grid.ny * grid.dy;
  Rng rng(20261215);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = rng.uniform();
    c.x.push_back(w * rng.uniform());
    // A fifth in the first quarter of the rows, none in the second, the rest beyond.
    c.y.push_back(u < 0.2 ? 0.25 * l * rng.uniform() : l * (0.5 + 0.5 * rng.uniform()));
  }
  const double odd[][2] = {{0.0, 0.0},
                           {w, l},
                           {-0.3 * grid.dx, 0.5 * l},
                           {w + 0.3 * grid.dx, 0.5 * l},
                           {0.5 * w, -0.2 * grid.dy},
                           {0.5 * w, l + 0.2 * grid.dy},
                           {0.25 * grid.dx, 0.25 * grid.dy},
                           {w - 0.25 * grid.dx, l - 0.25 * grid.dy},
                           {2.5 * grid.dx, 3.5 * grid.dy},
                           {7.5 * grid.dx, 0.75 * l},
                           {std::numeric_limits<double>::quiet_NaN(), 0.5 * l}};
  for (const auto& p : odd) c.x.push_back(p[0]), c.y.push_back(p[1]);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    c.vx.push_back(rng.uniform() - 0.5);
    c.vy.push_back(rng.uniform() - 0.3);
    c.vol.push_back(1e-12 * (0.5 + rng.uniform()));
  }
  return c;
}

// The cloud in the order a run keeps its grains: by cell-list row (0.7 of a grid row, so the
// two kinds of row do not line up), then x. Consecutive grains then share their cells, move one
// cell on, or jump back to the row's start: each way the deposit holds its cells (RowSums).
Cloud in_cell_order(const Cloud& c, double row) {
  std::vector<std::size_t> order(c.x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::size_t i) {
    return std::isnan(c.x[i]) ? std::pair{1e300, 0.0} : std::pair{std::floor(c.y[i] / row), c.x[i]};
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  Cloud s;
  for (std::size_t i : order) {
    s.x.push_back(c.x[i]), s.y.push_back(c.y[i]), s.vx.push_back(c.vx[i]);
    s.vy.push_back(c.vy[i]), s.vol.push_back(c.vol[i]);
  }
  return s;
}

TEST(ExactPaths, OneSweepDepositEqualsRowByRowDepositBitwise) {
  for (int q : {1, 3})  // cloud-in-cell alone, and a kernel three cells wide
    for (bool sorted : {false, true}) {
      const KernelFilter kernel(static_cast<double>(q));
      const Field2D grid(37, 41, 1.1e-4, 0.9e-4);
      const Cloud c = sorted ? in_cell_order(uneven_cloud(grid, 6000), 0.7 * grid.dy)
                             : uneven_cloud(grid, 6000);
      const std::size_t n = c.x.size();
      for (bool vel : {true, false}) {
        Field2D rr = grid, rux = grid, ruy = grid;
        reference_deposit(c.x.data(), c.y.data(), c.vx.data(), c.vy.data(), c.vol.data(), n, 1e-3,
                          kernel, rr, vel ? &rux : nullptr, vel ? &ruy : nullptr);
        double total = 0.0;
        for (double v : rr.data) total += v;
        ASSERT_GT(total, 0.0);
        for (int threads : {1, 2, 3, 4}) {
          omp_set_num_threads(threads);
          Depositor dep;
          dep.set_kernel(kernel);
          Field2D r = grid, ux = grid, uy = grid;
          dep.deposit(c.x.data(), c.y.data(), c.vx.data(), c.vy.data(), c.vol.data(), n, 1e-3, r,
                      vel ? &ux : nullptr, vel ? &uy : nullptr);
          EXPECT_TRUE(same_bits(r.data, rr.data)) << "rho_s, q " << q << ", threads " << threads;
          if (vel) {
            EXPECT_TRUE(same_bits(ux.data, rux.data)) << "ux, q " << q << ", threads " << threads;
            EXPECT_TRUE(same_bits(uy.data, ruy.data)) << "uy, q " << q << ", threads " << threads;
          }
          // The kept compact stencils give back the stencils bit for bit.
          ASSERT_EQ(dep.stencils().size(), n);
          for (std::size_t i = 0; i < n; ++i) {
            const CicStencil a = expand(dep.stencils()[i], grid.nx, grid.ny);
            const CicStencil b = reference_stencil(c.x[i], c.y[i], grid);
            ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "grain " << i;
          }
        }
      }
    }
  omp_set_num_threads(2);
}

// The fluid force of a step, from the deposit's kept compact stencils right after a gas update,
// else from fresh ones, against the plain formula: -V times the cloud-in-cell interpolation, at
// the positions before the drift, of the smoothed grad P / rho_s of the current gradient and
// medium. Gas every step and every third step.
TEST(ExactPaths, FluidForceFromKeptStencilsEqualsThePlainFormulaBitwise) {
  for (int every : {1, 3}) {
    SceneDef sc;
    sc.cell.width = 6e-3, sc.cell.length = 8e-3;
    sc.gas.update_interval = every;
    sc.render.enabled = false;
    Simulation sim(sc);
    const KernelFilter kernel(sim.info().kernel_width / grid_spacing(sc));
    double worst = 0.0;
    for (int k = 0; k < 120; ++k) {
      const GrainStore before = sim.grains().store();
      std::vector<std::size_t> at(before.size());
      for (std::size_t i = 0; i < before.size(); ++i) at[before.id[i]] = i;
      sim.step();
      const Field2D& rs = sim.medium().rho_s;
      std::vector<double> ax(rs.size()), ay(rs.size());
      for (std::size_t c = 0; c < rs.size(); ++c) {
        const double inv = 1.0 / std::max(rs.data[c], sc.gas.rho_s_floor);
        ax[c] = sim.grad_px().data[c] * inv;
        ay[c] = sim.grad_py().data[c] * inv;
      }
      kernel.apply(ax, rs.nx, rs.ny);
      kernel.apply(ay, rs.nx, rs.ny);
      const GrainStore& g = sim.grains().store();
      for (std::size_t i = 0; i < g.size(); ++i) {
        const std::size_t p = at[g.id[i]];
        const CicStencil s = reference_stencil(before.x[p], before.y[p], rs);
        const double w00 = s.wx0 * s.wy0, w10 = s.wx1 * s.wy0, w01 = s.wx0 * s.wy1;
        const double w11 = s.wx1 * s.wy1;
        const std::size_t a = rs.index(s.i0, s.j0), b = rs.index(s.i1, s.j0);
        const std::size_t c = rs.index(s.i0, s.j1), d = rs.index(s.i1, s.j1);
        const double gx = w00 * ax[a] + w10 * ax[b] + w01 * ax[c] + w11 * ax[d];
        const double gy = w00 * ay[a] + w10 * ay[b] + w01 * ay[c] + w11 * ay[d];
        const double vol = sim.solid_volume()[i];
        ASSERT_EQ(bits(sim.fluid_fx()[i]), bits(-vol * gx)) << "step " << k << " grain " << g.id[i];
        ASSERT_EQ(bits(sim.fluid_fy()[i]), bits(-vol * gy)) << "step " << k << " grain " << g.id[i];
        worst = std::max(worst, std::abs(sim.fluid_fy()[i]));
      }
    }
    EXPECT_GT(worst, 0.0);  // the gas pushes: the comparison is not of zeros
  }
}

// The explicit gas solver as it was before its sub-step became one pass over the rows with
// cached face kappa: three sweeps (x faces, y faces, update), face_d's division every sub-step.
class ThreeSweepSolver final : public PressureField {
 public:
  ThreeSweepSolver(int nx, int ny, double dx, double dy, GasParams p, GasBoundary bc, double safety)
      : PressureField(nx, ny, dx, dy, p, bc),
        safety_(safety),
        fx_(static_cast<std::size_t>(nx + 1) * ny),
        fy_(static_cast<std::size_t>(nx) * (ny + 1)) {}
  GasStepStats advance(const MediumFields& medium, double t, double dt) override {
    take_medium(medium.rho_s);
    const double limit = safety_ * explicit_limit(medium);
    const double k = std::ceil(dt / limit);
    const int n = !(k >= 1.0) ? 1 : (k < 1e9 ? static_cast<int>(k) : 1000000000);
    const double h = dt / n;
    for (int s = 0; s < n; ++s) substep(medium, t + s * h, h);
    return {n, 0, 0.0};
  }

 private:
  void substep(const MediumFields& m, double t, double h) {
    const int nx = nx_, ny = ny_;
    const double p_in = bc_.inlet_pressure(t), p_out = bc_.p0;
    const double* p = p_.data.data();
    const double* phi = phi_.data.data();
    for (int j = 0; j < ny; ++j) {
      double* f = fx_.data() + static_cast<std::size_t>(j) * (nx + 1);
      f[0] = 0.0;
      f[nx] = 0.0;
      for (int i = 1; i < nx; ++i) {
        const std::size_t a = p_.index(i - 1, j), b = a + 1;
        const double u = 0.5 * (m.ux.data[a] + m.ux.data[b]);
        const double adv = u * (u > 0.0 ? phi[a] * p[a] : phi[b] * p[b]);
        f[i] = face_d(a, b) * (p[a] - p[b]) / dx_ + adv;
      }
    }
    for (int j = 0; j <= ny; ++j) {
      double* f = fy_.data() + static_cast<std::size_t>(j) * nx;
      for (int i = 0; i < nx; ++i) {
        if (j == 0) {
          const std::size_t b = p_.index(i, 0);
          f[i] = bc_.inlet_open ? boundary_d(b, p_in) * (p_in - p[b]) / (0.5 * dy_) : 0.0;
        } else if (j == ny) {
          const std::size_t a = p_.index(i, ny - 1);
          f[i] = bc_.outlet_open ? boundary_d(a, p_out) * (p[a] - p_out) / (0.5 * dy_) : 0.0;
        } else {
          const std::size_t a = p_.index(i, j - 1), b = p_.index(i, j);
          const double u = 0.5 * (m.uy.data[a] + m.uy.data[b]);
          const double adv = u * (u > 0.0 ? phi[a] * p[a] : phi[b] * p[b]);
          f[i] = face_d(a, b) * (p[a] - p[b]) / dy_ + adv;
        }
      }
    }
    double* pw = p_.data.data();
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = p_.index(i, j);
        const double* fxr = fx_.data() + static_cast<std::size_t>(j) * (nx + 1);
        const double dq =
            (fxr[i] - fxr[i + 1]) / dx_ + (fy_[static_cast<std::size_t>(j) * nx + i] -
                                           fy_[static_cast<std::size_t>(j + 1) * nx + i]) /
                                              dy_;
        pw[c] = (phi[c] * pw[c] + h * dq) / phi[c];
      }
    }
    double in = 0.0, out = 0.0;
    for (int i = 0; i < nx; ++i) {
      in += fy_[i];
      out += fy_[static_cast<std::size_t>(ny) * nx + i];
    }
    mass_in_ += in * dx_ * par_.gap * h;
    mass_out_ += out * dx_ * par_.gap * h;
  }
  double safety_;
  std::vector<double> fx_, fy_;
};

// Grids above and below kParallelCells (the one-pass sub-step runs threaded only above), odd
// sizes, a heterogeneous medium that moves, nonlinear and linearised gas, a sealed outlet: the
// pressure and the inlet and outlet totals after several updates, bitwise, at 1 to 4 threads.
TEST(ExactPaths, OnePassExplicitGasSubstepEqualsThreeSweepsBitwise) {
  struct Case {
    int nx, ny;
    bool linear, outlet_open, threaded;
  };
  for (const Case cs : {Case{263, 251, false, true, true}, Case{37, 29, false, true, false},
                        Case{150, 120, true, false, false}}) {
    ASSERT_EQ(cs.nx * cs.ny >= kParallelCells, cs.threaded);
    const double dx = 4.2e-4;
    GasParams gp;
    gp.linear = cs.linear;
    GasBoundary bc;
    bc.p_injection = 2e5;
    bc.ramp_time = 2e-5;
    bc.outlet_open = cs.outlet_open;
    Rng rng(99);
    MediumFields m{Field2D(cs.nx, cs.ny, dx, dx), Field2D(cs.nx, cs.ny, dx, dx),
                   Field2D(cs.nx, cs.ny, dx, dx)};
    auto stir = [&] {
      for (std::size_t c = 0; c < m.rho_s.size(); ++c) {
        m.rho_s.data[c] = 0.05 + 0.55 * rng.uniform();
        m.ux.data[c] = 0.4 * (rng.uniform() - 0.5);
        m.uy.data[c] = 0.4 * (rng.uniform() - 0.5);
      }
    };
    stir();
    ThreeSweepSolver ref(cs.nx, cs.ny, dx, dx, gp, bc, 0.5);
    ref.set_medium(m.rho_s);
    std::vector<MediumFields> media;
    for (int k = 0; k < 3; ++k) {
      media.push_back(m);
      ref.advance(m, k * 1e-5, 1e-5);
      stir();
    }
    double spread = 0.0;
    for (double v : ref.pressure().data) spread = std::max(spread, std::abs(v - bc.p0));
    EXPECT_GT(spread, 1e3);  // the gas moved: the comparison is not of a uniform field
    for (int threads : {1, 2, 4}) {
      omp_set_num_threads(threads);
      auto gas = make_explicit_solver(cs.nx, cs.ny, dx, dx, gp, bc, 0.5);
      gas->set_medium(media[0].rho_s);
      int substeps = 0;
      for (int k = 0; k < 3; ++k) substeps += gas->advance(media[k], k * 1e-5, 1e-5).substeps;
      EXPECT_GT(substeps, 4);
      for (std::size_t c = 0; c < ref.pressure().size(); ++c)
        ASSERT_EQ(bits(gas->pressure().data[c]), bits(ref.pressure().data[c]))
            << cs.nx << " x " << cs.ny << ", " << threads << " threads, cell " << c;
      EXPECT_EQ(bits(gas->mass_in()), bits(ref.mass_in()));
      EXPECT_EQ(bits(gas->mass_out()), bits(ref.mass_out()));
    }
    omp_set_num_threads(2);
  }
}

}  // namespace
}  // namespace af
