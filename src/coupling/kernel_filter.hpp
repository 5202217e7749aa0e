#pragma once
// coupling/ joins grains/ and gas/; it may include core/, grains/, gas/ and scene/.
#include <vector>

#include "core/field2d.hpp"

namespace af {

// The averaging kernel of the grain-gas coupling, apart from the gas grid (issue I). Grains are
// deposited on the grid by cloud-in-cell (a tent of half-width dx) and the result is smoothed
// by a discrete tent of half-width W: taps g_k proportional to max(0, 1 - |k| dx / W), summed to
// one, applied along x and then y. As the grid is refined at fixed W the composite kernel tends
// to a fixed one, so the physics stops depending on the mesh; its variance is W^2 / 6 at
// dx = W, W / 2 and W / 3 alike (exactly that of a tent of half-width W), and at dx = W the
// filter is the identity: the deposit is today's cloud-in-cell.
//
// At the walls the field is mirrored (cell -1 is cell 0, as the deposit folds its missing ghost
// weight onto the wall cell). With a symmetric tap list and mirrored images the filter is a
// symmetric matrix whose rows and columns sum to one: it conserves the deposited volume, keeps
// a constant field constant, and is its own transpose, so filtering grad P / rho_s with it
// before the cloud-in-cell interpolation keeps the interpolation the exact transpose of the
// deposit and the total force on the grains equal to minus that on the gas.
class KernelFilter {
 public:
  KernelFilter() = default;  // the identity
  // `cells_per_width` = W / dx of the grid as asked for (gas.kernel_width / gas.dx); the grid's
  // fitted spacing scales the kernel with it, as it scales the cloud-in-cell tent.
  explicit KernelFilter(double cells_per_width);

  bool identity() const { return taps_.size() <= 1; }
  // g_0, g_1, ..., g_r (g_{-k} = g_k).
  const std::vector<double>& taps() const { return taps_; }
  // Smooths f in place. Each output cell sums its taps in a fixed order, one row (then one
  // column) per loop iteration: the same bits for any thread count.
  void apply(Field2D& f) const { apply(f.data, f.nx, f.ny); }
  void apply(std::vector<double>& cells, int nx, int ny) const;

 private:
  std::vector<double> taps_;
  mutable std::vector<double> scratch_;
};

}  // namespace af
