#pragma once
// coupling/ joins grains/ and gas/; it may include core/, grains/, gas/ and scene/.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/field2d.hpp"
#include "coupling/kernel_filter.hpp"

namespace af {

// Bilinear cloud-in-cell weights of a point on the cell-centred gas grid. Near a wall the
// weight of the missing ghost cell folds back onto the wall cell, so the weights always sum to
// one and no solid volume is lost. Interpolation uses the same weights, which makes the grid to
// grain transfer the exact transpose of the deposit.
struct CicStencil {
  int i0, i1, j0, j1;
  double wx0, wx1, wy0, wy1;
};

// The stencil as it is kept per grain between the deposit and the interpolation of a step: the
// lower cell before clamping and the fractions (24 B instead of the stencil's 48: both passes
// stream it for every grain). expand() gives back the stencil, bit for bit.
struct CicPoint {
  std::int32_t ix, iy;
  double tx, ty;
};

// Many grains' points, as arrays (the loops that write and read them vectorise).
struct CicPoints {
  std::vector<std::int32_t> ix, iy;
  std::vector<double> tx, ty;
  void resize(std::size_t n) { ix.resize(n), iy.resize(n), tx.resize(n), ty.resize(n); }
  std::size_t size() const { return ix.size(); }
  void set(std::size_t i, const CicPoint& p) {
    ix[i] = p.ix, iy[i] = p.iy, tx[i] = p.tx, ty[i] = p.ty;
  }
  CicPoint operator[](std::size_t i) const { return {ix[i], iy[i], tx[i], ty[i]}; }
  // Read-only pointers for a hot loop.
  struct View {
    const std::int32_t* ix;
    const std::int32_t* iy;
    const double* tx;
    const double* ty;
    CicPoint operator[](std::size_t i) const { return {ix[i], iy[i], tx[i], ty[i]}; }
  };
  View view() const { return {ix.data(), iy.data(), tx.data(), ty.data()}; }
};

inline CicPoint cic_point(double x, double y, double dx, double dy, int nx, int ny) {
  double fx = x / dx - 0.5, fy = y / dy - 0.5;
  // Keep the index computation defined for any input (a NaN position is the watchdog's to
  // report, not a reason to write outside the grid).
  fx = fx > -1.0 ? (fx < nx ? fx : nx) : -1.0;
  fy = fy > -1.0 ? (fy < ny ? fy : ny) : -1.0;
  const int ix = static_cast<int>(fx + 1.0) - 1;  // floor for fx > -1
  const int iy = static_cast<int>(fy + 1.0) - 1;
  return {ix, iy, fx - ix, fy - iy};
}

inline CicPoint cic_point(double x, double y, const Field2D& grid) {
  return cic_point(x, y, grid.dx, grid.dy, grid.nx, grid.ny);
}

inline int clamp_cell(int v, int n) {
  return v < 0 ? 0 : (v >= n ? n - 1 : v);
}

inline CicStencil expand(const CicPoint& p, int nx, int ny) {
  return {clamp_cell(p.ix, nx), clamp_cell(p.ix + 1, nx),
          clamp_cell(p.iy, ny), clamp_cell(p.iy + 1, ny),
          1.0 - p.tx,           p.tx,
          1.0 - p.ty,           p.ty};
}

inline CicStencil cic_stencil(double x, double y, const Field2D& grid) {
  return expand(cic_point(x, y, grid), grid.nx, grid.ny);
}

// Deposits grain solid volume and momentum on the grid: rho_s = sum V w / (dx dy h) and
// u = sum V v w / sum V w. Gather-based and deterministic: each grain's stencil is computed once,
// grains are binned by their stencil's lower row (count, scan, fill in grain order: in parallel,
// per-thread counts scanned row by row, so the same bins as a serial fill), and each grid row
// sums, in that order, the grains of the two bins that reach it: first bin j - 1's (their upper
// weights), then bin j's (their lower weights). One thread owns a row, so no two threads write
// one cell and the sums do not depend on the thread count.
//
// That order lets one sweep over the bins read each grain once: bin j adds its lower weights to
// row j (whose bin j - 1 part is in already) and its upper weights to row j + 1, which is then
// complete after bin j + 1. A thread's rows are a contiguous range chosen by the grains its bins
// hold, not by the row count (the open fingers empty rows); it reads the bin below its first row
// for that row's upper weights.
//
// With a kernel wider than the grid (KernelFilter), the volume and the momentum are deposited,
// smoothed by the kernel, and only then divided: u = F(momentum) / F(volume).
class Depositor {
 public:
  void deposit(const double* x, const double* y, const double* vx, const double* vy,
               const double* volume, std::size_t n, double gap, Field2D& rho_s, Field2D* ux,
               Field2D* uy);
  void set_kernel(KernelFilter k) { kernel_ = std::move(k); }
  // The cloud-in-cell stencil of each grain at the last deposit's positions (the grid to grain
  // interpolation of the same step reuses them: the same weights, computed once; expand()).
  const CicPoints& stencils() const { return point_; }
  const KernelFilter& kernel() const { return kernel_; }

 private:
  KernelFilter kernel_;
  std::vector<std::uint32_t> start_, members_, counts_, row_;
  CicPoints point_;
};

}  // namespace af
