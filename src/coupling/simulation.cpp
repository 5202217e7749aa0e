#include "coupling/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/hash.hpp"
#include "core/rng.hpp"
#include "domain/domain.hpp"
#include "scene/scene_parser.hpp"

namespace af {
namespace {

struct Stopwatch {
  double& acc;
  double t0 = omp_get_wtime();
  ~Stopwatch() { acc += omp_get_wtime() - t0; }
};

// Over the domain's cells (`faces`: the channel's are every cell); interior: those whose four
// neighbours are the domain's too (no wall, inlet or outlet beside them).
double rms_fluctuation(const Field2D& f, const FaceTable& faces, bool interior, double* mean_out) {
  double s = 0, s2 = 0;
  long n = 0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      if (!faces.in(i, j)) continue;
      if (interior &&
          !(faces.in(i - 1, j) && faces.in(i + 1, j) && faces.in(i, j - 1) && faces.in(i, j + 1)))
        continue;
      s += f(i, j), s2 += f(i, j) * f(i, j), ++n;
    }
  if (n == 0) return 0.0;
  const double mean = s / n;
  if (mean_out) *mean_out = mean;
  return std::sqrt(std::max(0.0, s2 / n - mean * mean)) / mean;
}

}  // namespace

Simulation::Simulation(const SceneDef& scene, double perturb, const StartGrains* start)
    : Simulation(resolve_scene(scene), perturb, start) {}

Simulation::Simulation(SceneSetup setup, double perturb, const StartGrains* start)
    : setup_(std::move(setup)) {
  grains_move_ = setup_.grains.moves();
  build_grains(perturb, start);
  build_medium();
  if (setup_.gas.on()) build_gas();
}

// Grains: the packing (or the start's grains), masses m = rho_m V and solid volumes, the time
// step t_c / n of the lightest pair (the smallest grains), then the grain system.
void Simulation::build_grains(double perturb, const StartGrains* start) {
  const SceneDef& def = setup_.def;
  const GrainSetup& gs = setup_.grains;
  const double h = def.cell.gap;
  GrainStore g;
  if (start) g = start->grains, info_.packing = start->report;
  const PackingDef& pd = gs.packing;
  if (!start) info_.packing = make_packing(pd, g);
  if (!start && info_.packing.worst_overlap_rel > 10.0 * pd.tolerance)
    throw SceneError("keys 'grains.rho_s0' = " + number_for_message(def.grains.rho_s0) +
                     " and 'grains.packing_tolerance' = " + number_for_message(pd.tolerance) +
                     ": the packing did not relax below ten times the tolerance (worst overlap " +
                     number_for_message(info_.packing.worst_overlap_rel) +
                     " d); give a lower grains.rho_s0 or a larger grains.packing_tolerance");
  const std::size_t n = g.size();
  if (perturb > 0.0) {
    Rng rng(def.run.seed ^ 0x5EED5EEDULL);
    for (std::size_t i = 0; i < n; ++i) {
      g.x[i] += perturb * (2.0 * rng.uniform() - 1.0);
      g.y[i] += perturb * (2.0 * rng.uniform() - 1.0);
    }
  }
  info_.grains = n;
  volume_.resize(n);
  double m_min = HUGE_VAL, r_min = HUGE_VAL, r2 = 0, r3 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = g.radius[i];
    volume_[i] = grain_volume(a, h);
    g.mass[i] = def.grains.density * volume_[i];
    m_min = std::min(m_min, g.mass[i]);
    r_min = std::min(r_min, a);
    r2 += a * a, r3 += a * a * a;
  }
  info_.grain_a = r3 / r2;
  if (def.grains.initial_speed > 0.0 && !start) {
    Rng rng(def.run.seed ^ 0xA5A5A5A5ULL);
    for (std::size_t i = 0; i < n; ++i) {
      g.vx[i] = def.grains.initial_speed * (2.0 * rng.uniform() - 1.0);
      g.vy[i] = def.grains.initial_speed * (2.0 * rng.uniform() - 1.0);
    }
  }
  info_.stiffness = gs.stiffness;
  info_.zeta = gs.zeta;
  info_.contact_time = gs.contact_time(m_min, r_min);
  info_.dt = info_.contact_time / gs.steps_per_contact;

  GrainSystemDef gd;
  gd.walls = setup_.domain.walls;
  gd.law = gs.law;
  gd.skin = gs.skin;
  gd.friction = gs.friction;
  gd.sleeping = def.grains.sleeping;
  gd.sums = gs.sums;
  gd.plate = gs.plate;
  // Volumes follow the grains when the store is re-sorted: keep them by id.
  grains_ = GrainSystem(gd, std::move(g));
}

