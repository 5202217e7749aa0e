// Grain engine against oracles: analytic collisions, an O(N^2) contact search, energy
// conservation, the stick/slip rule, the packing's density.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "core/rng.hpp"
#include "coupling/simulation.hpp"
#include "grains/contacts.hpp"
#include "grains/contacts_scatter.hpp"
#include "grains/grain_system.hpp"
#include "grains/packing.hpp"
#include "scene/scene_def.hpp"

namespace af {
namespace {

GrainStore two_grains(double r1, double r2, double m1, double m2, double gap, double v) {
  GrainStore g;
  g.resize(2);
  g.x = {0.01, 0.01 + r1 + r2 + gap};
  g.y = {0.01, 0.01};
  g.radius = {r1, r2};
  g.mass = {m1, m2};
  g.vx = {v, -v};
  return g;
}

struct Collision {
  double restitution, contact_time;
};

// Runs a head-on collision; contact start and end are found by linear interpolation of the
// overlap between steps.
Collision collide(double k, double e, double r1, double r2, double m1, double m2, double n) {
  const double meff = m1 * m2 / (m1 + m2);
  const auto law = SpringDashpot::from_restitution(k, e);
  const double tc = contact_time(k, law.two_zeta_sqrt_k * std::sqrt(meff), meff);
  const double dt = tc / n, v = 0.1;
  GrainSystemDef def;
  def.walls = {1.0, 1.0};
  def.law = law;
  def.skin = 0.5 * (r1 + r2);
  GrainSystem s(def, two_grains(r1, r2, m1, m2, 0.5 * v * dt * 3.3, v));
  auto overlap = [&] {
    const auto& g = s.store();
    return g.radius[0] + g.radius[1] - std::abs(g.x[1] - g.x[0]);
  };
  auto vrel = [&] {
    const auto& g = s.store();
    const std::size_t a = g.id[0] == 0 ? 0 : 1, b = 1 - a;
    return g.vx[b] - g.vx[a];
  };
  const double v_in = -2.0 * v;
  double t = 0, t_start = -1, t_end = -1, prev = overlap();
  for (int it = 0; it < 100000 && t_end < 0; ++it) {
    s.prepare();
    s.compute_forces();
    s.kick_drift(dt);
    t += dt;
    const double ov = overlap();
    if (t_start < 0 && prev <= 0 && ov > 0) t_start = t - dt * ov / (ov - prev);
    if (t_start >= 0 && prev > 0 && ov <= 0) t_end = t - dt * ov / (ov - prev);
    prev = ov;
  }
  return {std::abs(vrel() / v_in), t_end - t_start};
}

// The leapfrog dashpot sees v(n-1/2), half a step late: the error in e and t_c is first order
// in dt (about 3.6% in e and 1.8% in t_c at the default n = 20, printed below). The 1% match is
// asserted at n = 100, and the error must fall with dt.
TEST(Contacts, HeadOnRestitutionAndContactTimeMatchAnalytic) {
  const double k = 6e4, m = 2.5e-8;
  {
    const Collision c20 = collide(k, 0.5, 70e-6, 70e-6, m, m, 20.0);
    const Collision c40 = collide(k, 0.5, 70e-6, 70e-6, m, m, 40.0);
    const double tc = contact_time(
        k, 2 * SpringDashpot::zeta_from_restitution(0.5) * std::sqrt(k * m / 2), m / 2);
    std::printf("head-on e=0.5: n=20 e %.4f t_c err %.2f%%; n=40 e %.4f t_c err %.2f%%\n",
                c20.restitution, 100 * (c20.contact_time / tc - 1), c40.restitution,
                100 * (c40.contact_time / tc - 1));
    EXPECT_LT(std::abs(c40.restitution - 0.5), std::abs(c20.restitution - 0.5));
  }
  for (double e : {0.5, 0.9}) {
    for (double mass_ratio : {1.0, 0.6}) {
      const double m2 = m * mass_ratio;
      const Collision c = collide(k, e, 70e-6, 65e-6, m, m2, 100.0);
      const double meff = m * m2 / (m + m2);
      const double zeta = SpringDashpot::zeta_from_restitution(e);
      const double eta = 2 * zeta * std::sqrt(k * meff);
      EXPECT_NEAR(c.restitution, e, 0.01 * e) << "e=" << e << " ratio=" << mass_ratio;
      EXPECT_NEAR(c.contact_time, contact_time(k, eta, meff), 0.01 * contact_time(k, eta, meff));
    }
  }
}

// Brute-force oracle: every pair and every wall, O(N^2).
void brute_force(const GrainStore& g, const Walls& w, const SpringDashpot& law,
                 std::vector<double>& fx, std::vector<double>& fy) {
  const std::size_t n = g.size();
  fx.assign(n, 0.0), fy.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j];
      const double d = std::sqrt(dx * dx + dy * dy), rs = g.radius[i] + g.radius[j];
      if (d >= rs) continue;
      const double nx = dx / d, ny = dy / d;
      const double vn = (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny;
      const double meff = g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]);
      const double f = law.k * (rs - d) - law.pair_coefficient(meff) * vn;
      fx[i] += f * nx, fy[i] += f * ny;
    }
    w.for_each_contact(g.x[i], g.y[i], g.radius[i], [&](double ov, double nx, double ny) {
      const double f = law.k * ov - law.pair_coefficient(g.mass[i]) * (g.vx[i] * nx + g.vy[i] * ny);
      fx[i] += f * nx, fy[i] += f * ny;
    });
  }
}

