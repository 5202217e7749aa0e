#include "analysis/finger_analysis.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace af::analysis {

TipRegion inlet_region(const Field2D& f, double threshold, TipEdge edge) {
  TipRegion r;
  if (f.nx <= 0 || f.ny <= 0 || f.data.size() != f.size()) return r;
  // `x < threshold` is false for NaN, so undefined cells never join the region.
  auto open = [&](std::size_t c) { return f.data[c] < threshold; };

  std::vector<std::uint8_t> seen(f.size(), 0);
  std::vector<std::size_t> stack;
  for (int i = 0; i < f.nx; ++i) {
    std::size_t c = f.index(i, 0);
    if (open(c)) {
      seen[c] = 1;
      stack.push_back(c);
    }
  }
  // An explicit stack: a recursive fill would overflow the call stack on a 1000 x 1000 field.
  while (!stack.empty()) {
    std::size_t c = stack.back();
    stack.pop_back();
    ++r.cells;
    int i = static_cast<int>(c % f.nx);
    int j = static_cast<int>(c / f.nx);
    r.j_max = std::max(r.j_max, j);
    auto visit = [&](int ii, int jj) {
      if (ii < 0 || ii >= f.nx || jj < 0 || jj >= f.ny) return;
      std::size_t n = f.index(ii, jj);
      if (!seen[n] && open(n)) {
        seen[n] = 1;
        stack.push_back(n);
      }
    };
    visit(i - 1, j);
    visit(i + 1, j);
    visit(i, j - 1);
    visit(i, j + 1);
  }
  if (r.j_max < 0) return r;

  const int j = r.j_max;
  if (edge == TipEdge::cell_edge || j == f.ny - 1) {
    r.tip_y = (j + 1) * f.dy;
    r.in = std::move(seen);
    return r;
  }
  // Every region cell of row j has its upper neighbour at or above the threshold (else the fill
  // would have taken it), so the crossing lies in (0, 1] of the way between the two centres.
  double best = 0.0;
  for (int i = 0; i < f.nx; ++i) {
    std::size_t c = f.index(i, j);
    if (!seen[c]) continue;
    double r0 = f.data[c];
    double r1 = f.data[f.index(i, j + 1)];
    double frac = 1.0;
    // A NaN neighbour gives no slope to interpolate on: take the full cell.
    if (std::isfinite(r1) && r1 > r0) frac = std::clamp((threshold - r0) / (r1 - r0), 0.0, 1.0);
    best = std::max(best, frac);
  }
  r.tip_y = (j + 0.5 + best) * f.dy;
  r.in = std::move(seen);
  return r;
}

FingerRows finger_rows(const TipRegion& region, int nx, double dx, int j_begin, int j_end) {
  FingerRows out;
  if (region.in.empty() || nx <= 0) return out;
  const int ny = static_cast<int>(region.in.size() / static_cast<std::size_t>(nx));
  j_begin = std::max(j_begin, 0), j_end = std::min(j_end, ny);
  long runs = 0, cells = 0;
  for (int j = j_begin; j < j_end; ++j) {
    const std::uint8_t* row = region.in.data() + static_cast<std::size_t>(j) * nx;
    long row_runs = 0;
    for (int i = 0; i < nx; ++i) {
      if (!row[i]) continue;
      ++cells;
      if (i == 0 || !row[i - 1]) ++row_runs;
    }
    if (row_runs > 0) ++out.rows, runs += row_runs;
  }
  if (out.rows == 0) return out;
  out.count = static_cast<double>(runs) / out.rows;
  out.width = static_cast<double>(cells) * dx / static_cast<double>(runs);
  return out;
}

FingerRows finger_rows_outer_half(const TipRegion& region, const Field2D& field) {
  if (region.j_max < 0) return {};
  const double y0 = 0.5 * region.tip_y, y1 = 0.9 * region.tip_y;
  const int j0 = static_cast<int>(std::floor(y0 / field.dy));
  const int j1 = std::max(j0 + 1, static_cast<int>(std::ceil(y1 / field.dy)));
  return finger_rows(region, field.nx, field.dx, j0, j1);
}

