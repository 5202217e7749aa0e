#include "coupling/deposit.hpp"

#include <omp.h>

#include <algorithm>

#include "gas/pressure_solver.hpp"

namespace af {
namespace {

// One grid row's sums while the bins reaching it are added: volume and momentum per cell.
struct RowSums {
  std::vector<double> v, px, py;
  void reset(int nx) {
    v.assign(static_cast<std::size_t>(nx), 0.0);
    px.assign(static_cast<std::size_t>(nx), 0.0);
    py.assign(static_cast<std::size_t>(nx), 0.0);
  }
  // Grain g's part in this row at row weight wy (the weights as the stencil gives them).
  void add(const CicStencil& s, double wy, double vol, double vxg, double vyg, bool vel) {
    const double w0 = s.wx0 * wy * vol, w1 = s.wx1 * wy * vol;
    v[s.i0] += w0;
    v[s.i1] += w1;
    if (vel) {
      px[s.i0] += w0 * vxg, px[s.i1] += w1 * vxg;
      py[s.i0] += w0 * vyg, py[s.i1] += w1 * vyg;
    }
  }
};

}  // namespace

void Depositor::deposit(const double* x, const double* y, const double* vx, const double* vy,
                        const double* volume, std::size_t n, double gap, Field2D& rho_s,
                        Field2D* ux, Field2D* uy) {
  const int nx = rho_s.nx, ny = rho_s.ny;
  point_.resize(n);
  row_.resize(n);
  start_.assign(static_cast<std::size_t>(ny) + 1, 0);
  members_.resize(n);
  const double inv_cell = 1.0 / (rho_s.dx * rho_s.dy * gap);
  const bool vel = ux && uy;
  const bool smooth = !kernel_.identity();
#pragma omp parallel
  {
    // Stencils, then the grains binned by lower stencil row: each thread counts its contiguous
    // share of grains per row, one scan turns the counts into per-thread offsets (row by row,
    // threads in order), and each thread fills its share in grain order. The bins come out
    // exactly as a serial fill in grain order, for any thread count. The fill reads the row from
    // its own 4-byte array, not from the stencils.
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    const std::size_t stride = static_cast<std::size_t>(ny);
#pragma omp single
    counts_.assign(nt * stride, 0);
    std::uint32_t* c = counts_.data() + t * stride;
    {
      std::int32_t* __restrict pix = point_.ix.data();
      std::int32_t* __restrict piy = point_.iy.data();
      double* __restrict ptx = point_.tx.data();
      double* __restrict pty = point_.ty.data();
      std::uint32_t* __restrict row = row_.data();
      const Field2D& grid = rho_s;
      // Vectorised (the two divisions a grain dominate): no scatter in this loop.
#pragma omp simd
      for (std::size_t i = lo; i < hi; ++i) {
        const CicPoint p = cic_point(x[i], y[i], grid);
        pix[i] = p.ix, piy[i] = p.iy, ptx[i] = p.tx, pty[i] = p.ty;
        row[i] = static_cast<std::uint32_t>(clamp_cell(p.iy, ny));
      }
    }
    for (std::size_t i = lo; i < hi; ++i) ++c[row_[i]];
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
    for (std::size_t i = lo; i < hi; ++i) members_[c[row_[i]]++] = static_cast<std::uint32_t>(i);
#pragma omp barrier
    // This thread's rows [j_lo, j_hi): the first row whose cumulative work (grains of the bins
    // below it, and a row's own output pass) reaches t / nt of the total. Any split gives the
    // same sums; this one keeps the threads equally busy.
    auto row_at = [&](std::size_t share) {
      const double total = static_cast<double>(n) + static_cast<double>(ny) * nx / 8.0;
      const double target = total * static_cast<double>(share) / static_cast<double>(nt);
      int j = 0;
      while (j < ny && static_cast<double>(start_[j]) + static_cast<double>(j) * nx / 8.0 < target)
        ++j;
      return j;
    };
    const int j_lo = t == 0 ? 0 : row_at(t), j_hi = t + 1 == nt ? ny : row_at(t + 1);
    RowSums cur, next;  // rows j and j + 1 of the sweep
    cur.reset(nx);
    next.reset(nx);
    const CicPoints::View pts = point_.view();
    auto grain = [&](std::uint32_t m) {
      const std::uint32_t g = members_[m];
      return std::pair<std::uint32_t, CicStencil>(g, expand(pts[g], nx, ny));
    };
    // Row j_lo's part of bin j_lo - 1 (its grains' upper weights), first, as in a row's sum.
    if (j_lo > 0 && j_lo < j_hi)
      for (std::uint32_t m = start_[j_lo - 1]; m < start_[j_lo]; ++m) {
        const auto [g, s] = grain(m);
        const double wy = 0.0 + (s.j1 == j_lo ? s.wy1 : 0.0);
        if (wy != 0.0) cur.add(s, wy, volume[g], vel ? vx[g] : 0.0, vel ? vy[g] : 0.0, vel);
      }
    for (int j = j_lo; j < j_hi; ++j) {
      const bool up = j + 1 < j_hi;  // row j + 1 is this thread's
      for (std::uint32_t m = start_[j]; m < start_[j + 1]; ++m) {
        const auto [g, s] = grain(m);
        const double vol = volume[g], vxg = vel ? vx[g] : 0.0, vyg = vel ? vy[g] : 0.0;
        // The row weights exactly as a row's own sum forms them: (s.j0 == j ? wy0 : 0) +
        // (s.j1 == j ? wy1 : 0), here with s.j0 == j, and for row j + 1 with s.j0 != j + 1.
        const double w_lo = s.wy0 + (s.j1 == j ? s.wy1 : 0.0);
        if (w_lo != 0.0) cur.add(s, w_lo, vol, vxg, vyg, vel);
        if (up) {
          const double w_up = 0.0 + (s.j1 == j + 1 ? s.wy1 : 0.0);
          if (w_up != 0.0) next.add(s, w_up, vol, vxg, vyg, vel);
        }
      }
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = rho_s.index(i, j);
        rho_s.data[c] = cur.v[i] * inv_cell;
        if (vel && smooth) {  // momentum densities, divided after the kernel
          ux->data[c] = cur.px[i] * inv_cell;
          uy->data[c] = cur.py[i] * inv_cell;
        } else if (vel) {
          ux->data[c] = cur.v[i] > 0.0 ? cur.px[i] / cur.v[i] : 0.0;
          uy->data[c] = cur.v[i] > 0.0 ? cur.py[i] / cur.v[i] : 0.0;
        }
      }
      std::swap(cur, next);
      next.reset(nx);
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