TEST(CellList, ContactSetAndForcesEqualBruteForceOnRandomPolydisperseSets) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    const double W = 3e-3, L = 2e-3;
    const std::size_t n = 400;
    GrainStore g;
    g.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      g.radius[i] = rng.uniform(30e-6, 110e-6);  // strongly polydisperse
      g.x[i] = rng.uniform(0.0, W);              // some grains overlap the walls
      g.y[i] = rng.uniform(0.0, L);
      g.vx[i] = rng.uniform(-0.1, 0.1), g.vy[i] = rng.uniform(-0.1, 0.1);
      g.mass[i] = 1e-8 * (1 + rng.uniform());
    }
    const double skin = 20e-6;
    // Neighbour list against the O(N^2) set of pairs within r_i + r_j + skin.
    CellList cells;
    double rmax = *std::max_element(g.radius.begin(), g.radius.end());
    cells.build(g.x.data(), g.y.data(), n, W, L, 2 * rmax + skin);
    NeighborList nl;
    nl.build(cells, g.x.data(), g.y.data(), g.radius.data(), n, skin);
    for (std::size_t i = 0; i < n; ++i) {
      std::set<std::uint32_t> list(nl.index.begin() + nl.offset[i],
                                   nl.index.begin() + nl.offset[i + 1]);
      std::set<std::uint32_t> brute;
      for (std::size_t j = 0; j < n; ++j) {
        const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j],
                     c = g.radius[i] + g.radius[j] + skin;
        if (j != i && dx * dx + dy * dy < c * c) brute.insert(static_cast<std::uint32_t>(j));
      }
      ASSERT_EQ(list, brute) << "grain " << i << " seed " << seed;
      ASSERT_EQ(list.size(), nl.offset[i + 1] - nl.offset[i]) << "duplicates in the list";
    }
    // Forces through the system (which also re-sorts the grains) against brute force.
    const auto law = SpringDashpot::from_restitution(1e4, 0.5);
    GrainSystemDef def;
    def.walls = {W, L};
    def.law = law;
    def.skin = skin;
    GrainSystem s(def, g);
    s.prepare();
    s.compute_forces();
    std::vector<double> fx, fy;
    brute_force(s.store(), def.walls, law, fx, fy);
    for (std::size_t i = 0; i < n; ++i) {
      const double scale = 1e-12 * (std::abs(fx[i]) + std::abs(fy[i]) + 1e-6);
      ASSERT_NEAR(s.store().fx[i], fx[i], scale);
      ASSERT_NEAR(s.store().fy[i], fy[i], scale);
    }
  }
}

// n grains of radii 30-45 um at random in W x L, moving: a dense set with many contacts.
GrainStore random_dense_set(Rng& rng, std::size_t n, double W, double L) {
  GrainStore g;
  g.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    g.radius[i] = rng.uniform(30e-6, 45e-6);
    g.x[i] = rng.uniform(0.0, W), g.y[i] = rng.uniform(0.0, L);
    g.vx[i] = rng.uniform(-0.1, 0.1), g.vy[i] = rng.uniform(-0.1, 0.1);
    g.mass[i] = 1e-8 * (1 + rng.uniform());
  }
  return g;
}

