#include "grains/cell_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace af {

void CellList::build(const double* x, const double* y, std::size_t n, double width, double length,
                     double min_cell) {
  nx_ = std::max(1, static_cast<int>(std::floor(width / min_cell)));
  ny_ = std::max(1, static_cast<int>(std::floor(length / min_cell)));
  inv_w_ = nx_ / width;
  inv_h_ = ny_ / length;
  const int nc = nx_ * ny_;
  start_.assign(static_cast<std::size_t>(nc) + 1, 0);
  cell_.resize(n);
  // Count.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) cell_[i] = static_cast<std::uint32_t>(cell_of(x[i], y[i]));
  for (std::size_t i = 0; i < n; ++i) ++start_[cell_[i] + 1];
  // Scan.
  for (int c = 0; c < nc; ++c) start_[c + 1] += start_[c];
  // Fill, serially in grain order: members of a cell come out sorted by index.
  members_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members_[fill[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

int CellList::cell_of(double x, double y) const {
  // Clamped before the conversion: a grain far outside, or a NaN (the watchdog's to report),
  // lands in an edge cell instead of converting out of int's range.
  auto bin = [](double f, int n) { return f >= 0.0 ? (f < n ? static_cast<int>(f) : n - 1) : 0; };
  return bin(y * inv_h_, ny_) * nx_ + bin(x * inv_w_, nx_);
}

void NeighborList::build(const CellList& cells, const double* x, const double* y, const double* r,
                         std::size_t n, double skin) {
  offset.assign(n + 1, 0);
  const int cnx = cells.nx(), cny = cells.ny();
  const std::uint32_t* mem = cells.members().data();
  // The three cells of a row of the 3 x 3 stencil are consecutive cells, so their members are
  // one range: three loops instead of nine, visiting the same grains in the same order.
  auto visit = [&](std::size_t i, auto&& emit) {
    const int c = cells.cell_of(x[i], y[i]);
    const int ci = c % cnx, cj = c / cnx;
    const int i0 = ci > 0 ? ci - 1 : 0, i1 = ci + 1 < cnx ? ci + 1 : cnx - 1;
    const double xi = x[i], yi = y[i], ri = r[i];
    for (int j = cj > 0 ? cj - 1 : 0; j <= cj + 1 && j < cny; ++j) {
      const std::uint32_t m1 = cells.start(j * cnx + i1 + 1);
      for (std::uint32_t m = cells.start(j * cnx + i0); m < m1; ++m) {
        const std::uint32_t k = mem[m];
        const double dx = xi - x[k], dy = yi - y[k];
        const double cut = ri + r[k] + skin;  // in this order: the same for (i, k) and (k, i)
        if (dx * dx + dy * dy < cut * cut && k != i) emit(k);
      }
    }
  };
  // One pass: each thread lists its contiguous share of grains into its own buffer, the counts
  // become offsets by one scan, and each buffer is copied to its place. The same list as a
  // count pass and a fill pass over the grains in order, for any thread count.
#pragma omp parallel
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
#pragma omp single
    if (buffers_.size() < nt) buffers_.resize(nt);
    std::vector<std::uint32_t>& buf = buffers_[t];
    buf.clear();
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t before = buf.size();
      visit(i, [&](std::uint32_t k) { buf.push_back(k); });
      offset[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
      index.resize(offset[n]);
    }
    std::copy(buf.begin(), buf.end(), index.begin() + offset[lo]);
  }
}

void NeighborList::build_pairs() {
  const std::size_t n = offset.empty() ? 0 : offset.size() - 1;
  half_offset.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    for (std::uint32_t q = offset[i]; q < offset[i + 1]; ++q) c += index[q] > i;
    half_offset[i + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) half_offset[i + 1] += half_offset[i];
  const std::size_t np = half_offset[n];
  pair_i.resize(np), pair_j.resize(np), pair_damping.resize(np), slot.resize(index.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t p = half_offset[i];
    for (std::uint32_t q = offset[i]; q < offset[i + 1]; ++q)
      if (index[q] > i) {
        pair_i[p] = static_cast<std::uint32_t>(i), pair_j[p] = index[q];
        slot[q] = p++;
      }
  }
  // Entries (i, j < i): the pair sits in j's half row.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t q = offset[i]; q < offset[i + 1]; ++q) {
      const std::uint32_t j = index[q];
      if (j > i) continue;
      std::uint32_t p = half_offset[j];
      while (p < half_offset[j + 1] && pair_j[p] != i) ++p;
      if (p == half_offset[j + 1]) std::abort();  // cannot happen: the cut-off test is symmetric
      slot[q] = p;
    }
}

}  // namespace af