// The grid (resolved by the setup) and the averaging kernel, W / dx cells of it (1 =
// cloud-in-cell alone), then the first deposit of the sorted grains.
void Simulation::build_medium() {
  const GridSetup& grid = setup_.grid;
  info_.nx = grid.nx, info_.ny = grid.ny, info_.dx = grid.dx, info_.dy = grid.dy;
  medium_.rho_s = Field2D(info_.nx, info_.ny, info_.dx, info_.dy);
  medium_.ux = Field2D(info_.nx, info_.ny, info_.dx, info_.dy);
  medium_.uy = Field2D(info_.nx, info_.ny, info_.dx, info_.dy);
  info_.kernel_width = setup_.gas.kernel_width;
  depositor_.set_kernel(KernelFilter(info_.kernel_width / grid.spacing));
  grains_.prepare();  // sorts the grains; volumes are recomputed in sorted order below
  update_volumes();
  deposit_medium();
  const FaceTable cells = face_table(setup_.domain, info_.nx, info_.ny);
  info_.rho_s_fluctuation = rms_fluctuation(medium_.rho_s, cells, false, &info_.rho_s_mean);
  info_.rho_s_fluctuation_interior = rms_fluctuation(medium_.rho_s, cells, true, nullptr);
}

// The gas solver on the grid, its first gradient, and the fluid-force arrays.
void Simulation::build_gas() {
  const GasSetup& ga = setup_.gas;
  GasParams gp = ga.params;
  gp.grain_a = info_.grain_a;
  // The domain on the grid: which faces are interior, walls, the inlet and the outlet.
  FaceTable faces = face_table(setup_.domain, info_.nx, info_.ny);
  if (ga.implicit())
    gas_ = make_implicit_solver(info_.nx, info_.ny, info_.dx, info_.dy, gp, ga.boundary, ga.theta,
                                ga.tolerance, std::move(faces));
  else
    gas_ = make_explicit_solver(info_.nx, info_.ny, info_.dx, info_.dy, gp, ga.boundary, ga.safety,
                                std::move(faces));
  gas_beside_ = !ga.implicit() && info_.nx * info_.ny < kParallelCells;
  gas_->set_medium(medium_.rho_s);
  gas_->gradient(gx_, gy_, 0.0);
  update_acceleration();
  if (grains_move_) {
    ffx_.assign(grains_.store().size(), 0.0);
    ffy_.assign(grains_.store().size(), 0.0);
  }
}

void Simulation::update_volumes() {
  const auto& r = grains_.store().radius;
  const double h = setup_.def.cell.gap;
  volume_.resize(r.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < r.size(); ++i) volume_[i] = grain_volume(r[i], h);
}

void Simulation::deposit_medium() {
  const auto& g = grains_.store();
  depositor_.deposit(g.x.data(), g.y.data(), g.vx.data(), g.vy.data(), volume_.data(), g.size(),
                     setup_.def.cell.gap, medium_.rho_s, &medium_.ux, &medium_.uy);
}

void Simulation::refresh_medium() {
  deposit_medium();
}