// Its neighbour list (skin 10 um) in the grains' own order, not re-sorted into cell order.
NeighborList unsorted_list(const GrainStore& g, double W, double L) {
  CellList cells;
  cells.build(g.x.data(), g.y.data(), g.size(), W, L, 2 * 45e-6 + 10e-6);
  NeighborList nl;
  nl.build(cells, g.x.data(), g.y.data(), g.radius.data(), g.size(), 10e-6);
  return nl;
}

// The pair-once loop (each pair computed by its lower-index grain, read back negated by the
// other, recomputed across thread shares) against the plain full-list loop it replaces: every
// grain sums its own neighbours in list order. Bitwise equal, at 1 to 4 threads, with and
// without a skip mask, and with a ring too short to hold the pairs that reach back.
TEST(Contacts, PairOnceLoopEqualsPlainFullListSumBitwise) {
  Rng rng(7);
  const double W = 4e-3, L = 3e-3;
  const std::size_t n = 3000;  // several blocks of the loop, many pairs across thread shares
  GrainStore g = random_dense_set(rng, n, W, L);
  NeighborList nl = unsorted_list(g, W, L);
  const auto law = SpringDashpot::from_restitution(1e4, 0.5);
  nl.build_pairs();
  ASSERT_EQ(nl.pair_i.size() * 2, nl.index.size());
  auto eta = [&](std::size_t i, std::size_t j) {
    return law.pair_coefficient(g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]));
  };
  for (std::size_t p = 0; p < nl.pair_i.size(); ++p)
    nl.pair_damping[p] = eta(nl.pair_j[p], nl.pair_i[p]);  // the other way round: symmetric
  const Walls walls{W, L};
  // The plain loop: i's own evaluation of every entry, in order.
  std::vector<double> ex(n), ey(n), ee(n);
  long touching = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double sx = 0, sy = 0, se = 0;
    for (std::uint32_t q = nl.offset[i]; q < nl.offset[i + 1]; ++q) {
      const std::uint32_t j = nl.index[q];
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], rs = g.radius[i] + g.radius[j];
      const double d2 = dx * dx + dy * dy;
      if (d2 >= rs * rs) continue;
      ++touching;
      const double dist = std::sqrt(d2), inv = 1.0 / dist, nx = dx * inv, ny = dy * inv;
      const double vn = (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny;
      const double fe = law.k * (rs - dist), f = fe - eta(i, j) * vn;
      sx += f * nx, sy += f * ny, se += fe;
    }
    walls.for_each_contact(g.x[i], g.y[i], g.radius[i], [&](double ov, double nx, double ny) {
      const double fe = law.k * ov,
                   f = fe - law.pair_coefficient(g.mass[i]) * (g.vx[i] * nx + g.vy[i] * ny);
      sx += f * nx, sy += f * ny, se += fe;
    });
    ex[i] = sx, ey[i] = sy, ee[i] = se;
  }
  ASSERT_GT(touching, static_cast<long>(n));  // a dense set: the test means something
  std::vector<std::uint8_t> skip(n);
  // Every other 512-grain stretch mostly asleep: those blocks go the own-side way for it.
  for (std::size_t i = 0; i < n; ++i) skip[i] = rng.uniform() < ((i / 512) % 2 ? 0.8 : 0.2);
  const int threads0 = omp_get_max_threads();
  // Blocks go the pair-pass way (dense), the own-side way (sparse, as for a loose packing), or
  // each its own way at random (mixed): the same bits every way.
  // A ring of one block's pairs has most pairs reaching back written over: computed from the
  // other side, the same bits.
  // The threads' shares split by the blocks' times of a last evaluation (here arbitrary, some
  // far apart, so that shares come out lopsided or empty): the same bits for any split.
  const std::size_t blocks = (n + 511) / 512;
  for (std::uint32_t ring_blocks : {4u, 1u})
    for (int threads : {1, 2, 3, 4})
      for (bool with_skip : {false, true})
        for (int way : {0, 1, 2})
          for (bool timed : {false, true}) {
            omp_set_num_threads(threads);
            GrainStore h = g;
            const double mark = -12345.0;  // a skipped grain keeps what it had
            std::fill(h.fx.begin(), h.fx.end(), mark);
            PairScratch pair;
            pair.ring_blocks = ring_blocks;
            if (timed) {
              pair.block_ns.resize(blocks);
              for (auto& ns : pair.block_ns)
                ns = static_cast<std::uint32_t>(1 +
                                                (rng.uniform() < 0.3 ? 1e8 : 1e3) * rng.uniform());
            }
            if (way > 0) {
              pair.dense.assign(n, 0);
              if (way == 2)
                for (auto& d : pair.dense) d = rng.uniform() < 0.5;
              pair.recount = false;
            }
            compute_contact_forces(h, nl, pair, walls, law, 0.0, 0.0,
                                   with_skip ? skip.data() : nullptr);
            for (std::size_t i = 0; i < n; ++i) {
              if (with_skip && skip[i]) {
                ASSERT_EQ(h.fx[i], mark) << "skipped grain " << i << " written";
                continue;
              }
              ASSERT_EQ(std::memcmp(&h.fx[i], &ex[i], sizeof(double)), 0)
                  << "fx, grain " << i << ", " << threads << " threads, way " << way;
              ASSERT_EQ(std::memcmp(&h.fy[i], &ey[i], sizeof(double)), 0)
                  << "fy, grain " << i << ", " << threads << " threads";
              ASSERT_EQ(std::memcmp(&h.f_el[i], &ee[i], sizeof(double)), 0)
                  << "f_el, grain " << i << ", way " << way;
            }
            if (way == 0 && !with_skip) {  // the count after a build found this dense set dense
              ASSERT_EQ(std::count(pair.dense.begin(), pair.dense.end(), 0), 0);
            }
            if (threads > 1) {  // every block was timed for the next split
              ASSERT_EQ(pair.block_ns.size(), blocks);
              ASSERT_EQ(std::count(pair.block_ns.begin(), pair.block_ns.end(), 0u), 0);
              ASSERT_EQ(pair.timed, timed);
            }
          }
  omp_set_num_threads(threads0);
}

