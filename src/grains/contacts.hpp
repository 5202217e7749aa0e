#pragma once
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "grains/cell_list.hpp"
#include "grains/contact_law.hpp"
#include "grains/grain_store.hpp"
#include "grains/walls.hpp"

namespace af {

// Scratch of compute_contact_forces, kept between evaluations for its capacity and its counts.
struct PairScratch {
  // Per thread, a ring of the pair forces of its latest blocks: pair p's force on its
  // lower-index grain along the line of centres and its elastic magnitude, at p mod the ring's
  // size, in three runs (fx, fy, fe) of that size. A ring, not an array over all pairs: the sums
  // read a pair within a few blocks of where the pair pass wrote it, so a ring a few blocks long
  // stays in cache, where whole arrays (24 bytes a pair, 17 MB at 200,000 grains) went out to
  // memory and back every evaluation.
  std::vector<std::vector<double>> ring;
  // The ring's size in the share's fullest blocks, rounded up to a power of two: 4 (the sums
  // reach back about one block, a grain row of the cell). The forces do not depend on it; tests
  // set 1 to have pairs written over, and computed from their other side, often.
  std::uint32_t ring_blocks = 4;
  // Per block, at its first grain's index: 1 when the block's listed pairs touched often enough
  // at the first evaluation after the last list build for the pair pass to pay (see
  // compute_contact_forces); `recount` asks for that count (set on every list build).
  std::vector<std::uint8_t> dense;
  bool recount = true;
  std::vector<std::uint8_t> used;  // per block: 1 when this evaluation took the pair pass
  // The threads' shares (share_balanced): block weights and the n_threads + 1 bounds.
  std::vector<std::uint64_t> block_work;
  std::vector<std::size_t> bounds;
  // Per block, at its index in blocks: the wall time its sums took at the last evaluation on
  // more than one thread (ns; 0 = not measured yet), the weights of the next split.
  std::vector<std::uint32_t> block_ns;
  bool timed = false;  // this split's weights are block_ns
  // The side task's time at its last run (ns; see compute_contact_forces): the last thread's
  // share of blocks is that much smaller.
  std::uint64_t side_ns = 0;
};

// Splits grains [0, n) into nt shares of whole blocks (kBlock grains, a power of two) with about
// equal work, for compute_contact_forces. With an even split by count, the thread whose share
// holds the moving grains (the fingers, near the inlet) did most of the work while the other's
// share, far from the inlet, slept. The weight of a block is the time its sums took at the last
// evaluation (the state changes little from one step to the next); before any is measured, a
// count: a grain whose force will likely be kept (quiet, when sleeping) costs little, one that is
// summed costs its row. The count alone misjudged the late paper runs by half (thread 0 busy
// 4.6 ms a step, thread 1 3.0: loose blocks, computed from their own side with a scalar
// division a pair, cost more a row than dense ones). The forces do not depend on the shares
// (see compute_contact_forces), so any split, timed or counted, gives the same bits.
// Called by every thread of a parallel region; ends with the bounds visible to all.
inline void share_balanced(PairScratch& s, std::size_t n, std::size_t block,
                           const std::uint32_t* off, const std::uint8_t* quiet, std::size_t nt,
                           std::size_t t, bool side = false) {
  if (nt == 1) {  // one share: no weights to add up
    s.bounds.assign({0, n});
    return;
  }
  const std::size_t nb = (n + block - 1) / block;
  // Timed weights once every block has a time (a list rebuild keeps the blocks' places: the
  // grains are re-sorted into the same cell order).
#pragma omp single
  {
    s.block_work.resize(nb), s.bounds.resize(nt + 1);
    if (s.block_ns.size() != nb) s.block_ns.assign(nb, 0);
    s.timed = true;
    for (std::size_t b = 0; b < nb; ++b) {
      s.timed = s.timed && s.block_ns[b] > 0;
      s.block_work[b] = s.block_ns[b];
    }
  }  // implicit barrier
  if (!s.timed)
    for (std::size_t b = nb * t / nt; b < nb * (t + 1) / nt; ++b) {
      const std::size_t i0 = b * block, i1 = std::min(n, i0 + block);
      std::uint64_t w = 0;
      for (std::size_t i = i0; i < i1; ++i) w += quiet && quiet[i] ? 1u : 4u + off[i + 1] - off[i];
      s.block_work[b] = w;
    }
#pragma omp barrier
#pragma omp single
  {
    // The side task runs on the last thread first: it counts as work of that share.
    std::uint64_t total = side && s.timed ? s.side_ns : 0;
    for (std::uint64_t w : s.block_work) total += w;
    std::uint64_t acc = 0;
    std::size_t b = 0;
    s.bounds[0] = 0;
    for (std::size_t k = 1; k < nt; ++k) {
      const std::uint64_t goal = total * k / nt;
      while (b < nb && acc + s.block_work[b] / 2 < goal) acc += s.block_work[b++];
      s.bounds[k] = std::min(n, b * block);
    }
    s.bounds[nt] = n;
  }  // implicit barrier
}

// Sleeping, decided inside the contact loop (grain_system.cpp says why it is exact): grain i
// keeps its stored force when it and every grain of its list are quiet. Done block by block
// just before the block's sums, the list rows are read while they are in cache anyway.
struct SleepTest {
  const std::uint8_t* quiet = nullptr;  // per grain, from the last kick
  std::uint8_t* keep = nullptr;         // per grain, written: 1 = stored force kept
  long long skipped = 0;                // out: grains kept this evaluation
  std::vector<long long> per_thread;    // scratch, summed in thread order
};

// 1 when grain i and every grain of its list rows are quiet: its stored force is kept. No early
// exit: the row's loads are independent then, where a test after each one waited for it (in a
// resting region the whole row is read either way). Both numerics paths test with this.
inline unsigned sleep_flag(const std::uint8_t* quiet, const std::uint32_t* off,
                           const std::uint32_t* idx, std::size_t i) {
  unsigned all = quiet[i];
  if (all)
    for (std::uint32_t q = off[i]; q < off[i + 1]; ++q) all &= quiet[idx[q]];
  return all;
}

// The contact law's force of neighbour j on grain i (f n, with n from j to i) and its elastic
// part, zeros for a pair apart; returns whether they touch. Branch-free, so that the pair pass
// vectorises it (callers in scalar loops test the distance first; a law's formula may give NaN
// for a pair apart, which the select drops). Evaluated from j's side it gives exactly minus that
// force and the same elastic part: IEEE a - b = -(b - a), and every other operand is symmetric
// in i and j (the squares, r_i + r_j, r_i r_j, the pair's coefficient). That lets each pair be
// computed once.
template <class Law>
inline bool pair_force(const Law& law, double xi, double yi, double vxi, double vyi, double ri,
                       double xj, double yj, double vxj, double vyj, double rj, double eta,
                       double& fx, double& fy, double& fe) {
  const double dx = xi - xj, dy = yi - yj;
  const double rs = ri + rj;
  const double d2 = dx * dx + dy * dy;
  const bool touch = d2 < rs * rs;
  const double dist = std::sqrt(d2);
  const double inv = 1.0 / dist;
  const double nx = dx * inv, ny = dy * inv;
  const double vn = (vxi - vxj) * nx + (vyi - vyj) * ny;
  const double r_eff = Law::kUsesRadius ? ri * rj / rs : 0.0;
  const NormalForce f = law.force(rs - dist, vn, eta, r_eff);
  const double ax = f.total * nx, ay = f.total * ny;
  fx = touch ? ax : 0.0;
  fy = touch ? ay : 0.0;
  fe = touch ? f.elastic : 0.0;
  return touch;
}

// The pair pass over pairs [p0, p1) of the half list, pair p's force written at p - o:
// pair_force in every lane, a pair apart masked to zero (no branch: about a third of a dense
// packing's listed pairs do not touch, in no predictable order); returns the touching count if
// Count. Its own function with plain restrict pointers so that the compiler vectorises it
// (gathers with -march=native); vector square roots and divisions are correctly rounded too, so
// the result does not depend on the vector width.
template <bool Count, class Law>
[[gnu::noinline]] std::uint32_t pair_pass(std::uint32_t p0, std::uint32_t p1, std::uint32_t o,
                                          const std::uint32_t* __restrict pi,
                                          const std::uint32_t* __restrict pj,
                                          const double* __restrict x, const double* __restrict y,
                                          const double* __restrict vx, const double* __restrict vy,
                                          const double* __restrict r, const double* __restrict peta,
                                          const Law law, double* __restrict px,
                                          double* __restrict py, double* __restrict pe) {
  // Every array from the pass's first pair, indexed by one counter: the stores are then
  // contiguous vector stores. Indexed p - o in 32-bit arithmetic, which may wrap for all the
  // compiler knows, they were scatters, six for every 16 pairs.
  const std::uint32_t* __restrict qi = pi + p0;
  const std::uint32_t* __restrict qj = pj + p0;
  const double* __restrict qeta = peta + p0;
  double* __restrict qx = px + (p0 - o);
  double* __restrict qy = py + (p0 - o);
  double* __restrict qe = pe + (p0 - o);
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(p1) - static_cast<std::ptrdiff_t>(p0);
  auto pair = [&](std::ptrdiff_t k) {
    const int i = static_cast<int>(qi[k]), j = static_cast<int>(qj[k]);
    return pair_force(law, x[i], y[i], vx[i], vy[i], r[i], x[j], y[j], vx[j], vy[j], r[j], qeta[k],
                      qx[k], qy[k], qe[k]);
  };
  std::uint32_t touching = 0;
  // Counting costs the vector loop a tenth: only when asked (the first pass after a list build).
  if constexpr (Count) {
#pragma omp simd reduction(+ : touching)
    for (std::ptrdiff_t k = 0; k < m; ++k) touching += pair(k);
  } else {
#pragma omp simd
    for (std::ptrdiff_t k = 0; k < m; ++k) pair(k);
  }
  return touching;
}

// Grain i's wall contacts added to its pair sums (sx, sy and the elastic se): the end of both
// contact loops (this one's and contacts_scatter.hpp's).
template <class Law>
inline void add_walls(const Walls& walls, const Law& law, double xi, double yi, double vxi,
                      double vyi, double ri, double mi, double& sx, double& sy, double& se) {
  walls.for_each_contact(xi, yi, ri, [&](double ov, double nx, double ny) {
    const NormalForce f =
        law.force(ov, vxi * nx + vyi * ny, law.pair_coefficient(mi), Law::kUsesRadius ? ri : 0.0);
    sx += f.total * nx;
    sy += f.total * ny;
    se += f.elastic;
  });
}

// The one neighbour loop. For every grain i: the contact law's force of each touching
// neighbour j and of each touching wall, summed in list order into i's own force, plus the sum
// of the elastic force magnitudes that sets the plate friction (P_par). A constant body force
// (benchmark scenes) is added last.
//
// Each pair is computed once, in the half list, and both of its grains read it: the lower-index
// one as it is, the other negated (exactly what it would compute itself, see pair_force). The
// pair pass has no branches and writes one slot per pair, so it vectorises; the square root and
// the division that bound it are done half as often as with a plain full list. Grains go in
// blocks small enough for the slots to stay in cache: a block first computes its own pairs into
// the thread's ring (PairScratch), then sums. A pair reaching back into another thread's share,
// into a block that went the own-side way (a loose block, see below), or so far back that the
// ring has written over it, is computed from this side instead. Every grain writes
// only its own force and sums in its list order, so the result is bitwise the same for any thread
// count, block size and vector width, and the same as summing the full list directly. `skip`, when
// given, marks the grains whose stored force is kept (sleeping, grain_system.cpp); `sleep`, when
// given instead, has the loop decide that itself, block by block (SleepTest). `side`, when given,
// is work of another component that neither reads nor writes what the contacts do (the gas of
// a small grid, which runs on one thread best): the last thread runs it before its blocks, and
// its share is smaller by the time it took last, so the two overlap instead of one core waiting.
template <class Law>
void compute_contact_forces(GrainStore& g, const NeighborList& nl, PairScratch& pair,
                            const Walls& walls, const Law& law, double body_fx, double body_fy,
                            const std::uint8_t* skip = nullptr, SleepTest* sleep = nullptr,
                            const std::function<void()>& side = {}) {
  const std::size_t n = g.size();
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
  const std::uint32_t* __restrict slot = nl.slot.data();
  const std::uint32_t* __restrict hoff = nl.half_offset.data();
  const std::uint32_t* __restrict pi = nl.pair_i.data();
  const std::uint32_t* __restrict pj = nl.pair_j.data();
  const double* __restrict peta = nl.pair_damping.data();
  if (pair.dense.size() != n) pair.dense.assign(n, 1), pair.recount = true;
  std::uint8_t* __restrict dense_block = pair.dense.data();
  pair.used.resize(n);
  std::uint8_t* __restrict used_block = pair.used.data();
  const bool recount = pair.recount;
  constexpr std::size_t kBlock = 512;  // a power of two
  if (sleep) sleep->per_thread.assign(static_cast<std::size_t>(omp_get_max_threads()), 0);
  if (pair.ring.size() < static_cast<std::size_t>(omp_get_max_threads()))
    pair.ring.resize(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    share_balanced(pair, n, kBlock, off, sleep ? sleep->quiet : skip, nt, t, bool(side));
    if (side && t + 1 == nt) {
      const double t_side = omp_get_wtime();
      side();
      pair.side_ns = static_cast<std::uint64_t>(std::max(1.0, 1e9 * (omp_get_wtime() - t_side)));
    }
    const std::size_t lo = pair.bounds[t], hi = pair.bounds[t + 1];
    long long kept = 0;
    // The ring: a power of two, ring_blocks of the share's fullest blocks (at least one, so that
    // a block never writes over its own pairs).
    std::uint32_t most = 0;
    for (std::size_t b0 = lo; b0 < hi; b0 += kBlock)
      most = std::max(most, hoff[std::min(hi, b0 + kBlock)] - hoff[b0]);
    std::uint32_t ring = 64;
    while (ring < std::max(1u, pair.ring_blocks) * most) ring *= 2;
    const std::uint32_t mask = ring - 1;
    std::vector<double>& rv = pair.ring[t];
    if (rv.size() < 3 * std::size_t{ring}) rv.resize(3 * std::size_t{ring});
    double* __restrict px = rv.data();
    double* __restrict py = px + ring;
    double* __restrict pe = py + ring;
    const std::uint8_t* skipped = sleep ? sleep->keep : skip;  // keep aliases it: no restrict
    const bool timing = nt > 1;
    for (std::size_t b0 = lo; b0 < hi; b0 += kBlock) {
      const std::size_t b1 = std::min(hi, b0 + kBlock);
      const double t_block = timing ? omp_get_wtime() : 0.0;
      if (sleep) {
        const std::uint8_t* quiet = sleep->quiet;
        std::uint8_t* keep = sleep->keep;
        for (std::size_t i = b0; i < b1; ++i) {
          const unsigned all = sleep_flag(quiet, off, idx, i);
          keep[i] = static_cast<std::uint8_t>(all);
          kept += all;
        }
      }
      // Where few listed pairs touch (a loose packing), the pair pass would compute and store
      // mostly zeros: such blocks test each entry from its own side and skip the pairs apart.
      // Both ways give the same bits; the choice follows the touching share measured after the
      // last list build (contacts change little before the next one).
      std::uint32_t touching = 0;
      // Walls and body force, then i's own force: the end of both ways.
      auto finish = [&](std::size_t i, double sx, double sy, double se) {
        add_walls(walls, law, x[i], y[i], vx[i], vy[i], r[i], m[i], sx, sy, se);
        fx[i] = sx + body_fx;
        fy[i] = sy + body_fy;
        fel[i] = se;
      };
      // The pair pass computes every pair of the block, asleep or not: a block mostly asleep
      // goes the own-side way, which skips the sleeping grains whole.
      bool dense = dense_block[b0];
      if (dense && skipped) {
        std::size_t asleep = 0;
        for (std::size_t i = b0; i < b1; ++i) asleep += skipped[i];
        dense = 2 * asleep < b1 - b0;
      }
      used_block[b0] = dense;
      if (dense) {
        // The block's pairs [p0, p1) go to the ring at p mod its size: one pass, or two where
        // they wrap around its end.
        const std::uint32_t p0 = hoff[b0], p1 = hoff[b1], pw = std::min(p1, (p0 | mask) + 1);
        auto pass = [&](std::uint32_t a, std::uint32_t e, std::uint32_t o) {
          return recount
                     ? pair_pass<true>(a, e, o, pi, pj, x, y, vx, vy, r, peta, law, px, py, pe)
                     : pair_pass<false>(a, e, o, pi, pj, x, y, vx, vy, r, peta, law, px, py, pe);
        };
        touching = pass(p0, pw, p0 & ~mask);
        if (pw < p1) touching += pass(pw, p1, pw);
        // Pairs below this are written over (the ring holds the latest `ring` of them).
        const std::uint32_t oldest = p1 > ring ? p1 - ring : 0;
        for (std::size_t i = b0; i < b1; ++i) {
          if (skipped && skipped[i]) continue;
          double sx = 0.0, sy = 0.0, se = 0.0;
          for (std::uint32_t q = off[i]; q < off[i + 1]; ++q) {
            const std::uint32_t j = idx[q], k = slot[q], w = k & mask;
            if (j > i) {
              sx += px[w], sy += py[w], se += pe[w];
            } else if (j >= b0 ||
                       (j >= lo && k >= oldest && used_block[lo + ((j - lo) & ~(kBlock - 1))])) {
              sx += -px[w], sy += -py[w], se += pe[w];
            } else {  // j in another thread's share, in a block that went the own-side way, or
                      // in one whose pairs the ring no longer holds
              double ax, ay, ae;
              pair_force(law, x[i], y[i], vx[i], vy[i], r[i], x[j], y[j], vx[j], vy[j], r[j],
                         peta[k], ax, ay, ae);
              sx += ax, sy += ay, se += ae;
            }
          }
          finish(i, sx, sy, se);
        }
      } else {
        for (std::size_t i = b0; i < b1; ++i) {
          if (skipped && skipped[i]) continue;
          const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], ri = r[i];
          double sx = 0.0, sy = 0.0, se = 0.0;
          for (std::uint32_t q = off[i]; q < off[i + 1]; ++q) {
            const std::uint32_t j = idx[q];
            const double dx = xi - x[j], dy = yi - y[j], rs = ri + r[j];
            if (dx * dx + dy * dy >= rs * rs) continue;
            double ax, ay, ae;
            pair_force(law, xi, yi, vxi, vyi, ri, x[j], y[j], vx[j], vy[j], r[j], peta[slot[q]], ax,
                       ay, ae);
            sx += ax, sy += ay, se += ae;
            touching += j > i;
          }
          finish(i, sx, sy, se);
        }
      }
      // Skipped grains do not count their pairs in the own-side loop: the share then reads low,
      // which only picks the cheaper way for a block that is mostly asleep. A block that went
      // that way only because it slept keeps its recommendation.
      if (recount && (dense || !dense_block[b0]))
        dense_block[b0] = 4 * touching >= hoff[b1] - hoff[b0];
      if (timing) {
        const double ns = 1e9 * (omp_get_wtime() - t_block);
        pair.block_ns[b0 / kBlock] = static_cast<std::uint32_t>(std::clamp(ns, 1.0, 4e9));
      }
    }
    if (sleep) sleep->per_thread[t] = kept;
  }
  if (sleep) {
    sleep->skipped = 0;
    for (long long k : sleep->per_thread) sleep->skipped += k;
  }
  pair.recount = false;
}

}  // namespace af
