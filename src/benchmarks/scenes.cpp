#include "benchmarks/scenes.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/rng.hpp"
#include "grains/packing.hpp"
#include "io/atomic_file.hpp"
#include "io/grain_files.hpp"

namespace af::benchmarks {
namespace {
constexpr double kD0 = 140e-6, kPd = 0.10, kSigma = 0.35, kK = 1.0e3, kGammaN = 1.4e5;
constexpr double kFb = 5.0e-7, kPhi = 0.63, kPhiDense = 0.87;
}  // namespace

namespace {
BenchScene finish(GrainStore g, double width, double length) {
  for (std::size_t i = 0; i < g.size(); ++i) g.mass[i] = kSigma * M_PI * g.radius[i] * g.radius[i];
  GrainSystemDef def;
  def.walls = {width, length};
  def.law = HookeMassDamped{{}, kK, kGammaN};
  def.skin = 0.2 * kD0;
  def.body_fx = -kFb;
  return BenchScene{GrainSystem(def, std::move(g)), 1.5e-7, width, length};
}
}  // namespace

// The peer's state (LAMMPS write_data, atom_style sphere), through the reader `run --from` uses.
BenchScene read_lammps_dense(const std::string& path) {
  const GrainTable t = read_lammps_data(path, read_grain_file_bytes(path));
  if (t.x.empty()) throw GrainFileError(path + ": no atoms");
  if (!(t.xhi > 0.0) || !(t.yhi > 0.0))
    throw GrainFileError(path + ": no xlo xhi / ylo yhi box lines");
  GrainStore g;
  g.resize(t.x.size());
  for (std::size_t i = 0; i < t.x.size(); ++i)
    g.x[i] = t.x[i], g.y[i] = t.y[i], g.radius[i] = t.radius[i], g.vx[i] = t.vx[i],
    g.vy[i] = t.vy[i];
  return finish(std::move(g), t.xhi, t.yhi);
}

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
  BenchScene s = finish(std::move(g), width, L);
  if (kind == "dense") {
    // Quench: damped dynamics (every velocity scaled by 0.99 a step, a time constant of 100
    // steps, about the peer's quench) settle the packing against x = 0 under the body
    // force, until the kinetic energy is as low as the peer's (~1e-6 J at 200,000 disks);
    // then it starts from rest, contacts kept. The settled state is cached (not timed anyway).
    const std::string cache =
        "/tmp/aerofrac-bench-dense-" + std::to_string(grains) + "-" + std::to_string(seed) + ".bin";
    auto& st = s.system.store();
    const char* env = std::getenv("AEROFRAC_QUENCH_STEPS");
    const int quench_steps = env ? std::atoi(env) : 6000;
    if (std::FILE* f = std::fopen(cache.c_str(), "rb")) {
      std::size_t n = 0;
      bool ok = std::fread(&n, sizeof n, 1, f) == 1 && n == st.size();
      for (auto* v : {&st.x, &st.y, &st.radius, &st.mass})
        ok = ok && std::fread(v->data(), sizeof(double), n, f) == n;
      std::fclose(f);
      if (ok) {
        std::fill(st.vx.begin(), st.vx.end(), 0.0);
        std::fill(st.vy.begin(), st.vy.end(), 0.0);
        s.system.invalidate();
        return s;
      }
    }
    for (int it = 0; it < quench_steps; ++it) {
      s.system.prepare();
      s.system.compute_forces();
      s.system.kick_drift(s.dt);
      for (std::size_t i = 0; i < st.size(); ++i) st.vx[i] *= 0.99, st.vy[i] *= 0.99;
    }
    std::fill(st.vx.begin(), st.vx.end(), 0.0);
    std::fill(st.vy.begin(), st.vy.end(), 0.0);
    // A fixed name in /tmp: written through the safe path, never through a planted link.
    const std::size_t n = st.size();
    std::string bytes(reinterpret_cast<const char*>(&n), sizeof n);
    for (auto* v : {&st.x, &st.y, &st.radius, &st.mass})
      bytes.append(reinterpret_cast<const char*>(v->data()), sizeof(double) * n);
    try {
      write_file_atomic(cache, bytes);
    } catch (const IoError&) {  // only a cache: the next run settles the packing again
    }
  }
  return s;
}

}  // namespace af::benchmarks