// The pair-scatter loop (numerics.path = "fast") against the same plain full-list sums: equal
// to round-off (its own summation order), bitwise the same at 1 to 4 threads, with and without
// sleeping. The grains are not in cell order, so pairs reach across many blocks: the colouring
// must keep every pair's two grains apart from any other block of its colour.
TEST(Contacts, PairScatterLoopEqualsTheListSumsToRoundOffAtAnyThreadCount) {
  Rng rng(11);
  const double W = 4e-3, L = 3e-3;
  const std::size_t n = 3000;
  GrainStore g = random_dense_set(rng, n, W, L);
  NeighborList nl = unsorted_list(g, W, L);
  nl.build_pairs();
  const auto law = SpringDashpot::from_restitution(1e4, 0.5);
  for (std::size_t p = 0; p < nl.pair_i.size(); ++p) {
    const double mi = g.mass[nl.pair_i[p]], mj = g.mass[nl.pair_j[p]];
    nl.pair_damping[p] = law.pair_coefficient(mi * mj / (mi + mj));
  }
  const Walls walls{W, L};
  GrainStore ref = g;
  PairScratch pair;
  compute_contact_forces(ref, nl, pair, walls, law, 0.0, 0.0);
  std::vector<std::uint8_t> quiet(n);
  for (auto& q : quiet) q = rng.uniform() < 0.9;  // some grains all of whose neighbours rest
  const int threads0 = omp_get_max_threads();
  for (bool with_sleep : {false, true}) {
    GrainStore first;
    for (int threads : {1, 2, 3, 4}) {
      omp_set_num_threads(threads);
      GrainStore h = g;
      const double mark = -12345.0;
      std::fill(h.fx.begin(), h.fx.end(), mark);
      ScatterScratch sc;
      std::vector<std::uint8_t> keep(n, 7);
      SleepTest sleep;
      sleep.quiet = quiet.data(), sleep.keep = keep.data();
      compute_contact_forces_scatter(h, nl, sc, walls, law, 0.0, 0.0,
                                     with_sleep ? &sleep : nullptr);
      ASSERT_GT(sc.stride, 2u) << "unsorted grains: pairs reach across blocks";
      for (std::size_t p = 0; p < nl.pair_i.size(); ++p)
        ASSERT_LT(nl.pair_j[p] / 512 - nl.pair_i[p] / 512, sc.stride);
      long kept = 0;
      for (std::size_t i = 0; i < n; ++i) {
        bool k = quiet[i];
        for (std::uint32_t q = nl.offset[i]; q < nl.offset[i + 1]; ++q) k = k && quiet[nl.index[q]];
        if (with_sleep) {
          ASSERT_EQ(keep[i], k ? 1 : 0) << "grain " << i;
        }
        if (with_sleep && k) {
          ++kept;
          ASSERT_EQ(h.fx[i], mark) << "kept grain " << i << " written";
          continue;
        }
        const double scale = 1e-12 * (std::abs(ref.fx[i]) + std::abs(ref.fy[i]) + 1e-9);
        ASSERT_NEAR(h.fx[i], ref.fx[i], scale) << "grain " << i << ", " << threads << " threads";
        ASSERT_NEAR(h.fy[i], ref.fy[i], scale) << "grain " << i;
        ASSERT_NEAR(h.f_el[i], ref.f_el[i], 1e-12 * (ref.f_el[i] + 1e-9)) << "grain " << i;
      }
      if (with_sleep) {
        ASSERT_GT(kept, 10);
        ASSERT_EQ(sleep.skipped, kept);
      }
      for (std::size_t i = 0; i < n; ++i) {  // the sums are cleared for the next evaluation
        ASSERT_EQ(sc.ax[i], 0.0);
        ASSERT_EQ(sc.ae[i], 0.0);
      }
      if (threads == 1) {
        first = h;
      } else {
        ASSERT_EQ(std::memcmp(h.fx.data(), first.fx.data(), n * sizeof(double)), 0) << threads;
        ASSERT_EQ(std::memcmp(h.fy.data(), first.fy.data(), n * sizeof(double)), 0) << threads;
        ASSERT_EQ(std::memcmp(h.f_el.data(), first.f_el.data(), n * sizeof(double)), 0);
      }
    }
  }
  // Not the reference's bits: a different order of the same sums (else the path would be moot).
  GrainStore h = g;
  ScatterScratch sc;
  compute_contact_forces_scatter(h, nl, sc, walls, law, 0.0, 0.0);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < n; ++i) differ += h.fx[i] != ref.fx[i];
  EXPECT_GT(differ, n / 20);
  omp_set_num_threads(threads0);
}

