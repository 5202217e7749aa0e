#include "coupling/deposit.hpp"

#include <omp.h>

#include <algorithm>

#include "gas/pressure_solver.hpp"

namespace af {

void Depositor::deposit(const double* x, const double* y, const double* vx, const double* vy,
                        const double* volume, std::size_t n, double gap, Field2D& rho_s,
                        Field2D* ux, Field2D* uy) {
  const int nx = rho_s.nx, ny = rho_s.ny;
  stencil_.resize(n);
  start_.assign(static_cast<std::size_t>(ny) + 1, 0);
  members_.resize(n);
  // Stencils, then the grains binned by lower stencil row: each thread counts its contiguous
  // share of grains per row, one scan turns the counts into per-thread offsets (row by row,
  // threads in order), and each thread fills its share in grain order. The bins come out
  // exactly as a serial fill in grain order, for any thread count.
#pragma omp parallel
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    const std::size_t stride = static_cast<std::size_t>(ny);
#pragma omp single
    counts_.assign(nt * stride, 0);
    std::uint32_t* c = counts_.data() + t * stride;
    for (std::size_t i = lo; i < hi; ++i) {
      stencil_[i] = cic_stencil(x[i], y[i], rho_s);
      ++c[stencil_[i].j0];
    }
#pragma omp barrier
#pragma omp single
    {
      std::uint32_t acc = 0;
      for (int j = 0; j < ny; ++j) {
        start_[j] = acc;
        for (std::size_t u = 0; u < nt; ++u) {
          const std::uint32_t k = counts_[u * stride + j];
          counts_[u * stride + j] = acc;
          acc += k;
        }
      }
      start_[ny] = acc;
    }
    for (std::size_t i = lo; i < hi; ++i)
      members_[c[stencil_[i].j0]++] = static_cast<std::uint32_t>(i);
  }
  const double inv_cell = 1.0 / (rho_s.dx * rho_s.dy * gap);
  const bool vel = ux && uy;
  const bool smooth = !kernel_.identity();
#pragma omp parallel
  {
    std::vector<double> v(nx), px(nx), py(nx);
#pragma omp for schedule(static)
    for (int j = 0; j < ny; ++j) {
      std::fill(v.begin(), v.end(), 0.0);
      std::fill(px.begin(), px.end(), 0.0);
      std::fill(py.begin(), py.end(), 0.0);
      for (int bj = std::max(0, j - 1); bj <= j; ++bj) {
        for (std::uint32_t m = start_[bj]; m < start_[bj + 1]; ++m) {
          const std::uint32_t g = members_[m];
          const CicStencil& s = stencil_[g];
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
      }
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = rho_s.index(i, j);
        rho_s.data[c] = v[i] * inv_cell;
        if (vel && smooth) {  // momentum densities, divided after the kernel
          ux->data[c] = px[i] * inv_cell;
          uy->data[c] = py[i] * inv_cell;
        } else if (vel) {
          ux->data[c] = v[i] > 0.0 ? px[i] / v[i] : 0.0;
          uy->data[c] = v[i] > 0.0 ? py[i] / v[i] : 0.0;
        }
      }
    }
  }
  if (!smooth) return;
  kernel_.apply(rho_s);
  if (!vel) return;
  kernel_.apply(*ux);
  kernel_.apply(*uy);
  const std::size_t cells = rho_s.data.size();
#pragma omp parallel for schedule(static) if (cells >= kParallelCells)
  for (std::size_t c = 0; c < cells; ++c) {
    const double r = rho_s.data[c];
    ux->data[c] = r > 0.0 ? ux->data[c] / r : 0.0;
    uy->data[c] = r > 0.0 ? uy->data[c] / r : 0.0;
  }
}

}  // namespace af