double tip_position(const Field2D& solid_fraction, double threshold, TipEdge edge) {
  return inlet_region(solid_fraction, threshold, edge).tip_y;
}

namespace {
// FFTW's planner is not thread-safe (only fftw_execute is); two run loops in one process may
// make spectra at the same time.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

struct FingerSpectrum::Impl {
  int nx = 0;
  double* in = nullptr;
  fftw_complex* out = nullptr;
  fftw_plan plan = nullptr;
  std::vector<double> power;  // summed over rows, index m = 0 .. nx/2

  // Here rather than in ~FingerSpectrum so that a constructor that throws half-way frees too.
  ~Impl() {
    std::lock_guard lock(planner_mutex());
    if (plan) fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
  }
};

FingerSpectrum::FingerSpectrum(int nx) : impl_(std::make_unique<Impl>()) {
  if (nx < 2)
    throw std::invalid_argument("FingerSpectrum: nx must be at least 2, got " + std::to_string(nx));
  impl_->nx = nx;
  impl_->power.assign(nx / 2 + 1, 0.0);
  std::lock_guard lock(planner_mutex());
  impl_->in = fftw_alloc_real(nx);
  impl_->out = fftw_alloc_complex(nx / 2 + 1);
  if (!impl_->in || !impl_->out) throw std::bad_alloc();
  impl_->plan = fftw_plan_dft_r2c_1d(nx, impl_->in, impl_->out, FFTW_ESTIMATE);
  if (!impl_->plan) throw std::runtime_error("FingerSpectrum: FFTW could not make a plan");
}

FingerSpectrum::~FingerSpectrum() = default;

int FingerSpectrum::nx() const {
  return impl_->nx;
}

double FingerSpectrum::k_mean(const Field2D& density, int j_begin, int j_end) {
  return stats(density, j_begin, j_end).k_mean;
}

FingerSpectrum::Stats FingerSpectrum::stats(const Field2D& density, int j_begin, int j_end) {
  Impl& s = *impl_;
  if (density.nx != s.nx)
    throw std::invalid_argument(
        "FingerSpectrum::k_mean: field has nx = " + std::to_string(density.nx) +
        ", spectrum was made for nx = " + std::to_string(s.nx));
  j_begin = std::max(j_begin, 0);
  j_end = std::min(j_end, density.ny);
  const int nx = s.nx;
  const int half = nx / 2;
  std::fill(s.power.begin(), s.power.end(), 0.0);
  int rows = 0;
  for (int j = j_begin; j < j_end; ++j) {
    const double* row = density.data.data() + density.index(0, j);
    double sum = 0.0;
    bool finite = true;
    for (int i = 0; i < nx; ++i) {
      finite = finite && std::isfinite(row[i]);
      sum += row[i];
    }
    // One undefined cell would spread NaN over the whole spectrum: leave that row out.
    if (!finite) continue;
    const double mean = sum / nx;
    for (int i = 0; i < nx; ++i) s.in[i] = row[i] - mean;
    fftw_execute(s.plan);
    for (int m = 1; m <= half; ++m) {
      double re = s.out[m][0], im = s.out[m][1];
      double p = re * re + im * im;
      // The r2c output holds m >= 0 only; bins 0 < m < nx/2 stand for both m and -m.
      if (!(nx % 2 == 0 && m == half)) p *= 2.0;
      s.power[m] += p;
    }
    ++rows;
  }
  if (rows == 0) return {};
  // The mean over rows divides both sums alike, so the sums are used directly.
  const double dk = 2.0 * std::numbers::pi / (nx * density.dx);
  double num = 0.0, den = 0.0;
  int peak = 1;
  for (int m = 1; m <= half; ++m) {
    num += m * dk * s.power[m];
    den += s.power[m];
    if (s.power[m] > s.power[peak]) peak = m;
  }
  // Rows that are constant to rounding leave power of order eps^2: call that no variation.
  double scale = 0.0;
  for (int j = j_begin; j < j_end; ++j)
    for (int i = 0; i < nx; ++i) scale = std::max(scale, std::abs(density(i, j)));
  if (!(den > 0.0) || den <= 1e-24 * scale * scale * nx * nx * rows) return {};
  return {num / den, peak * dk};
}

}  // namespace af::analysis