// Total energy (kinetic at the synchronised velocity + elastic) of an elastic, frictionless
// packing of colliding grains over a fixed simulated time.
double energy_drift(double steps_per_contact, long steps) {
  SceneDef sc;
  sc.cell.width = sc.cell.length = 4e-3;
  sc.gas.mode = "off";
  sc.plates.friction = false;
  sc.grains.restitution = 1.0;
  sc.grains.steps_per_contact = steps_per_contact;
  sc.grains.initial_speed = 0.3;
  sc.render.enabled = false;
  Simulation sim(sc);
  GrainSystem& s = sim.grains();
  auto& g = s.store();
  std::vector<double> vx0, vy0;
  auto energy = [&](bool first) {
    // E(n) = KE of (v(n-1/2) + v(n+1/2)) / 2 + elastic energy at x(n).
    s.prepare();
    s.compute_forces();
    const double pe = s.elastic_energy();
    vx0 = g.vx, vy0 = g.vy;
    s.kick_drift(sim.dt());
    double ke = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double ux = 0.5 * (vx0[i] + g.vx[i]), uy = 0.5 * (vy0[i] + g.vy[i]);
      ke += 0.5 * g.mass[i] * (ux * ux + uy * uy);
    }
    (void)first;
    return ke + pe;
  };
  const double e0 = energy(true);
  double worst = 0;
  for (long k = 1; k < steps; ++k) {
    if (k % 50 == 0) {
      worst = std::max(worst, std::abs(energy(false) - e0) / e0);
    } else {
      s.prepare(), s.compute_forces(), s.kick_drift(sim.dt());
    }
  }
  return worst;
}

TEST(Integrator, ElasticPackingConservesEnergySecondOrder) {
  const double d1 = energy_drift(20.0, 10000);
  const double d2 = energy_drift(40.0, 20000);
  EXPECT_LT(d1, 0.01) << "energy drift over 1e4 steps at the default step";
  EXPECT_LT(d2, d1) << "drift must shrink when dt is halved";
  const double order = std::log2(d1 / d2);
  RecordProperty("energy_drift_default", std::to_string(d1));
  RecordProperty("energy_drift_half", std::to_string(d2));
  RecordProperty("observed_order", std::to_string(order));
  std::printf("energy drift: %.3e at dt, %.3e at dt/2, observed order %.2f\n", d1, d2, order);
  EXPECT_GT(order, 1.5) << "leapfrog is second order";
}

