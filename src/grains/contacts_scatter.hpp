#pragma once
// grains/ may include core/ only.
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "grains/cell_list.hpp"
#include "grains/contact_law.hpp"
#include "grains/contact_sums.hpp"
#include "grains/contacts.hpp"
#include "grains/grain_store.hpp"
#include "grains/walls.hpp"

namespace af {

// Scratch of compute_contact_forces_scatter, kept between evaluations.
struct ScatterScratch {
  // Per grain, the pair forces summed so far this evaluation (fx, fy, elastic); all zero
  // between evaluations (the finishing pass clears what it reads).
  std::vector<double> ax, ay, ae;
  // Per thread, one block's worth: its pairs' touch mask, the touching pairs' indices and their
  // forces (fx, fy, elastic), each the k-th touching pair's at k.
  struct Block {
    std::vector<std::uint8_t> mask;
    std::vector<std::uint32_t> touching;
    std::vector<double> px, py, pe;
  };
  std::vector<Block> buf;
  // Blocks b and b + stride never write the same grain (0 = not known: after a list build).
  std::uint32_t stride = 0;
};

// The pair-scatter contact loop (numerics.path = "fast"): the same forces as
// compute_contact_forces up to the order of each grain's sum, so not its bits. Each pair of the
// half list is computed once by the vectorised pair pass, every pair of a block at once (a loose
// block computes its pairs apart as zeros, which costs less than testing each from its own side),
// and added to its lower grain in a register and to its upper grain in memory: no branch per
// entry, no pair computed twice, no full list read but by the sleeping test.
//
// Determinism. Pair p = (i, j), i < j, belongs to the block of i; its upper grain j lies at most
// `stride - 1` blocks further (grains are in cell order, so a pair spans a few cell rows). Blocks
// go in `stride` colours, b mod stride, one colour after the other: two blocks of one colour write
// disjoint grains, so they may run on any thread in any order, and every grain receives its
// blocks' parts in colour order, each block's in pair order. The sums are therefore the same for
// any thread count and schedule. `sleep` as in compute_contact_forces: a kept grain's stored
// force is what this loop would compute again (same inputs, same order).
// 1 for each pair of [p0, p1) that touches, at p - p0: vectorised (gathers), no branch.
[[gnu::noinline]] inline void touch_mask(std::uint32_t p0, std::uint32_t p1,
                                         const std::uint32_t* __restrict pi,
                                         const std::uint32_t* __restrict pj,
                                         const double* __restrict x, const double* __restrict y,
                                         const double* __restrict r, std::uint8_t* __restrict out) {
  const std::uint32_t* __restrict qi = pi + p0;
  const std::uint32_t* __restrict qj = pj + p0;
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(p1) - static_cast<std::ptrdiff_t>(p0);
#pragma omp simd
  for (std::ptrdiff_t k = 0; k < m; ++k) {
    const int i = static_cast<int>(qi[k]), j = static_cast<int>(qj[k]);
    const double dx = x[i] - x[j], dy = y[i] - y[j], rs = r[i] + r[j];
    out[k] = dx * dx + dy * dy < rs * rs;
  }
}

// pair_force of the listed pairs cand[0..m), the k-th written at k (contacts.hpp's pair_pass
// over an index list).
template <class Law>
[[gnu::noinline]] void pair_pass_listed(const std::uint32_t* __restrict cand, std::uint32_t m,
                                        const std::uint32_t* __restrict pi,
                                        const std::uint32_t* __restrict pj,
                                        const double* __restrict x, const double* __restrict y,
                                        const double* __restrict vx, const double* __restrict vy,
                                        const double* __restrict r, const double* __restrict peta,
                                        const Law law, double* __restrict px, double* __restrict py,
                                        double* __restrict pe) {
#pragma omp simd
  for (std::uint32_t k = 0; k < m; ++k) {
    const std::uint32_t p = cand[k];
    const int i = static_cast<int>(pi[p]), j = static_cast<int>(pj[p]);
    pair_force(law, x[i], y[i], vx[i], vy[i], r[i], x[j], y[j], vx[j], vy[j], r[j], peta[p], px[k],
               py[k], pe[k]);
  }
}

template <class Law>
void compute_contact_forces_scatter(GrainStore& g, const NeighborList& nl, ScatterScratch& s,
                                    const Walls& walls, const Law& law, double body_fx,
                                    double body_fy, SleepTest* sleep = nullptr,
                                    const std::function<void()>& side = {}) {
  constexpr std::size_t kBlock = 512;
  const std::size_t n = g.size();
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict r = g.radius.data();
  const double* __restrict m = g.mass.data();
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict fel = g.f_el.data();
  const std::uint32_t* __restrict off = nl.offset.data();
  const std::uint32_t* __restrict idx = nl.index.data();
  const std::uint32_t* __restrict hoff = nl.half_offset.data();
  const std::uint32_t* __restrict pi = nl.pair_i.data();
  const std::uint32_t* __restrict pj = nl.pair_j.data();
  const double* __restrict peta = nl.pair_damping.data();
  if (s.ax.size() != n) s.ax.assign(n, 0.0), s.ay.assign(n, 0.0), s.ae.assign(n, 0.0);
  double* __restrict ax = s.ax.data();
  double* __restrict ay = s.ay.data();
  double* __restrict ae = s.ae.data();
  if (s.stride == 0) {
    std::uint32_t reach = 0;
#pragma omp parallel for schedule(static) reduction(max : reach)
    for (std::size_t b = 0; b < nb; ++b) {
      const std::size_t b0 = b * kBlock, b1 = std::min(n, b0 + kBlock);
      std::uint32_t top = static_cast<std::uint32_t>(b0);
      for (std::uint32_t p = hoff[b0]; p < hoff[b1]; ++p) top = std::max(top, pj[p]);
      reach = std::max(reach, static_cast<std::uint32_t>(top / kBlock - b));
    }
    s.stride = reach + 1;
  }
  const std::size_t stride = s.stride;
  const int nt_max = omp_get_max_threads();
  if (s.buf.size() < static_cast<std::size_t>(nt_max)) s.buf.resize(nt_max);
  if (sleep) sleep->per_thread.assign(static_cast<std::size_t>(nt_max), 0);
  const std::uint8_t* quiet = sleep ? sleep->quiet : nullptr;
  std::uint8_t* keep = sleep ? sleep->keep : nullptr;
#pragma omp parallel
  {
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    // The sleeping test first, all threads: the blocks' skip below reads other blocks' flags.
    if (sleep) {
      long long kept = 0;
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        const unsigned all = sleep_flag(quiet, off, idx, i);
        keep[i] = static_cast<std::uint8_t>(all);
        kept += all;
      }  // implicit barrier
      sleep->per_thread[t] = kept;
    }
    // The side task (a small grid's gas, see compute_contact_forces) on the last thread, while
    // the others take the first colour's blocks (a dynamic schedule): the two overlap until that
    // colour's barrier.
    if (side && t + 1 == nt) side();
    ScatterScratch::Block& bv = s.buf[t];
    for (std::size_t c = 0; c < stride; ++c) {
      // Any schedule gives the same sums (a colour's blocks write disjoint grains): dynamic,
      // for the blocks of the fingers cost more than those at rest.
#pragma omp for schedule(dynamic, 1)
      for (std::size_t b = c; b < nb; b += stride) {
        const std::size_t b0 = b * kBlock, b1 = std::min(n, b0 + kBlock);
        const std::uint32_t p0 = hoff[b0], p1 = hoff[b1];
        if (p1 == p0) continue;
        if (keep) {  // a block whose pairs join kept grains only adds nothing anyone reads
          unsigned all = 1;
          for (std::size_t i = b0; i < b1; ++i) all &= keep[i];
          if (all)
            for (std::uint32_t p = p0; p < p1; ++p) all &= keep[pj[p]];
          if (all) continue;
        }
        const std::size_t np = p1 - p0;
        if (bv.mask.size() < np) {
          bv.mask.resize(np), bv.touching.resize(np);
          bv.px.resize(np), bv.py.resize(np), bv.pe.resize(np);
        }
        double* __restrict px = bv.px.data();
        double* __restrict py = bv.py.data();
        double* __restrict pe = bv.pe.data();
        std::uint32_t* __restrict cand = bv.touching.data();
        std::uint8_t* __restrict mask = bv.mask.data();
        touch_mask(p0, p1, pi, pj, x, y, r, mask);
        std::uint32_t mt = 0;
        for (std::uint32_t k = 0; k < np; ++k) {
          cand[mt] = p0 + k;
          mt += mask[k];
        }
        pair_pass_listed(cand, mt, pi, pj, x, y, vx, vy, r, peta, law, px, py, pe);
        for (std::uint32_t k = 0; k < mt; ++k) {
          const std::uint32_t p = cand[k], i = pi[p], j = pj[p];
          ax[i] += px[k], ay[i] += py[k], ae[i] += pe[k];
          ax[j] -= px[k], ay[j] -= py[k], ae[j] += pe[k];
        }
      }  // implicit barrier: the next colour reads what this one wrote
    }
    // Walls and body force, then each grain's own force; the sums cleared for the next call.
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!(keep && keep[i])) {
        double sx = ax[i], sy = ay[i], se = ae[i];
        add_walls(walls, law, x[i], y[i], vx[i], vy[i], r[i], m[i], sx, sy, se);
        fx[i] = sx + body_fx;
        fy[i] = sy + body_fy;
        fel[i] = se;
      }
      ax[i] = 0.0, ay[i] = 0.0, ae[i] = 0.0;
    }
  }
  if (sleep) {
    sleep->skipped = 0;
    for (long long k : sleep->per_thread) sleep->skipped += k;
  }
}

}  // namespace af
