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
  const std::size_t nc = static_cast<std::size_t>(nx_) * ny_;
  start_.resize(nc + 1);
  cell_.resize(n);
  members_.resize(n);
  // Count, scan and fill in parallel, each thread over its contiguous share of grains with its
  // own counts per cell. A cell lists thread 0's grains first, then thread 1's, each share in
  // grain order: increasing index, exactly the serial fill's order, for any thread count.
#pragma omp parallel
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
#pragma omp single
    count_.assign(nt * nc, 0);  // implicit barrier: every thread sees the zeroed counts
    std::uint32_t* cnt = count_.data() + t * nc;
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t c = static_cast<std::uint32_t>(cell_of(x[i], y[i]));
      cell_[i] = c;
      ++cnt[c];
    }
#pragma omp barrier
    // Scan in two sweeps over contiguous ranges of cells: each thread totals its cells (all
    // threads' counts), one serial scan of nt totals, then each thread turns its cells' counts
    // into fill positions (thread t's grains of cell c start after threads 0..t-1's).
    const std::size_t c0 = nc * t / nt, c1 = nc * (t + 1) / nt;
    std::uint32_t sum = 0;
    for (std::size_t c = c0; c < c1; ++c)
      for (std::size_t s = 0; s < nt; ++s) sum += count_[s * nc + c];
#pragma omp single
    chunk_.assign(nt + 1, 0);
    chunk_[t + 1] = sum;
#pragma omp barrier
#pragma omp single
    for (std::size_t s = 0; s < nt; ++s) chunk_[s + 1] += chunk_[s];
    std::uint32_t at = chunk_[t];
    for (std::size_t c = c0; c < c1; ++c) {
      start_[c] = at;
      for (std::size_t s = 0; s < nt; ++s) {
        const std::uint32_t k = count_[s * nc + c];
        count_[s * nc + c] = at;
        at += k;
      }
    }
    if (t + 1 == nt) start_[nc] = at;
#pragma omp barrier
    for (std::size_t i = lo; i < hi; ++i) members_[cnt[cell_[i]]++] = static_cast<std::uint32_t>(i);
  }
}

void CellList::renumber_sorted(const std::uint32_t* perm) {
  const std::size_t n = cell_.size();
  scratch_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    scratch_[i] = cell_[perm[i]];
    members_[i] = static_cast<std::uint32_t>(i);
  }
  cell_.swap(scratch_);
}

int CellList::cell_of(double x, double y) const {
  // Clamped before the conversion: a grain far outside, or a NaN (the watchdog's to report),
  // lands in an edge cell instead of converting out of int's range.
  auto bin = [](double f, int n) { return f >= 0.0 ? (f < n ? static_cast<int>(f) : n - 1) : 0; };
  return bin(y * inv_h_, ny_) * nx_ + bin(x * inv_w_, nx_);
}

void NeighborList::build(const CellList& cells, const double* x, const double* y, const double* r,
                         std::size_t n, double skin) {
  offset.resize(n + 1);
  half_offset.resize(n + 1);
  offset[0] = 0, half_offset[0] = 0;
  const int cnx = cells.nx(), cny = cells.ny();
  const std::uint32_t* mem = cells.members().data();
  // The three cells of a row of the 3 x 3 stencil are consecutive cells, so their members are
  // one range: three loops instead of nine, visiting the same grains in the same order.
  auto visit = [&](std::size_t i, auto&& emit) {
    const int c = static_cast<int>(cells.cell(i));  // binned from these positions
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
      std::uint32_t above = 0;  // the half list's count, while the row is at hand
      visit(i, [&](std::uint32_t k) {
        buf.push_back(k);
        above += k > i;
      });
      offset[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
      half_offset[i + 1] = above;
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
  // half_offset holds each row's count of entries j > i, from build().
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
