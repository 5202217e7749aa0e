#include "grains/cell_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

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
  const std::uint32_t* __restrict mem = cells.members().data();
  const std::uint32_t* __restrict start = cells.starts();
  const double* __restrict px = x;
  const double* __restrict py = y;
  const double* __restrict pr = r;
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
    std::size_t used = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      // The three cells of a row of the 3 x 3 stencil are consecutive cells, so their members
      // are one range: three ranges instead of nine cells, the same grains in the same order.
      const int c = static_cast<int>(cells.cell(i));  // binned from these positions
      const int ci = c % cnx, cj = c / cnx;
      const int i0 = ci > 0 ? ci - 1 : 0, i1 = ci + 1 < cnx ? ci + 1 : cnx - 1;
      const int j0 = cj > 0 ? cj - 1 : 0, j1 = cj + 1 < cny ? cj + 1 : cny - 1;
      std::uint32_t m0[3], m1[3], candidates = 0;
      for (int j = j0; j <= j1; ++j) {
        m0[j - j0] = start[j * cnx + i0], m1[j - j0] = start[j * cnx + i1 + 1];
        candidates += m1[j - j0] - m0[j - j0];
      }
      if (used + candidates > buf.size()) buf.resize(2 * (used + candidates) + 1024);
      // Every candidate is written and the count advances only for a neighbour: no branch on
      // the distance (about half the candidates are apart, in no predictable order).
      std::uint32_t* __restrict out = buf.data() + used;
      std::uint32_t found = 0, above = 0;  // above: the half list's count, while the row is here
      const double xi = px[i], yi = py[i], ri = pr[i];
      for (int row = 0; row <= j1 - j0; ++row)
        for (std::uint32_t m = m0[row]; m < m1[row]; ++m) {
          const std::uint32_t k = mem[m];
          const double dx = xi - px[k], dy = yi - py[k];
          const double cut = ri + pr[k] + skin;  // in this order: the same for (i, k) and (k, i)
          const bool near = (dx * dx + dy * dy < cut * cut) & (k != i);
          out[found] = k;
          found += near;
          above += near & (k > i);
        }
      offset[i + 1] = found;
      half_offset[i + 1] = above;
      used += found;
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
      index.resize(offset[n]);
    }
    std::copy(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(used),
              index.begin() + offset[lo]);
  }
}

void NeighborList::build_pairs() {
  const std::size_t n = offset.empty() ? 0 : offset.size() - 1;
  // half_offset holds each row's count of entries j > i, from build().
  for (std::size_t i = 0; i < n; ++i) half_offset[i + 1] += half_offset[i];
  const std::size_t np = half_offset[n];
  // Spare pair slots past the end, one per thread, take the writes of entries j < i (below).
  const std::size_t nt = static_cast<std::size_t>(omp_get_max_threads());
  pair_i.resize(np + nt), pair_j.resize(np + nt), pair_damping.resize(np),
      slot.resize(index.size());
  const std::uint32_t* __restrict idx = index.data();
  const std::uint32_t* __restrict off = offset.data();
  const std::uint32_t* __restrict hoff = half_offset.data();
  std::uint32_t* __restrict pi = pair_i.data();
  std::uint32_t* __restrict pj = pair_j.data();
  std::uint32_t* __restrict sl = slot.data();
#pragma omp parallel
  {
    const std::uint32_t spare = static_cast<std::uint32_t>(np) + omp_get_thread_num();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      // Entries j > i take the row's pairs in order. Every entry is written and only those
      // advance p: no branch on the order of i and j, which is unpredictable.
      std::uint32_t p = hoff[i];
      for (std::uint32_t q = off[i]; q < off[i + 1]; ++q) {
        const std::uint32_t j = idx[q];
        const std::uint32_t up = j > i;
        const std::uint32_t w = (p & (0u - up)) | (spare & (up - 1u));  // a select GCC keeps as one
        pi[w] = static_cast<std::uint32_t>(i), pj[w] = j;
        sl[q] = w;
        p += up;
      }
    }
  }
  // Each pair (i, j > i) is entry (j, i) of row j: found there, it gets its slot too. Every
  // entry (j, i < j) is some pair's, so each is written once, after the loop above wrote the
  // spare into it.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = hoff[i]; k < hoff[i + 1]; ++k) {
      std::uint32_t q = off[pj[k]];
      while (idx[q] != i) ++q;  // found: the cut-off test is symmetric
      sl[q] = k;
    }
  }
  pair_i.resize(np), pair_j.resize(np);
}

}  // namespace af