// grad P / rho_s per cell, rho_s floored in the denominator (docs/model.md section 4), computed
// once per gas update.
void Simulation::update_acceleration() {
  const Field2D& rs = medium_.rho_s;
  const double floor = setup_.gas.rho_s_floor;
  ax_.resize(rs.size());
  ay_.resize(rs.size());
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < rs.size(); ++c) {
    const double inv = 1.0 / std::max(rs.data[c], floor);
    ax_[c] = gx_.data[c] * inv;
    ay_[c] = gy_.data[c] * inv;
  }
  // The kernel's transpose is itself: smoothing grad P / rho_s with it before the cloud-in-cell
  // interpolation makes grid to grain the exact transpose of the deposit.
  depositor_.kernel().apply(ax_, rs.nx, rs.ny);
  depositor_.kernel().apply(ay_, rs.nx, rs.ny);
}

// Grid to grain: F_f = -V grad P / rho_s interpolated with the deposit's own weights, so that
// the total force on the grains is minus the total pressure-gradient force on the gas. Each
// grain writes only its own force.
void Simulation::fluid_forces(bool deposited_here) {
  const auto& g = grains_.store();
  const std::size_t n = g.size();
  const Field2D& rs = medium_.rho_s;
  const int nx = rs.nx, ny = rs.ny;
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict vol = volume_.data();
  const double* __restrict cax = ax_.data();
  const double* __restrict cay = ay_.data();
  double* __restrict fx = ffx_.data();
  double* __restrict fy = ffy_.data();
  // Deposited at these positions this step: its stencils are this step's (the same bits).
  const CicPoints::View kept = depositor_.stencils().view();
  // One grain from its point. Scalar loops: vectorised (eight gathers a grain) they were slower,
  // 1.02 against 0.89 ms a step at 1 thread in the late paper state (bench/RESULTS.md).
  auto force = [=](std::size_t i, const CicPoint& pt) {
    const CicStencil s = expand(pt, nx, ny);
    const double w00 = s.wx0 * s.wy0, w10 = s.wx1 * s.wy0, w01 = s.wx0 * s.wy1;
    const double w11 = s.wx1 * s.wy1;
    const std::size_t r0 = static_cast<std::size_t>(s.j0) * nx;
    const std::size_t r1 = static_cast<std::size_t>(s.j1) * nx;
    const std::size_t a = r0 + s.i0, b = r0 + s.i1, c = r1 + s.i0, d = r1 + s.i1;
    const double ax = w00 * cax[a] + w10 * cax[b] + w01 * cax[c] + w11 * cax[d];
    const double ay = w00 * cay[a] + w10 * cay[b] + w01 * cay[c] + w11 * cay[d];
    fx[i] = -vol[i] * ax;
    fy[i] = -vol[i] * ay;
  };
  if (deposited_here) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) force(i, kept[i]);
  } else {
    // The stencils first, in a vector loop as the deposit makes them (its two divisions a grain
    // dominate; scalar, they doubled this pass on the steps between gas updates), then the
    // forces from them: the same bits as computing each in the force loop.
    points_.resize(n);
    std::int32_t* __restrict pix = points_.ix.data();
    std::int32_t* __restrict piy = points_.iy.data();
    double* __restrict ptx = points_.tx.data();
    double* __restrict pty = points_.ty.data();
    const double gdx = rs.dx, gdy = rs.dy;
#pragma omp parallel
    {
#pragma omp for simd schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        const CicPoint p = cic_point(x[i], y[i], gdx, gdy, nx, ny);
        pix[i] = p.ix, piy[i] = p.iy, ptx[i] = p.tx, pty[i] = p.ty;
      }
      const CicPoints::View own = points_.view();
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) force(i, own[i]);
    }
  }
}

