#include "grains/grain_system.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/hash.hpp"
#include "grains/contacts.hpp"
#include "grains/integrator.hpp"

namespace af {

GrainSystem::GrainSystem(GrainSystemDef def, GrainStore store)
    : def_(std::move(def)), g_(std::move(store)) {
  for (double r : g_.radius) r_max_ = std::max(r_max_, r);
}

void GrainSystem::rebuild() {
  const std::size_t n = g_.size();
  const double cell = 2.0 * r_max_ + def_.skin;
  cells_.build(g_.x.data(), g_.y.data(), n, def_.walls.width, def_.walls.length, cell);
  if (def_.sort_on_rebuild) {
    // Reorder the grains by cell (the cell list's fill order): neighbours sit close in memory.
    // One pass gathers every array into its scratch twin (swapped in after), and x_ref, y_ref
    // are the new positions; the cell list of the new order follows without binning again.
    const std::uint32_t* perm = cells_.members().data();
    GrainStore& s = sort_scratch_;
    for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.radius, &s.mass}) v->resize(n);
    s.id.resize(n);
    g_.x_ref.resize(n), g_.y_ref.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t k = perm[i];
      s.x[i] = g_.x[k], s.y[i] = g_.y[k], s.vx[i] = g_.vx[k], s.vy[i] = g_.vy[k];
      s.radius[i] = g_.radius[k], s.mass[i] = g_.mass[k], s.id[i] = g_.id[k];
      g_.x_ref[i] = g_.x[k], g_.y_ref[i] = g_.y[k];
    }
    g_.x.swap(s.x), g_.y.swap(s.y), g_.vx.swap(s.vx), g_.vy.swap(s.vy);
    g_.radius.swap(s.radius), g_.mass.swap(s.mass), g_.id.swap(s.id);
    cells_.renumber_sorted(perm);
  } else {
    g_.x_ref = g_.x;
    g_.y_ref = g_.y;
  }
  nl_.build(cells_, g_.x.data(), g_.y.data(), g_.radius.data(), n, def_.skin);
  nl_.build_pairs();
  fill_damping();
  pair_.recount = true;
  scatter_.stride = 0;
  max_move2_ = 0.0;
  forces_fresh_ = false;  // new list order: every force is summed again
  valid_ = true;
  ++rebuilds_;
}

// The dashpot coefficient of every pair: masses never change, so it is computed once per build
// instead of a division and a square root per contact and step. Symmetric in i and j (IEEE
// products and sums commute), so either grain of a pair may use it.
void GrainSystem::fill_damping() {
  const std::size_t np = nl_.pair_i.size();
  nl_.pair_damping.resize(np);
  std::visit(
      [&](const auto& law) {
#pragma omp parallel for schedule(static)
        for (std::size_t p = 0; p < np; ++p) {
          const double mi = g_.mass[nl_.pair_i[p]], mj = g_.mass[nl_.pair_j[p]];
          nl_.pair_damping[p] = law.pair_coefficient(mi * mj / (mi + mj));
        }
      },
      def_.law);
}

void GrainSystem::restore_lists(long rebuild_count) {
  const std::size_t n = g_.size();
  r_max_ = 0.0;
  for (double r : g_.radius) r_max_ = std::max(r_max_, r);
  const double cell = 2.0 * r_max_ + def_.skin;
  cells_.build(g_.x_ref.data(), g_.y_ref.data(), n, def_.walls.width, def_.walls.length, cell);
  nl_.build(cells_, g_.x_ref.data(), g_.y_ref.data(), g_.radius.data(), n, def_.skin);
  nl_.build_pairs();
  fill_damping();
  pair_.recount = true;
  scatter_.stride = 0;
  forces_fresh_ = false;
  max_move2_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ex = g_.x[i] - g_.x_ref[i], ey = g_.y[i] - g_.y_ref[i];
    max_move2_ = std::max(max_move2_, ex * ex + ey * ey);
  }
  valid_ = true;
  rebuilds_ = rebuild_count;
}

void GrainSystem::prepare() {
  // Rebuild when some grain has moved more than half the skin since the last build: two
  // grains can then have closed the skin between them. The drift measures the displacement
  // (max() is exact in any order), so this costs no pass over the grains.
  const double half = 0.5 * def_.skin;
  if (valid_ && max_move2_ <= half * half) return;
  rebuild();
}

