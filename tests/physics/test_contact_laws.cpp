// The contact laws (grains/contact_law.hpp) against oracles: LAMMPS's own pair styles on the
// same pairs (LAMMPS runs in the test), the work integral of each law's force for its energy,
// the analytic Hertz collision for the Hertz law's contact time, Tsuji's velocity-independent
// restitution, and a golden force file per law (LAMMPS's unittest habit) for bitwise changes.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "grains/grain_system.hpp"

namespace af {
namespace {
namespace fs = std::filesystem;

constexpr double kGap = 1e-3, kRhoM = 2500.0;
constexpr double kRadii[3] = {60e-6, 70e-6, 77e-6};  // LAMMPS atom types 1, 2, 3

double column_mass(double r) {
  return kRhoM * 2.0 / 3.0 * M_PI * r * r * kGap;
}

struct Clusters {
  GrainStore g;
  std::vector<int> type;  // 0, 1, 2: the radius class
};

// 36 clusters of two or three grains in a chain, 1 mm apart in a 10 mm cell (no cluster
// touches another or a wall), each contact at an overlap between 0.2% and 6% of the pair's
// mean diameter and every grain at a random velocity of up to 2 m/s: approaching and
// separating pairs, some separating fast enough that LAMMPS's gran/hooke would pull.
Clusters make_clusters() {
  Rng rng(20261224);
  Clusters c;
  std::vector<double> x, y, r, vx, vy;
  for (int k = 0; k < 36; ++k) {
    const double cx = 1.5e-3 + 1.4e-3 * (k % 6), cy = 1.5e-3 + 1.4e-3 * (k / 6);
    const int n = 2 + (k % 3 == 0);
    const double ang = 2.0 * M_PI * rng.uniform();
    const double ux = std::cos(ang), uy = std::sin(ang);
    double px = cx, py = cy;
    int prev = -1;
    for (int q = 0; q < n; ++q) {
      const int t = static_cast<int>(3.0 * rng.uniform()) % 3;
      if (q > 0) {
        const double rs = kRadii[prev] + kRadii[t];
        const double d = rs * (1.0 - rng.uniform(0.002, 0.06));
        px += d * ux, py += d * uy;
      }
      x.push_back(px), y.push_back(py), r.push_back(kRadii[t]);
      vx.push_back(rng.uniform(-2.0, 2.0)), vy.push_back(rng.uniform(-2.0, 2.0));
      c.type.push_back(t);
      prev = t;
    }
  }
  c.g.resize(x.size());
  c.g.x = x, c.g.y = y, c.g.radius = r, c.g.vx = vx, c.g.vy = vy;
  for (std::size_t i = 0; i < x.size(); ++i) c.g.mass[i] = column_mass(r[i]);
  return c;
}

struct Forces {
  std::vector<double> fx, fy, fe;  // by id
};

// The laws' forces through the model's one neighbour loop (GrainSystem, as a run calls it).
Forces our_forces(const Clusters& c, const ContactLaw& law) {
  GrainSystemDef def;
  def.walls = {0.01, 0.01};
  def.law = law;
  def.skin = 20e-6;
  def.sleeping = false;
  GrainSystem s(def, c.g);
  s.prepare();
  s.compute_forces();
  const GrainStore& g = s.store();
  Forces f;
  f.fx.resize(g.size()), f.fy.resize(g.size()), f.fe.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    f.fx[g.id[i]] = g.fx[i], f.fy[g.id[i]] = g.fy[i], f.fe[g.id[i]] = g.f_el[i];
  return f;
}

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::path(testing::TempDir()) / ("af-laws-" + std::to_string(::getpid()) + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool have_lammps() {
  return std::system("command -v lmp > /dev/null 2>&1") == 0;
}

// LAMMPS's forces on the same grains: a data file with three atom types (the radius classes),
// LAMMPS's masses set to ours, `run 0`, the per-atom forces dumped at 17 digits.
Forces lammps_forces(const Clusters& c, const std::string& pair_lines, const std::string& name) {
  const fs::path d = scratch(name);
  {
    std::ofstream f(d / "grains.data");
    f.precision(17);
    f << "aerofrac contact-law test\n\n"
      << c.g.size() << " atoms\n3 atom types\n\n"
      << "0 0.01 xlo xhi\n0 0.01 ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < c.g.size(); ++i) {
      const double r = c.g.radius[i];
      f << i + 1 << " " << c.type[i] + 1 << " " << 2 * r << " "
        << c.g.mass[i] / (4.0 / 3.0 * M_PI * r * r * r) << " " << c.g.x[i] << " " << c.g.y[i]
        << " 0\n";
    }
    f << "\nVelocities\n\n";
    for (std::size_t i = 0; i < c.g.size(); ++i)
      f << i + 1 << " " << c.g.vx[i] << " " << c.g.vy[i] << " 0 0 0 0\n";
  }
  std::ofstream(d / "in.forces") << "units si\ndimension 2\nboundary f f p\natom_style sphere\n"
                                    "atom_modify map array\ncomm_modify vel yes\n"
                                    "read_data grains.data\nneighbor 2e-5 bin\n"
                                 << pair_lines
                                 << "run 0\nwrite_dump all custom forces.txt id fx fy modify "
                                    "format float %.17g\n";
  const std::string cmd =
      "cd " + d.string() + " && lmp -in in.forces -log none -echo none -nocite > lmp.out 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(d / "lmp.out").rdbuf();
  Forces f;
  f.fx.assign(c.g.size(), NAN), f.fy.assign(c.g.size(), NAN);
  std::ifstream in(d / "forces.txt");
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  std::size_t id;
  double fx, fy;
  while (in >> id >> fx >> fy) f.fx.at(id - 1) = fx, f.fy.at(id - 1) = fy;
  fs::remove_all(d);
  return f;
}

// Per grain, the difference against LAMMPS relative to the size of its contact forces (the two
// codes round in another order: a few ulps of the largest term).
void expect_same_forces(const Forces& ours, const Forces& lmp, const std::string& law) {
  double worst = 0.0;
  for (std::size_t i = 0; i < ours.fx.size(); ++i) {
    const double scale = std::max(ours.fe[i], 1e-12);
    worst = std::max(worst, std::hypot(ours.fx[i] - lmp.fx[i], ours.fy[i] - lmp.fy[i]) / scale);
  }
  std::printf("%s: worst |F - F_lammps| / sum |F_el| = %.2e over %zu grains\n", law.c_str(), worst,
              ours.fx.size());
  EXPECT_LT(worst, 1e-12) << law;
}

double eta_linear(const SpringDashpot& law, int ti, int tj) {
  const double mi = column_mass(kRadii[ti]), mj = column_mass(kRadii[tj]);
  return law.pair_coefficient(mi * mj / (mi + mj));
}

TEST(ContactLaws, TheModelsLinearLawGivesLammpsGranularHookeForces) {
  if (!have_lammps()) GTEST_SKIP() << "no lmp (scripts/install-deps --with-tests installs LAMMPS)";
  const Clusters c = make_clusters();
  const auto law = SpringDashpot::from_restitution(3e4, 0.5);
  // Our dashpot depends on the pair's masses; LAMMPS's `damping velocity` takes eta as given, so
  // each pair of radius classes gets its own.
  std::ostringstream p;
  p.precision(17);
  p << "pair_style granular\n";
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      p << "pair_coeff " << i + 1 << " " << j + 1 << " hooke " << law.k << " "
        << eta_linear(law, i, j) << " tangential linear_nohistory 0 0 damping velocity\n";
  expect_same_forces(our_forces(c, law), lammps_forces(c, p.str(), "linear"), "linear");
}

// Debian 12's LAMMPS (29 Sep 2021) lets a fast-separating pair pull (later versions clamp at
// zero): the peer law does the same, and the pairs below exercise it.
TEST(ContactLaws, HookeMassDampedGivesLammpsGranHookeForcesPullIncluded) {
  if (!have_lammps()) GTEST_SKIP() << "no lmp";
  const Clusters c = make_clusters();
  const HookeMassDamped law{{}, 1e3, 1.4e5};  // the benchmark peer's numbers (bench/lammps)
  // The pull must be exercised: some pair separates faster than its spring pushes.
  int pulled = 0;
  for (std::size_t i = 0; i + 1 < c.g.size(); ++i) {
    const double dx = c.g.x[i] - c.g.x[i + 1], dy = c.g.y[i] - c.g.y[i + 1];
    const double d = std::hypot(dx, dy), rs = c.g.radius[i] + c.g.radius[i + 1];
    if (d >= rs) continue;
    const double vn = ((c.g.vx[i] - c.g.vx[i + 1]) * dx + (c.g.vy[i] - c.g.vy[i + 1]) * dy) / d;
    const double mi = c.g.mass[i], mj = c.g.mass[i + 1];
    pulled += law.k * (rs - d) - law.pair_coefficient(mi * mj / (mi + mj)) * vn < 0.0;
  }
  EXPECT_GE(pulled, 3);
  const std::string p = "pair_style gran/hooke 1000 NULL 1.4e5 NULL 0.0 0\npair_coeff * *\n";
  expect_same_forces(our_forces(c, law), lammps_forces(c, p, "hooke"), "gran/hooke");
}

TEST(ContactLaws, HertzTsujiGivesLammpsGranularHertzTsujiForces) {
  if (!have_lammps()) GTEST_SKIP() << "no lmp";
  const Clusters c = make_clusters();
  auto law = std::get<HertzTsuji>(make_contact_law("hertz", 3e4, 0.5, 140e-6));
  law.alpha = HertzTsuji::tsuji_fit_alpha(0.5);  // LAMMPS's alpha of e = 0.5
  std::ostringstream p;
  p.precision(17);
  p << "pair_style granular\npair_coeff * * hertz " << law.kn
    << " 0.5 tangential linear_nohistory 0 0 damping tsuji\n";
  expect_same_forces(our_forces(c, law), lammps_forces(c, p.str(), "hertz"), "hertz/tsuji");
}

// A law's energy is the work of its elastic force: Simpson's rule over the overlap.
TEST(ContactLaws, EnergyIsTheWorkOfTheElasticForce) {
  const ContactLaw laws[] = {SpringDashpot::from_restitution(3e4, 0.5),
                             HookeMassDamped{{}, 1e3, 1e5},
                             make_contact_law("hertz", 3e4, 0.5, 140e-6)};
  for (const ContactLaw& l : laws)
    std::visit(
        [](const auto& law) {
          for (double r_eff : {30e-6, 35e-6})
            for (double d : {1e-7, 2.8e-6, 8e-6}) {
              const int n = 2000;
              double w = 0.0;
              for (int k = 0; k <= n; ++k) {
                const double s = d * k / n, c = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
                w += c * law.force(s, 0.0, 0.0, r_eff).elastic;
              }
              w *= d / (3.0 * n);
              EXPECT_NEAR(law.energy(d, r_eff), w, 1e-6 * w) << "overlap " << d;
            }
        },
        l);
}

// Two equal grains head-on under the Hertz law, stepped by the model's integrator at 200 steps
// per contact: the contact start and end by interpolation of the overlap, the restitution from
// the velocities.
struct HertzCollision {
  double restitution, contact_time, max_overlap;
};
HertzCollision hertz_collide(const HertzTsuji& law, double v) {
  const double r = 70e-6, m = column_mass(r);
  const double tc = law.contact_time(0.5 * m, 0.5 * r);
  // The contact time scales as v^(-1/5): resolve the fastest collision as finely.
  const double dt = tc * std::pow(v / 0.05, -0.2) / 400.0;
  GrainSystemDef def;
  def.walls = {1.0, 1.0};
  def.law = law;
  def.skin = r;
  def.sleeping = false;
  GrainStore g;
  g.resize(2);
  g.x = {0.01, 0.01 + 2 * r + 2 * v * dt * 1.5};
  g.y = {0.01, 0.01};
  g.radius = {r, r};
  g.mass = {m, m};
  g.vx = {v, -v};
  GrainSystem s(def, g);
  auto overlap = [&] { return 2 * r - std::abs(s.store().x[1] - s.store().x[0]); };
  double t = 0, t0 = -1, t1 = -1, prev = overlap(), deepest = 0;
  for (int it = 0; it < 1000000 && t1 < 0; ++it) {
    s.prepare();
    s.compute_forces();
    s.kick_drift(dt);
    t += dt;
    const double ov = overlap();
    deepest = std::max(deepest, ov);
    if (t0 < 0 && prev <= 0 && ov > 0) t0 = t - dt * ov / (ov - prev);
    if (t0 >= 0 && prev > 0 && ov <= 0) t1 = t - dt * ov / (ov - prev);
    prev = ov;
  }
  const auto& st = s.store();
  return {std::abs(st.vx[0] - st.vx[1]) / (2 * v), t1 - t0, deepest};
}

// Undamped, the Hertz contact obeys m x'' = -K x^(3/2): deepest overlap (5 m v0^2 / (4 K))^(2/5)
// and contact time 2.9432 x_max / v0 (docs in contact_law.hpp), at any speed; and the law's
// contact_time is that collision's at its reference overlap.
TEST(ContactLaws, HertzContactTimeAndDepthFollowTheAnalyticCollision) {
  const auto matched = std::get<HertzTsuji>(make_contact_law("hertz", 3e4, 0.5, 140e-6));
  const HertzTsuji law{matched.kn, 0.0, matched.ref_overlap};
  const double r = 70e-6, m_eff = 0.5 * column_mass(r), K = law.kn * std::sqrt(0.5 * r);
  const double I = std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9);
  EXPECT_NEAR(I, 1.4716, 1e-4);
  for (double v : {0.05, 0.5, 2.0}) {
    const HertzCollision c = hertz_collide(law, v);
    const double v0 = 2 * v, x_max = std::pow(1.25 * m_eff * v0 * v0 / K, 0.4);
    EXPECT_NEAR(c.max_overlap, x_max, 2e-3 * x_max) << "v " << v;
    EXPECT_NEAR(c.contact_time, 2 * I * x_max / v0, 5e-3 * 2 * I * x_max / v0) << "v " << v;
    EXPECT_NEAR(c.restitution, 1.0, 2e-3) << "v " << v;
  }
  // The impact speed whose deepest overlap is the reference one.
  const double d = law.ref_overlap, v0 = std::sqrt(0.8 * K * std::pow(d, 2.5) / m_eff);
  const HertzCollision c = hertz_collide(law, 0.5 * v0);
  EXPECT_NEAR(c.contact_time, law.contact_time(m_eff, 0.5 * r), 5e-3 * c.contact_time);
}

// Tsuji's dashpot makes the restitution independent of the impact speed (a constant dashpot
// would not under Hertz: it dissipates more of a slow impact), and the model's alpha gives the
// e asked for; LAMMPS's polynomial alpha does not (printed: 0.62 for 0.5).
TEST(ContactLaws, HertzTsujiRestitutionIsEAtAnyImpactSpeed) {
  for (double e : {0.3, 0.5, 0.8}) {
    auto law = std::get<HertzTsuji>(make_contact_law("hertz", 3e4, e, 140e-6));
    const double slow = hertz_collide(law, 0.05).restitution;
    const double fast = hertz_collide(law, 2.0).restitution;
    law.alpha = HertzTsuji::tsuji_fit_alpha(e);
    const double fit = hertz_collide(law, 0.5).restitution;
    std::printf("Hertz/Tsuji e = %.2f: %.4f at 0.1 m/s, %.4f at 4 m/s; LAMMPS's alpha %.4f\n", e,
                slow, fast, fit);
    EXPECT_NEAR(slow, fast, 2e-3) << e;
    EXPECT_NEAR(slow, e, 5e-3) << e;
    EXPECT_NEAR(HertzTsuji::restitution_of(HertzTsuji::alpha_for_restitution(e)), e, 1e-9) << e;
  }
  EXPECT_EQ(HertzTsuji::restitution_of(0.0) > 0.9999, true);
}

// The golden force file: every grain's force of make_clusters() under each law, %.17g. A change
// to a law's bits fails here even where LAMMPS is missing; regenerate with
// AF_WRITE_GOLDEN=1 (and say why in the commit).
TEST(ContactLaws, ForcesMatchTheGoldenFile) {
  const fs::path file = fs::path(AEROFRAC_SOURCE_DIR) / "tests/physics/golden/contact_laws.yaml";
  const Clusters c = make_clusters();
  const std::map<std::string, ContactLaw> laws = {
      {"linear", SpringDashpot::from_restitution(3e4, 0.5)},
      {"gran_hooke", HookeMassDamped{{}, 1e3, 1.4e5}},
      {"hertz_tsuji", make_contact_law("hertz", 3e4, 0.5, 140e-6)}};
  std::ostringstream now;
  now << "# The forces of tests/physics/test_contact_laws.cpp's clusters under each contact law\n"
         "# (N, per grain: fx, fy, sum of elastic magnitudes), %.17g. Made by that test with\n"
         "# AF_WRITE_GOLDEN=1; every law was checked against LAMMPS on these grains.\n";
  for (const auto& [name, law] : laws) {
    now << name << ":\n";
    const Forces f = our_forces(c, law);
    char b[128];
    for (std::size_t i = 0; i < f.fx.size(); ++i) {
      std::snprintf(b, sizeof b, "  - [%.17g, %.17g, %.17g]\n", f.fx[i], f.fy[i], f.fe[i]);
      now << b;
    }
  }
  if (std::getenv("AF_WRITE_GOLDEN")) std::ofstream(file) << now.str();
  std::ifstream in(file);
  ASSERT_TRUE(in) << file << " is missing";
  std::istringstream want(now.str());
  std::string a, b;
  int line = 0;
  while (true) {
    const bool more_file = static_cast<bool>(std::getline(in, a));
    const bool more_now = static_cast<bool>(std::getline(want, b));
    ++line;
    if (!more_file && !more_now) break;
    ASSERT_EQ(a, b) << file << ":" << line << ": a contact law's forces changed bits";
  }
}

}  // namespace
}  // namespace af
