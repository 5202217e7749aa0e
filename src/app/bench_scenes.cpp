#include "app/bench_scenes.hpp"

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

namespace af::app {
namespace {
constexpr double kD0 = 140e-6, kPd = 0.10, kSigma = 0.35, kK = 1.0e3, kGammaN = 1.4e5;
constexpr double kFb = 5.0e-7, kPhi = 0.63, kPhiDense = 0.87;
}  // namespace

namespace {
BenchScene finish(GrainStore g, double width, double length) {
  for (std::size_t i = 0; i < g.size(); ++i) g.mass[i] = kSigma * M_PI * g.radius[i] * g.radius[i];
  GrainSystemDef def;
  def.walls = {width, length};
  def.law = HookeMassDamped{kK, kGammaN};
  def.skin = 0.2 * kD0;
  def.body_fx = -kFb;
  return BenchScene{GrainSystem(def, std::move(g)), 1.5e-7, width, length};
}
}  // namespace

BenchScene read_lammps_dense(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open the LAMMPS data file");
  std::string line;
  long n = -1, lineno = 0;
  double xhi = 0, yhi = 0;
  GrainStore g;
  auto fail = [&](const std::string& why) {
    return std::runtime_error(path + ":" + std::to_string(lineno) + ": " + why);
  };
  // Header lines until "Atoms"; then n rows; a "Velocities" section sets v by id.
  std::vector<long> ids;
  while (std::getline(f, line)) {
    ++lineno;
    std::istringstream ss(line);
    double a = 0, b = 0;
    std::string w1, w2;
    if (line.find(" atoms") != std::string::npos && (ss >> n)) continue;
    if (line.find("xlo xhi") != std::string::npos && (ss >> a >> b)) {
      xhi = b;
      continue;
    }
    if (line.find("ylo yhi") != std::string::npos && (ss >> a >> b)) {
      yhi = b;
      continue;
    }
    if (line.rfind("Atoms", 0) == 0) {
      if (n <= 0) throw fail("no atom count before the Atoms section");
      if (line.find("sphere") == std::string::npos)
        throw fail("the Atoms section must be atom_style sphere");
      g.resize(static_cast<std::size_t>(n));
      ids.resize(static_cast<std::size_t>(n));
      for (long i = 0; i < n;) {
        if (!std::getline(f, line)) throw fail("the file ends inside the Atoms section");
        ++lineno;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream r(line);
        long id, type;
        double d, rho, x, y;
        if (!(r >> id >> type >> d >> rho >> x >> y))
          throw fail("expected: id type diameter density x y ...");
        ids[i] = id, g.radius[i] = 0.5 * d, g.x[i] = x, g.y[i] = y;
        ++i;
      }
      continue;
    }
    if (line.rfind("Velocities", 0) == 0) {
      std::unordered_map<long, std::size_t> at;
      for (std::size_t i = 0; i < ids.size(); ++i) at[ids[i]] = i;
      for (long i = 0; i < n;) {
        if (!std::getline(f, line)) throw fail("the file ends inside the Velocities section");
        ++lineno;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream r(line);
        long id;
        double vx, vy;
        if (!(r >> id >> vx >> vy) || !at.count(id))
          throw fail("expected: id vx vy ... of a known atom");
        g.vx[at[id]] = vx, g.vy[at[id]] = vy;
        ++i;
      }
    }
  }
  if (g.size() == 0) throw fail("no Atoms section");
  if (xhi <= 0 || yhi <= 0) throw fail("no xlo xhi / ylo yhi box lines");
  return finish(std::move(g), xhi, yhi);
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

}  // namespace af::app