// Sleeping grains, exactly. A grain's contact force is a function of its own and its list
// neighbours' positions and velocities only; a grain at rest before and after a kick has not
// moved (x + dt 0 = x) and kept v = 0. When a grain and all its neighbours are quiet in that
// sense, and the list (and so the summation order) is the one its stored force was summed in,
// the stored force is bitwise what the loop would compute, so it is kept. The stick/slip
// decision still runs every step in the kick, with the new fluid force: a sleeping grain wakes
// as soon as its total force beats F_max or a neighbour moves.
void GrainSystem::compute_forces(const std::function<void()>& side) {
  const std::size_t n = g_.size();
  SleepTest* sleep = nullptr;
  if (def_.sleeping && forces_fresh_ && quiet_.size() == n) {
    keep_.resize(n);  // every entry is written in the loop; kept across steps (no allocation)
    sleep_.quiet = quiet_.data();
    sleep_.keep = keep_.data();
    sleep = &sleep_;
  }
  evaluated_ += static_cast<long long>(n);
  std::visit(
      [&](const auto& law) {
        if (def_.sums == ContactSums::pair_scatter)
          compute_contact_forces_scatter(g_, nl_, scatter_, def_.walls, law, def_.body_fx,
                                         def_.body_fy, sleep, side);
        else
          compute_contact_forces(g_, nl_, pair_, def_.walls, law, def_.body_fx, def_.body_fy,
                                 nullptr, sleep, side);
      },
      def_.law);
  if (sleep) skipped_ += sleep->skipped;
  forces_fresh_ = true;
}

void GrainSystem::kick_drift(double dt, const double* efx, const double* efy) {
  std::uint8_t* quiet = nullptr;
  if (def_.sleeping) {
    quiet_.resize(g_.size());
    quiet = quiet_.data();
  }
  max_move2_ = def_.friction ? af::kick_drift<true>(g_, dt, efx, efy, def_.plate, quiet)
                             : af::kick_drift<false>(g_, dt, efx, efy, def_.plate, quiet);
}

double GrainSystem::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < g_.size(); ++i)
    e += 0.5 * g_.mass[i] * (g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i]);
  return e;
}

namespace {
// Calls f(i, j, overlap, pair mean diameter, r_eff) for each touching pair once (j > i), and
// f(i, -1, overlap, 2 r_i, r_i) for each wall contact.
template <class F>
void for_each_overlap(const GrainStore& g, const NeighborList& nl, const Walls& w, F&& f) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    for (std::uint32_t q = nl.offset[i]; q < nl.offset[i + 1]; ++q) {
      const std::uint32_t j = nl.index[q];
      if (j <= i) continue;
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j];
      const double rs = g.radius[i] + g.radius[j];
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d < rs) f(i, static_cast<long>(j), rs - d, rs, g.radius[i] * g.radius[j] / rs);
    }
    w.for_each_contact(g.x[i], g.y[i], g.radius[i], [&](double ov, double, double) {
      f(i, -1L, ov, 2.0 * g.radius[i], g.radius[i]);
    });
  }
}
}  // namespace

double GrainSystem::elastic_energy() const {
  double e = 0.0;
  std::visit(
      [&](const auto& law) {
        for_each_overlap(g_, nl_, def_.walls, [&](std::size_t, long, double ov, double, double r) {
          e += law.energy(ov, r);
        });
      },
      def_.law);
  return e;
}

double GrainSystem::max_overlap_rel() const {
  double worst = 0.0;
  for_each_overlap(g_, nl_, def_.walls, [&](std::size_t, long, double ov, double d, double) {
    worst = std::max(worst, ov / d);
  });
  return worst;
}

double GrainSystem::contacts_per_grain() const {
  double c = 0.0;
  for_each_overlap(g_, nl_, def_.walls, [&](std::size_t, long j, double, double, double) {
    if (j >= 0) c += 2.0;
  });
  return g_.size() ? c / static_cast<double>(g_.size()) : 0.0;
}

std::uint64_t GrainSystem::state_hash() const {
  const std::size_t n = g_.size();
  std::vector<std::uint32_t> at(n);
  for (std::size_t i = 0; i < n; ++i) at[g_.id[i]] = static_cast<std::uint32_t>(i);
  Hasher h;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = at[k];
    h.add(g_.x[i]), h.add(g_.y[i]), h.add(g_.vx[i]), h.add(g_.vy[i]);
  }
  return h.value();
}

}  // namespace af