TEST(PlateFriction, SticksBelowFmaxThenAcceleratesByExcessForce) {
  const double a = 70e-6, h = 1e-3, rho = 2500.0, m = rho * 2.0 / 3.0 * M_PI * a * a * h;
  GrainStore g;
  g.resize(1);
  g.x = {0.005}, g.y = {0.005}, g.radius = {a}, g.mass = {m};
  GrainSystemDef def;
  def.walls = {0.01, 0.01};
  def.law = SpringDashpot::from_restitution(1e4, 0.5);
  def.skin = 1e-5;
  def.friction = true;
  def.plate = PlateFriction::make(true, 0.5, 4.0, rho, 9.81, h);
  GrainSystem s(def, g);
  const double fmax = def.plate.f_max(a, 0.0);
  ASSERT_NEAR(fmax, 0.5 * M_PI * a * a * rho * 9.81 * h, 1e-20);
  const double dt = 1e-7;
  // Below F_max, along a diagonal: the grain stays exactly at rest.
  std::vector<double> fx = {0.6 * fmax}, fy = {0.6 * fmax};
  for (int k = 0; k < 1000; ++k)
    s.prepare(), s.compute_forces(), s.kick_drift(dt, fx.data(), fy.data());
  EXPECT_EQ(s.store().vx[0], 0.0);
  EXPECT_EQ(s.store().vy[0], 0.0);
  EXPECT_EQ(s.store().x[0], 0.005);
  // Above: it accelerates by (|F| - F_max) / m along F.
  const double f = 3.0 * fmax;
  fx = {f * 0.6}, fy = {f * 0.8};
  const int steps = 1000;
  for (int k = 0; k < steps; ++k)
    s.prepare(), s.compute_forces(), s.kick_drift(dt, fx.data(), fy.data());
  const double v = std::hypot(s.store().vx[0], s.store().vy[0]);
  const double expect = (f - fmax) / m * dt * steps;
  EXPECT_NEAR(v, expect, 1e-9 * expect);
  EXPECT_NEAR(s.store().vy[0] / s.store().vx[0], 0.8 / 0.6, 1e-12);
  // Force removed: friction stops it and it stays stopped (no reversal).
  fx = {0.0}, fy = {0.0};
  for (int k = 0; k < 3 * steps; ++k)
    s.prepare(), s.compute_forces(), s.kick_drift(dt, fx.data(), fy.data());
  EXPECT_EQ(s.store().vx[0], 0.0);
  EXPECT_EQ(s.store().vy[0], 0.0);
}

TEST(Packing, ReachesRhoS0HomogeneousWithSmallOverlap) {
  SceneDef sc;  // the default scene's packing
  sc.render.enabled = false;
  Simulation sim(sc);
  const SimulationInfo& info = sim.info();
  EXPECT_NEAR(info.rho_s_mean, sc.grains.rho_s0, 0.005 * sc.grains.rho_s0);
  EXPECT_LE(info.packing.worst_overlap_rel, sc.grains.packing_tolerance);
  // About 7 grains per grid cell: Poisson positions would give 0.37; the stratified packing
  // gives about 0.054 on cells of 3 d.
  EXPECT_LT(info.rho_s_fluctuation_interior, 0.07);
  std::printf(
      "packing: %zu grains, rho_s %.5f, worst overlap %.2e d, fluctuation %.4f (interior %.4f)\n",
      info.grains, info.rho_s_mean, info.packing.worst_overlap_rel, info.rho_s_fluctuation,
      info.rho_s_fluctuation_interior);
  // Every grain inside the cell, across (x) and along (y): its whole disk, up to the overlap
  // with a wall the packing tolerates.
  const auto& g = sim.grains().store();
  ASSERT_EQ(g.size(), info.grains);
  const double slack = sc.grains.packing_tolerance * sc.grains.diameter;
  for (std::size_t i = 0; i < info.grains; ++i) {
    ASSERT_GE(g.x[i] - g.radius[i], -slack) << i;
    ASSERT_LE(g.x[i] + g.radius[i], sc.cell.width + slack) << i;
    ASSERT_GE(g.y[i] - g.radius[i], -slack) << i;
    ASSERT_LE(g.y[i] + g.radius[i], sc.cell.length + slack) << i;
  }
}

}  // namespace
}  // namespace af