// The coupled step in one piece (over 80 lines): its parts share the gas window and the
// timers, and the gas may run beside the contact loop inside it; split, the order of the parts
// (ARCHITECTURE.md, "One step") would be spread over functions that only make sense together.
void Simulation::step() {
  const double dt = info_.dt;
  if (grains_move_) {
    Stopwatch sw{timers_.neighbors};
    const long before = grains_.rebuilds();
    grains_.prepare();
    if (grains_.rebuilds() != before) update_volumes();  // the store was re-sorted
  }
  // 1-3. The gas, once per window of n_gas grain steps (shorter where an output or the end
  // comes first): deposit, advance P over the window, grad P on the grid at its end.
  const bool gas_now = gas_ && steps_ >= gas_until_;
  long window = 0;
  if (gas_now) {
    window = std::max(1L, std::min<long>(setup_.gas.update_interval, gas_sync_ - steps_));
    gas_until_ = steps_ + window;
    if (grains_move_) {
      Stopwatch sw{timers_.deposit};
      deposit_medium();
    }
  }
  auto advance_gas = [&] {
    const GasStepStats st = gas_->advance(medium_, t_, static_cast<double>(window) * dt);
    counters_.updates += 1;
    counters_.substeps += st.substeps;
    gas_solves_ += st.substeps;
    counters_.iterations += st.iterations;
    counters_.max_residual = std::max(counters_.max_residual, st.residual);
    if (grains_move_) gas_->gradient(gx_, gy_, t_ + static_cast<double>(window) * dt);
  };
  // The gas reads the deposit and writes only its own fields; the contacts read and write only
  // the grains: on more than one thread a small grid's update runs on one of them beside the
  // contact loop (the same bits either way: each part computes what it would alone).
  const bool beside = gas_now && grains_move_ && gas_beside_ && omp_get_max_threads() > 1;
  if (gas_now && !beside) {
    Stopwatch sw{timers_.gas};
    advance_gas();
  }
  if (grains_move_) {
    if (beside) {
      // 2-4 together. The timers keep the parts' own times; the contacts get the rest of the
      // region's wall time, so that the parts still add up to the step.
      double gas_s = 0.0, accel_s = 0.0;
      const double t0 = omp_get_wtime();
      // An exception may not leave the parallel region: the gas's (its sub-step limit, a stop
      // signal inside a long update) is carried out of it and thrown after.
      std::exception_ptr gas_failed;
      grains_.compute_forces([&] {
        const double a = omp_get_wtime();
        try {
          advance_gas();
        } catch (...) {
          gas_failed = std::current_exception();
          return;
        }
        const double b = omp_get_wtime();
        update_acceleration();
        gas_s = b - a, accel_s = omp_get_wtime() - b;
      });
      if (gas_failed) std::rethrow_exception(gas_failed);
      timers_.contacts += std::max(0.0, omp_get_wtime() - t0 - gas_s - accel_s);
      ++gas_beside_updates_;
      timers_.gas += gas_s;
      timers_.interpolation += accel_s;
      Stopwatch sw{timers_.interpolation};
      fluid_forces(true);
    } else {
      // 3. Fluid force on each grain (recomputed every step: the grains move under the field).
      if (gas_) {
        Stopwatch sw{timers_.interpolation};
        if (gas_now) update_acceleration();
        fluid_forces(gas_now);
      }
      // 4. Contacts and the elastic stress that sets the plate friction.
      Stopwatch sw{timers_.contacts};
      grains_.compute_forces();
    }
    // 5. Kick (with the stick/slip rule) and drift.
    Stopwatch sw{timers_.integration};
    grains_.kick_drift(dt, gas_ ? ffx_.data() : nullptr, gas_ ? ffy_.data() : nullptr);
  }
  t_ += dt;
  ++steps_;
}

Simulation::GasCounters Simulation::take_gas_counters() {
  GasCounters c = counters_;
  counters_ = {};
  return c;
}

std::uint64_t Simulation::gas_hash() const {
  Hasher h;
  if (gas_) h.add(std::span<const double>(gas_->pressure().data));
  return h.value();
}

