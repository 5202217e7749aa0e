#include "coupling/deposit.hpp"

#include <algorithm>

namespace af {

void Depositor::deposit(const double* x, const double* y, const double* vx, const double* vy,
                        const double* volume, std::size_t n, double gap, Field2D& rho_s,
                        Field2D* ux, Field2D* uy) {
  const int nx = rho_s.nx, ny = rho_s.ny;
  const std::size_t nc = rho_s.size();
  start_.assign(nc + 1, 0);
  bin_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int bi = std::clamp(static_cast<int>(x[i] / rho_s.dx), 0, nx - 1);
    const int bj = std::clamp(static_cast<int>(y[i] / rho_s.dy), 0, ny - 1);
    bin_[i] = static_cast<std::uint32_t>(bj * nx + bi);
  }
  for (std::size_t i = 0; i < n; ++i) ++start_[bin_[i] + 1];
  for (std::size_t c = 0; c < nc; ++c) start_[c + 1] += start_[c];
  members_.resize(n);
  {
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members_[fill[bin_[i]]++] = static_cast<std::uint32_t>(i);
  }
  const double inv_cell = 1.0 / (rho_s.dx * rho_s.dy * gap);
  const bool vel = ux && uy;
#pragma omp parallel for schedule(static)
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      double v = 0.0, px = 0.0, py = 0.0;
      for (int bj = std::max(0, j - 1); bj <= std::min(ny - 1, j + 1); ++bj) {
        for (int bi = std::max(0, i - 1); bi <= std::min(nx - 1, i + 1); ++bi) {
          const std::size_t b = static_cast<std::size_t>(bj) * nx + bi;
          for (std::uint32_t m = start_[b]; m < start_[b + 1]; ++m) {
            const std::uint32_t g = members_[m];
            const CicStencil s = cic_stencil(x[g], y[g], rho_s);
            const double wx = (s.i0 == i ? s.wx0 : 0.0) + (s.i1 == i ? s.wx1 : 0.0);
            const double wy = (s.j0 == j ? s.wy0 : 0.0) + (s.j1 == j ? s.wy1 : 0.0);
            const double w = wx * wy * volume[g];
            if (w == 0.0) continue;
            v += w;
            if (vel) {
              px += w * vx[g];
              py += w * vy[g];
            }
          }
        }
      }
      const std::size_t c = rho_s.index(i, j);
      rho_s.data[c] = v * inv_cell;
      if (vel) {
        ux->data[c] = v > 0.0 ? px / v : 0.0;
        uy->data[c] = v > 0.0 ? py / v : 0.0;
      }
    }
  }
}

}  // namespace af
