#include "coupling/kernel_filter.hpp"

#include <cmath>

#include "gas/pressure_solver.hpp"

namespace af {
namespace {

// Mirror an index into [0, n): ..., 1, 0 | 0, 1, ..., n-1 | n-1, n-2, ...
int mirror(int s, int n) {
  const int period = 2 * n;
  s %= period;
  if (s < 0) s += period;
  return s < n ? s : period - 1 - s;
}

}  // namespace

KernelFilter::KernelFilter(double q) {
  // Round q near an integer to it, so that dx = W / 2 asked as 0.21 mm against 0.42 mm gives
  // exactly the binomial [1/4, 1/2, 1/4].
  if (std::abs(q - std::round(q)) < 1e-9 * q) q = std::round(q);
  if (!(q > 1.0)) return;
  const int r = static_cast<int>(std::ceil(q)) - 1;  // taps with 1 - k / q > 0
  taps_.resize(static_cast<std::size_t>(r) + 1);
  double sum = 0.0;
  for (int k = 0; k <= r; ++k) {
    taps_[k] = 1.0 - k / q;
    sum += k == 0 ? taps_[k] : 2.0 * taps_[k];
  }
  for (double& t : taps_) t /= sum;
}

void KernelFilter::apply(std::vector<double>& cells, int nx, int ny) const {
  if (identity()) return;
  const int r = static_cast<int>(taps_.size()) - 1;
  scratch_.resize(cells.size());
  const bool par = nx * ny >= kParallelCells;
  const double* g = taps_.data();
  // One output: taps k = -r..r in order over the inputs at(i + k). Away from the walls the
  // index needs no mirror; the order of the sum is the same either way.
  auto tap_sum = [g, r](auto&& at, int i, int n) {
    double s = 0.0;
    if (i >= r && i + r < n)
      for (int k = -r; k <= r; ++k) s += g[k < 0 ? -k : k] * at(i + k);
    else
      for (int k = -r; k <= r; ++k) s += g[k < 0 ? -k : k] * at(mirror(i + k, n));
    return s;
  };
  // Along x into the scratch, then along y back into the field.
#pragma omp parallel for schedule(static) if (par)
  for (int j = 0; j < ny; ++j) {
    const double* in = cells.data() + static_cast<std::size_t>(j) * nx;
    double* out = scratch_.data() + static_cast<std::size_t>(j) * nx;
    auto at = [in](int i) { return in[i]; };
    for (int i = 0; i < nx; ++i) out[i] = tap_sum(at, i, nx);
  }
  const double* sc = scratch_.data();
#pragma omp parallel for schedule(static) if (par)
  for (int j = 0; j < ny; ++j) {
    double* out = cells.data() + static_cast<std::size_t>(j) * nx;
    for (int i = 0; i < nx; ++i) {
      auto at = [sc, i, nx](int jj) { return sc[static_cast<std::size_t>(jj) * nx + i]; };
      out[i] = tap_sum(at, j, ny);
    }
  }
}

}  // namespace af
