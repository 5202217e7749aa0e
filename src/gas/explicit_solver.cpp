#include <algorithm>
#include <cmath>
#include <vector>

#include "gas/pressure_solver.hpp"

namespace af {
namespace {

// Forward Euler on the gas content, sub-stepped below the stability limit times a safety
// factor. Face fluxes are computed once per face, then each cell sums its own four: the update
// conserves the content to round-off and gives the same bits for any thread count.
class ExplicitSolver final : public PressureField {
 public:
  ExplicitSolver(int nx, int ny, double dx, double dy, GasParams p, GasBoundary bc, double safety)
      : PressureField(nx, ny, dx, dy, p, bc),
        safety_(safety),
        fx_(static_cast<std::size_t>(nx + 1) * ny),
        fy_(static_cast<std::size_t>(nx) * (ny + 1)) {}

  GasStepStats advance(const MediumFields& medium, double t, double dt) override {
    take_medium(medium.rho_s);
    const double limit = safety_ * explicit_limit(medium);
    // A NaN limit (a state gone bad: the watchdog reports it at the next output) takes one
    // sub-step instead of converting NaN to int.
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
    // x faces: face i sits left of cell i; faces 0 and nx are the sealed sides.
#pragma omp parallel for schedule(static) if (nx_ * ny_ >= kParallelCells)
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
    // y faces: face j sits below row j; face 0 is the inlet, face ny the outlet.
#pragma omp parallel for schedule(static) if (nx_ * ny_ >= kParallelCells)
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
#pragma omp parallel for schedule(static) if (nx_ * ny_ >= kParallelCells)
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

}  // namespace

std::unique_ptr<PressureField> make_explicit_solver(int nx, int ny, double dx, double dy,
                                                    GasParams params, GasBoundary bc,
                                                    double safety) {
  return std::make_unique<ExplicitSolver>(nx, ny, dx, dy, params, bc, safety);
}

}  // namespace af
