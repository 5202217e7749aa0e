#include "app/bench_scenes.hpp"

#include <cmath>
#include <stdexcept>

#include "core/rng.hpp"
#include "grains/packing.hpp"

namespace af::app {
namespace {
constexpr double kD0 = 140e-6, kPd = 0.10, kSigma = 0.35, kK = 1.0e3, kGammaN = 1.4e5;
constexpr double kFb = 5.0e-7, kPhi = 0.63, kPhiDense = 0.87;
}  // namespace

BenchScene make_bench_scene(const std::string& kind, long grains, std::uint64_t seed) {
  const double d2m = kD0 * kD0 * (1.0 + kPd * kPd / 3.0);
  // Box side for `grains` disks at area fraction 0.63 (0.07 m for 200,000).
  const double L = std::sqrt(grains * M_PI * 0.25 * d2m / kPhi);
  const double rmax = 0.5 * kD0 * (1.0 + kPd);
  Rng rng(seed);
  GrainStore g;
  double width = L;
  if (kind == "loose") {
    const double a = std::sqrt(M_PI / 4.0 * d2m / (kPhi * std::sqrt(3.0) / 2.0));
    const double row = a * std::sqrt(3.0) / 2.0;
    std::vector<double> xs, ys;
    for (int k = 0;; ++k) {
      const double y = rmax + k * row;
      if (y > L - rmax) break;
      for (int i = 0;; ++i) {
        const double x = rmax + (k % 2 ? 0.5 * a : 0.0) + i * a;
        if (x > L - rmax) break;
        xs.push_back(x), ys.push_back(y);
      }
    }
    g.resize(xs.size());
    g.x = xs, g.y = ys;
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.radius[i] = 0.5 * kD0 * (1.0 + kPd * (2.0 * rng.uniform() - 1.0));
      g.vx[i] = 0.05 * (2.0 * rng.uniform() - 1.0);
      g.vy[i] = 0.05 * (2.0 * rng.uniform() - 1.0);
    }
  } else if (kind == "dense") {
    // Our own compaction to the peer's state: the same number of disks packed at ~0.87 in the
    // region [0, L phi/phid] x [0, L] (the void behind is left out, as in in.dense_prep), by
    // overlap relaxation and then a quench under the body force.
    width = L * kPhi / kPhiDense;
    PackingDef pd;
    pd.width = width, pd.length = L, pd.diameter = kD0, pd.polydispersity = kPd;
    pd.area_fraction = kPhiDense;
    pd.tolerance = 0.02, pd.max_iterations = 400, pd.seed = seed;
    make_packing(pd, g);
  } else {
    throw std::invalid_argument("bench scene must be loose or dense, not '" + kind + "'");
  }
  for (std::size_t i = 0; i < g.size(); ++i) g.mass[i] = kSigma * M_PI * g.radius[i] * g.radius[i];

  GrainSystemDef def;
  def.walls = {width, L};
  def.law = HookeMassDamped{kK, kGammaN};
  def.skin = 0.2 * kD0;
  def.body_fx = -kFb;
  BenchScene s{GrainSystem(def, std::move(g)), 1.5e-7, width, L};
  if (kind == "dense") {
    // Quench: steepest-descent steps (velocities zeroed after each drift) settle the packing
    // against x = 0 under the body force; then it starts from rest, contacts kept.
    for (int it = 0; it < 3000; ++it) {
      s.system.prepare();
      s.system.compute_forces();
      s.system.kick_drift(s.dt);
      auto& st = s.system.store();
      std::fill(st.vx.begin(), st.vx.end(), 0.0);
      std::fill(st.vy.begin(), st.vy.end(), 0.0);
    }
  }
  return s;
}

}  // namespace af::app