Field2D Simulation::pressure_norm() const {
  Field2D f = gas_ ? gas_->pressure() : Field2D(info_.nx, info_.ny, info_.dx, info_.dy);
  const double p0 = setup_.gas.boundary.p0, pi = setup_.gas.boundary.p_injection;
  for (auto& v : f.data) v = gas_ && pi > 0 ? (v - p0) / pi : 0.0;
  return f;
}

// ---- checkpoint snapshot and restore (kept apart from the step) ----

Simulation::State Simulation::snapshot() const {
  State s;
  s.grains = grains_.store();
  s.rebuilds = grains_.rebuilds();
  s.volume = volume_, s.ffx = ffx_, s.ffy = ffy_, s.ax = ax_, s.ay = ay_;
  s.gx = gx_, s.gy = gy_;
  s.medium = medium_;
  s.has_gas = gas_ != nullptr;
  if (gas_) {
    s.p = gas_->pressure();
    s.phi = gas_->phi();
    s.kappa = gas_->kappa();
    s.mass_in = gas_->mass_in();
    s.mass_out = gas_->mass_out();
  }
  s.counters = counters_;
  s.timers = timers_;
  s.t = t_;
  s.steps = steps_;
  s.gas_until = gas_until_;
  return s;
}

void Simulation::restore(const State& s) {
  const std::size_t n = grains_.store().size();
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  const GrainStore& g = s.grains;
  if (g.size() != n)
    bad("the state holds " + std::to_string(g.size()) + " grains, the scene makes " +
        std::to_string(n));
  for (const auto* v : {&g.y, &g.vx, &g.vy, &g.fx, &g.fy, &g.f_el, &g.radius, &g.mass, &g.x_ref,
                        &g.y_ref, &s.volume})
    if (v->size() != n) bad("a grain array of the state has the wrong length");
  if (g.id.size() != n) bad("the grain ids of the state have the wrong length");
  {
    std::vector<char> seen(n, 0);
    for (std::uint32_t id : g.id) {
      if (id >= n || seen[id]) bad("the grain ids of the state are not a permutation");
      seen[id] = 1;
    }
  }
  if (s.has_gas != (gas_ != nullptr)) bad("the state and the scene disagree on the gas");
  auto same_grid = [&](const Field2D& f) {
    return f.nx == info_.nx && f.ny == info_.ny &&
           f.data.size() == static_cast<std::size_t>(info_.nx) * info_.ny;
  };
  if (!same_grid(s.medium.rho_s) || !same_grid(s.medium.ux) || !same_grid(s.medium.uy))
    bad("the medium fields of the state do not fit the gas grid");
  if (gas_) {
    if (!same_grid(s.p) || !same_grid(s.phi) || !same_grid(s.kappa))
      bad("the gas fields of the state do not fit the gas grid");
    if (s.ax.size() != medium_.rho_s.size() || s.ay.size() != medium_.rho_s.size())
      bad("grad P / rho_s of the state does not fit the gas grid");
    if (grains_move_ && (s.ffx.size() != n || s.ffy.size() != n))
      bad("the fluid forces of the state have the wrong length");
  }
  if (s.steps < 0) bad("negative step count");
  if (gas_ && (s.gas_until < s.steps || s.gas_until > s.steps + setup_.gas.update_interval))
    bad("the gas window of the state does not fit its step and gas.update_interval");

  grains_.store() = g;
  grains_.restore_lists(s.rebuilds);
  volume_ = s.volume, ffx_ = s.ffx, ffy_ = s.ffy, ax_ = s.ax, ay_ = s.ay;
  gx_ = s.gx, gy_ = s.gy;
  medium_ = s.medium;
  if (gas_) gas_->restore_state(s.p, s.phi, s.kappa, s.mass_in, s.mass_out);
  counters_ = s.counters;
  timers_ = s.timers;
  t_ = s.t;
  steps_ = s.steps;
  gas_until_ = s.gas_until;
}

}  // namespace af
