// aerofrac tradeoff [SCENE]: speed against accuracy, measured (issue E item 2). Runs a reference
// at a converged setting, a finer check of it, and a ladder of cheaper settings of the same
// scene; compares each with the reference in Y_t(t), the pressure field and the solid fraction at
// the output times, and the gas mass balance; writes tradeoff.csv, tradeoff.md and tradeoff.png.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "app/run_loop.hpp"
#include "io/atomic_file.hpp"
#include "io/run_folder.hpp"
#include "scene/presets.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {
namespace fs = std::filesystem;
namespace {

struct Grid {
  int nx = 0, ny = 0;
  std::vector<double> v;  // row-major (ny, nx), row 0 at the inlet
  bool empty() const { return v.empty(); }
  // Bilinear sample at the fractional position (fx, fy) in [0, 1] of the cell.
  double at(double fx, double fy) const {
    const double x = std::clamp(fx * nx - 0.5, 0.0, nx - 1.0),
                 y = std::clamp(fy * ny - 0.5, 0.0, ny - 1.0);
    const int i = std::min(static_cast<int>(x), nx - 2 < 0 ? 0 : nx - 2);
    const int j = std::min(static_cast<int>(y), ny - 2 < 0 ? 0 : ny - 2);
    const double ax = nx > 1 ? x - i : 0.0, ay = ny > 1 ? y - j : 0.0;
    auto g = [&](int a, int b) {
      return v[static_cast<std::size_t>(std::min(b, ny - 1)) * nx + std::min(a, nx - 1)];
    };
    return (1 - ay) * ((1 - ax) * g(i, j) + ax * g(i + 1, j)) +
           ay * ((1 - ax) * g(i, j + 1) + ax * g(i + 1, j + 1));
  }
};

Grid read_npy(const fs::path& p) {
  Grid g;
  std::ifstream f(p, std::ios::binary);
  if (!f) return g;
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (s.size() < 10 || s.compare(1, 5, "NUMPY") != 0) return g;
  std::size_t hlen, off;
  if (s[6] == 1)
    hlen = static_cast<unsigned char>(s[8]) | (static_cast<unsigned char>(s[9]) << 8), off = 10;
  else
    hlen = static_cast<unsigned char>(s[8]) | (static_cast<unsigned char>(s[9]) << 8) |
           (static_cast<std::size_t>(static_cast<unsigned char>(s[10])) << 16),
    off = 12;
  const std::string h = s.substr(off, hlen);
  const auto a = h.find("'shape': (");
  if (a == std::string::npos) return g;
  std::sscanf(h.c_str() + a + 10, "%d, %d", &g.ny, &g.nx);
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.ny;
  if (s.size() < off + hlen + 8 * n) return {};
  g.v.resize(n);
  std::memcpy(g.v.data(), s.data() + off + hlen, 8 * n);
  return g;
}

struct Metrics {
  std::vector<double> t, tip, balance;
};

Metrics read_metrics(const fs::path& p) {
  Metrics m;
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) head.push_back(c);
  }
  auto col = [&](const char* n) {
    return static_cast<int>(std::find(head.begin(), head.end(), n) - head.begin());
  };
  const int ct = col("t"), cy = col("tip_y"), cb = col("mass_balance_rel");
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::atof(c.c_str()));
    if (static_cast<int>(v.size()) <= std::max({ct, cy, cb})) continue;
    m.t.push_back(v[ct]), m.tip.push_back(v[cy]), m.balance.push_back(v[cb]);
  }
  return m;
}

double json_number(const fs::path& p, const std::string& key) {
  std::ifstream f(p);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto a = s.find("\"" + key + "\":");
  return a == std::string::npos ? NAN : std::atof(s.c_str() + a + key.size() + 3);
}

struct Rung {
  std::string name, what;
  std::vector<std::string> sets;
};

// One setting over the seeds: the speed, the errors of each seed's run against the reference
// run of the same seed (pointwise: every change moves the fingers by about a grain, so these
// sit on the chaos floor), and the errors of the seed-ensemble means against the reference's
// (bias: what remains when the trajectory noise is averaged out).
struct Row {
  Rung rung;
  double wall = 0, gsps = 0, grains = 0, steps = 0;
  double e_tip = NAN, e_p = NAN, e_rho = NAN, balance = NAN;
  double b_tip = NAN, b_prof = NAN;
};

// Linear interpolation of (t, y) at time s.
double interp(const std::vector<double>& t, const std::vector<double>& y, double s) {
  if (t.empty()) return NAN;
  if (s <= t.front()) return y.front();
  if (s >= t.back()) return y.back();
  const auto it = std::upper_bound(t.begin(), t.end(), s);
  const std::size_t j = it - t.begin();
  const double a = (s - t[j - 1]) / (t[j] - t[j - 1]);
  return (1 - a) * y[j - 1] + a * y[j];
}

struct RunData {
  Metrics m;
  std::vector<Grid> p, rho;  // per output time
};

RunData load_run(const fs::path& dir, int outputs) {
  RunData d;
  d.m = read_metrics(dir / "metrics.csv");
  for (int k = 0; k < outputs; ++k) {
    const std::string idx = fmt::format("{:05d}", k);
    d.p.push_back(read_npy(dir / "fields" / ("pressure_" + idx + ".npy")));
    d.rho.push_back(read_npy(dir / "fields" / ("solid_fraction_" + idx + ".npy")));
  }
  return d;
}

// Y_t of run a at the reference's metric times.
std::vector<double> tip_on(const RunData& a, const RunData& ref) {
  std::vector<double> v;
  for (double t : ref.m.t) v.push_back(interp(a.m.t, a.m.tip, t));
  return v;
}

double rel_l2(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    num += (a[i] - b[i]) * (a[i] - b[i]), den += b[i] * b[i];
  return den > 0 ? std::sqrt(num / den) : (num > 0 ? INFINITY : 0.0);
}

// The width-averaged excess pressure P(y) - P0 of every output time, on the reference's rows,
// concatenated: the gas profile along the cell, which does not care where across it a finger is.
std::vector<double> profile_on(const RunData& a, const RunData& ref) {
  std::vector<double> v;
  for (std::size_t k = 0; k < ref.p.size(); ++k) {
    const Grid& pb = ref.p[k];
    const Grid& pa = a.p[k];
    if (pb.empty() || pa.empty()) continue;
    const double base = pb.v[static_cast<std::size_t>(pb.ny - 1) * pb.nx];
    for (int j = 0; j < pb.ny; ++j) {
      double sum = 0;
      for (int i = 0; i < pb.nx; ++i) sum += pa.at((i + 0.5) / pb.nx, (j + 0.5) / pb.ny) - base;
      v.push_back(sum / pb.nx);
    }
  }
  return v;
}

// Pointwise errors of run a against the reference run of the same seed.
void compare(const RunData& a, const RunData& b, double& e_tip, double& e_p, double& e_rho,
             double& balance) {
  e_tip = rel_l2(tip_on(a, b), b.m.tip);
  balance = 0;
  for (double v : a.m.balance) balance = std::max(balance, std::abs(v));
  // Fields at every output time, sampled on the reference grid. The pressure error is on P - P0.
  double pn = 0, pd = 0, rn = 0, rd = 0;
  for (std::size_t k = 0; k < b.p.size(); ++k) {
    const Grid &pa = a.p[k], &pb = b.p[k], &sa = a.rho[k], &sb = b.rho[k];
    if (pa.empty() || pb.empty() || sa.empty() || sb.empty()) continue;
    const double base = pb.v[static_cast<std::size_t>(pb.ny - 1) * pb.nx];  // outlet row ~ P0
    for (int j = 0; j < pb.ny; ++j)
      for (int i = 0; i < pb.nx; ++i) {
        const double fx = (i + 0.5) / pb.nx, fy = (j + 0.5) / pb.ny;
        const double ref_p = pb.v[static_cast<std::size_t>(j) * pb.nx + i] - base;
        const double d = (pa.at(fx, fy) - base) - ref_p;
        pn += d * d, pd += ref_p * ref_p;
        const double rs = sb.v[static_cast<std::size_t>(j) * sb.nx + i];
        rn += std::abs(sa.at(fx, fy) - rs), rd += std::abs(rs);
      }
  }
  e_p = pd > 0 ? std::sqrt(pn / pd) : NAN;
  e_rho = rd > 0 ? rn / rd : NAN;
}

std::vector<Rung> ladder() {
  return {
      {"reference",
       "n = 40 steps per contact, explicit gas every step",
       {"grains.steps_per_contact=40"}},
      {"finer", "n = 80 (convergence check of the reference)", {"grains.steps_per_contact=80"}},
      {"perturbed",
       "the reference, every grain moved by 1e-9 d at t = 0 (the chaos floor)",
       {"grains.steps_per_contact=40", "PERTURB"}},
      {"n20", "n = 20 (the default)", {"grains.steps_per_contact=20"}},
      {"n10", "n = 10", {"grains.steps_per_contact=10"}},
      {"n5", "n = 5", {"grains.steps_per_contact=5"}},
      {"gas_every_5",
       "n = 20, gas every 5 grain steps",
       {"grains.steps_per_contact=20", "gas.update_interval=5"}},
      {"gas_every_20",
       "n = 20, gas every 20 grain steps",
       {"grains.steps_per_contact=20", "gas.update_interval=20"}},
      {"implicit",
       "n = 20, implicit gas (theta = 1)",
       {"grains.steps_per_contact=20", "gas.solver=\"implicit\""}},
      {"implicit_every_10",
       "n = 20, implicit gas every 10 steps",
       {"grains.steps_per_contact=20", "gas.solver=\"implicit\"", "gas.update_interval=10"}},
      {"skin_0.5", "n = 20, Verlet skin 0.5 d", {"grains.steps_per_contact=20", "grains.skin=0.5"}},
      {"frames_256",
       "n = 20, frames 256 px",
       {"grains.steps_per_contact=20", "render.long_side_px=256"}},
      {"grains_x2",
       "n = 20, grains 2x the diameter (1/4 as many; dx = 3 d follows)",
       {"grains.steps_per_contact=20", "grains.diameter=DIAM2"}},
      // The mesh and the averaging kernel (issue I). A grid coarser than the kernel is refused
      // (the cloud-in-cell deposit alone averages over dx), so the mesh rungs only refine.
      {"dx_half",
       "n = 20, gas grid dx = W/2 at the same kernel W = 3 d",
       {"grains.steps_per_contact=20", "gas.dx=W/2"}},
      {"dx_third",
       "n = 20, gas grid dx = W/3 at the same kernel W = 3 d",
       {"grains.steps_per_contact=20", "gas.dx=W/3"}},
      {"kernel_2d",
       "n = 20, kernel W = 2 d (and dx = W)",
       {"grains.steps_per_contact=20", "gas.kernel_width=2d"}},
      {"kernel_5d",
       "n = 20, kernel W = 5 d (and dx = W)",
       {"grains.steps_per_contact=20", "gas.kernel_width=5d"}},
      {"preset_preview", "the preview preset", {"PRESET=preview"}},
      {"preset_standard", "the standard preset", {"PRESET=standard"}},
  };
}

// CLI11's PositiveNumber lets nan and inf through; a size or a time must be a real number > 0.
CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& text) {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || !std::isfinite(v) || !(v > 0))
          return "'" + clip_for_message(text) + "' is not allowed: a positive finite number";
        return std::string();
      },
      "POSITIVE");
}

std::vector<std::string> rung_names() {
  std::vector<std::string> names;
  for (const Rung& r : ladder()) names.push_back(r.name);
  return names;
}

// gnuplot tradeoff.gp in `dir`, with no shell between: --out is the user's text, and a quote in it
// must not become a command. Returns gnuplot's exit status, -1 when it could not run.
int run_gnuplot_in(const fs::path& dir) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (::chdir(dir.c_str()) == 0)
      ::execl("/usr/bin/gnuplot", "gnuplot", "tradeoff.gp", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fmt_e(double v) {
  return std::isnan(v) ? "-" : fmt::format("{:.3g}", v);
}

}  // namespace

void register_tradeoff_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "tradeoff", "Speed against accuracy: a reference and a ladder of cheaper settings");
  struct Args {
    std::string scene, out = "runs/tradeoff";
    std::vector<std::string> sets, only;
    double size = 0, end_time = 0;
    int threads = 0;
    int seeds = 1;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "Scene file (TOML; default: the built-in default scene)");
  cmd->add_option("--set", a->sets, "Override a scene key for every setting")->take_all();
  cmd->add_option("--out", a->out,
                  "Output folder (tradeoff.csv, tradeoff.md, tradeoff.png, runs/)");
  cmd->add_option("--size", a->size, "Cell width and length, m (a reduced scene: fewer grains)")
      ->check(positive_finite());
  cmd->add_option("--end-time", a->end_time, "Simulated time, s")->check(positive_finite());
  cmd->add_option("--threads", a->threads, "OpenMP threads per run")->check(CLI::Range(1, 1024));
  cmd->add_option(
         "--seeds", a->seeds,
         "Packings per setting (run.seed = 1..N, each against the reference of its seed); the bias "
         "columns need N >= 2")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--only", a->only, "Run only these settings (names from the table)")
      ->take_all()
      ->check(CLI::IsMember(rung_names()));
  cmd->callback([a, &exit_code] {
    std::vector<std::string> base = a->sets;
    if (a->size > 0)
      base.push_back(fmt::format("cell.width={:.9g}", a->size)),
          base.push_back(fmt::format("cell.length={:.9g}", a->size));
    if (a->end_time > 0) {
      base.push_back(fmt::format("run.end_time={:.9g}", a->end_time));
      base.push_back(fmt::format("run.output_interval={:.9g}", a->end_time / 10));
    }
    base.push_back("render.movie=false");
    std::optional<fs::path> file;
    if (!a->scene.empty()) file = a->scene;
    SceneDef s0;
    try {
      s0 = load_scene(file, base);
    } catch (const SceneError& e) {
      std::fprintf(stderr, "aerofrac: %s\n", e.what());
      exit_code = 2;
      return;
    }
    const int outputs = static_cast<int>(std::lround(s0.run.end_time / s0.run.output_interval)) + 1;
    const fs::path out = a->out;
    std::error_code out_ec;
    if (fs::exists(out, out_ec) && !fs::is_directory(out, out_ec)) {
      std::fprintf(stderr, "aerofrac: --out %s: exists and is not a folder; give a folder\n",
                   out.c_str());
      exit_code = 2;
      return;
    }
    fs::create_directories(out / "runs");
    std::vector<std::uint64_t> seeds;
    for (int k = 1; k <= a->seeds; ++k)
      seeds.push_back(a->seeds == 1 ? s0.run.seed : static_cast<std::uint64_t>(k));
    auto wanted = [&](const Rung& rung) {
      return a->only.empty() || rung.name == "reference" ||
             std::find(a->only.begin(), a->only.end(), rung.name) != a->only.end();
    };
    auto run_name_of = [&](const Rung& rung, std::size_t si) {
      return a->seeds > 1 ? fmt::format("{}-s{}", rung.name, seeds[si]) : rung.name;
    };
    // Every run folder is locked for the whole tradeoff (one writer at a time) and is rerun
    // after removing only the files a run writes: a folder holding anything else is refused up
    // front (exit 2), before anything runs or is removed.
    std::vector<std::unique_ptr<RunFolderLock>> locks;
    try {
      for (const Rung& rung : ladder()) {
        if (!wanted(rung)) continue;
        for (std::size_t si = 0; si < seeds.size(); ++si) {
          const fs::path dir = out / "runs" / run_name_of(rung, si);
          std::error_code ec;
          const bool existed = fs::exists(fs::symlink_status(dir, ec));
          if (existed && !fs::is_directory(fs::symlink_status(dir, ec)))
            throw RunFolderError(dir.string() +
                                 ": exists and is not a folder (or is a link); aerofrac "
                                 "deletes nothing it did not write: move it away or choose "
                                 "another --out");
          fs::create_directories(dir);
          locks.push_back(std::make_unique<RunFolderLock>(dir));
          const std::vector<std::string> foreign = foreign_files(dir);
          if (!foreign.empty())
            throw RunFolderError(dir.string() + ": holds " + (dir / foreign.front()).string() +
                                 (foreign.size() > 1
                                      ? fmt::format(" and {} more", foreign.size() - 1)
                                      : std::string()) +
                                 ", not a file a run writes; aerofrac deletes nothing it did "
                                 "not write: move it away or choose another --out");
        }
      }
    } catch (const RunFolderError& e) {
      std::fprintf(stderr, "aerofrac tradeoff: %s\n", e.what());
      exit_code = 2;
      return;
    }
    bool any_failed = false;
    std::vector<Row> rows;
    std::vector<RunData> ref_runs;  // the reference of each seed
    // The reference's ensemble means, made once with its rung: the bias of every rung is against
    // them.
    std::vector<double> ref_tip_mean, ref_prof_mean;
    auto accumulate = [&](std::vector<double>& sum, const std::vector<double>& v) {
      if (sum.empty()) sum.assign(v.size(), 0.0);
      for (std::size_t i = 0; i < v.size() && i < sum.size(); ++i) sum[i] += v[i] / seeds.size();
    };
    for (const Rung& rung : ladder()) {
      if (!wanted(rung)) continue;
      Row r;
      r.rung = rung;
      bool failed = false;
      double e_tip = 0, e_p = 0, e_rho = 0;
      std::vector<double> tip_mean, prof_mean;
      r.balance = 0;
      for (std::size_t si = 0; si < seeds.size() && !failed; ++si) {
        std::vector<std::string> sets = base;
        double perturb = 0;
        for (std::string kv : rung.sets) {
          if (kv.rfind("PRESET=", 0) == 0) {
            for (const auto& p : preset_overrides(kv.substr(7))) sets.insert(sets.begin(), p);
            continue;
          }
          if (kv == "PERTURB") {
            perturb = 1e-9 * s0.grains.diameter;
            continue;
          }
          if (kv == "grains.diameter=DIAM2")
            kv = fmt::format("grains.diameter={:.9g}", 2 * s0.grains.diameter);
          // Grid and kernel in units of the base scene's kernel width W and grain diameter d.
          const double w0 = kernel_width(s0), d0 = s0.grains.diameter;
          if (kv == "gas.dx=W/2") kv = fmt::format("gas.dx={:.9g}", w0 / 2);
          if (kv == "gas.dx=W/3") kv = fmt::format("gas.dx={:.9g}", w0 / 3);
          if (kv == "gas.kernel_width=2d") kv = fmt::format("gas.kernel_width={:.9g}", 2 * d0);
          if (kv == "gas.kernel_width=5d") kv = fmt::format("gas.kernel_width={:.9g}", 5 * d0);
          sets.push_back(kv);
        }
        if (a->seeds > 1) sets.push_back(fmt::format("run.seed={}", seeds[si]));
        const std::string run_name = run_name_of(rung, si);
        const fs::path dir = out / "runs" / run_name;
        try {
          // Under the lock taken above (run_scene shares it): only the files a run writes go.
          for (const std::string& f : remove_run_files(dir))
            std::printf("aerofrac tradeoff: %s: left %s (not a file a run writes)\n",
                        run_name.c_str(), f.c_str());
          const SceneDef sc = load_scene(file, sets);
          RunOptions opt;
          opt.out_dir = dir, opt.threads = a->threads, opt.dump_fields = true, opt.progress = false,
          opt.quiet = true;
          opt.perturb = perturb;
          std::printf("aerofrac tradeoff: %-22s %s ...\n", run_name.c_str(), rung.what.c_str());
          std::fflush(stdout);
          const RunResult res = run_scene(sc, opt);
          r.wall += res.wall_s, r.steps += res.steps;
          r.gsps += json_number(dir / "summary.json", "grain_steps_per_s") / seeds.size();
          r.grains += json_number(dir / "summary.json", "grains") / seeds.size();
        } catch (const std::exception& e) {
          std::fprintf(stderr, "aerofrac tradeoff: %s failed: %s\n", run_name.c_str(), e.what());
          failed = true;
          break;
        }
        RunData run = load_run(dir, outputs);
        if (rung.name == "reference") ref_runs.push_back(run);
        const RunData& ref = ref_runs[si];
        double et, ep, er, bal;
        compare(run, ref, et, ep, er, bal);
        e_tip += et / seeds.size(), e_p += ep / seeds.size(), e_rho += er / seeds.size();
        r.balance = std::max(r.balance, bal);
        accumulate(tip_mean, tip_on(run, ref));
        accumulate(prof_mean, profile_on(run, ref));
        if (rung.name == "reference")
          accumulate(ref_tip_mean, ref.m.tip), accumulate(ref_prof_mean, profile_on(ref, ref));
      }
      if (failed) {
        any_failed = true;
        // Without the reference of every seed there is nothing to compare against.
        if (rung.name == "reference") break;
        continue;
      }
      r.wall /= seeds.size(), r.steps /= seeds.size();
      r.e_tip = e_tip, r.e_p = e_p, r.e_rho = e_rho;
      r.b_tip = rel_l2(tip_mean, ref_tip_mean);
      r.b_prof = rel_l2(prof_mean, ref_prof_mean);
      std::printf(
          "  wall %.1f s, %.3g grain-steps/s, error Y_t %s, P %s, rho_s %s, balance %s; bias Y_t "
          "%s, P(y) %s\n",
          r.wall, r.gsps, fmt_e(r.e_tip).c_str(), fmt_e(r.e_p).c_str(), fmt_e(r.e_rho).c_str(),
          fmt_e(r.balance).c_str(), fmt_e(r.b_tip).c_str(), fmt_e(r.b_prof).c_str());
      std::fflush(stdout);
      rows.push_back(r);
      if (rung.name == "reference" && ref_runs.size() != seeds.size()) break;
    }
    std::string csv =
        "setting,description,grains,steps,wall_s,grain_steps_per_s,speedup,err_tip_l2,err_pressure_"
        "l2,"
        "err_solid_fraction_l1,mass_balance_max,bias_tip_l2,bias_pressure_profile_l2,seeds\n";
    const double ref_wall = rows.empty() ? 1.0 : rows.front().wall;
    std::string md = fmt::format(
        "Scene: {}, cell {:.3g} x {:.3g} m, {:.3g} s simulated, P_I = {:.3g} Pa, {} seed(s). "
        "Speed-up = reference "
        "wall time / wall time. *Error*: each seed's run against the reference run of the same "
        "seed, averaged "
        "over the seeds (Y_t(t) and the pressure field P - P0 at the output times: relative L2; "
        "solid fraction: "
        "relative L1). *Bias*: the seed-ensemble mean of Y_t(t) and of the width-averaged pressure "
        "profile "
        "P(y) - P0 against the reference's ensemble mean (relative L2): what is left when the "
        "trajectory noise "
        "averages out.\n\n"
        "| setting | what | grains | wall s | grain-steps/s | speed-up | Y_t err | P err | rho_s "
        "err | Y_t bias | P(y) bias | mass balance |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        a->scene.empty() ? "default" : a->scene, s0.cell.width, s0.cell.length, s0.run.end_time,
        s0.gas.injection_pressure, seeds.size());
    std::string dat;
    for (const Row& r : rows) {
      csv += fmt::format(
          "{},\"{}\",{:.0f},{:.0f},{:.3f},{:.4g},{:.3g},{:.4g},{:.4g},{:.4g},{:.3g},{:.4g},{:.4g},{"
          "}\n",
          r.rung.name, r.rung.what, r.grains, r.steps, r.wall, r.gsps, ref_wall / r.wall, r.e_tip,
          r.e_p, r.e_rho, r.balance, r.b_tip, r.b_prof, seeds.size());
      md += fmt::format(
          "| `{}` | {} | {:.0f} | {:.1f} | {:.3g} | {:.2f} | {} | {} | {} | {} | {} | {} |\n",
          r.rung.name, r.rung.what, r.grains, r.wall, r.gsps, ref_wall / r.wall, fmt_e(r.e_tip),
          fmt_e(r.e_p), fmt_e(r.e_rho), fmt_e(r.b_tip), fmt_e(r.b_prof), fmt_e(r.balance));
      if (r.rung.name != "reference")
        dat += fmt::format("{:.4g} {:.4g} {:.4g} {} {:.4g} {:.4g}\n", r.wall,
                           std::max(r.e_tip, 1e-6), std::max(r.e_p, 1e-6), r.rung.name,
                           std::max(r.b_tip, 1e-6), std::max(r.b_prof, 1e-6));
    }
    // Is the reference converged? A step finer must change it by much less than the cheapest
    // setting's error. Pointwise, every setting (a step finer too) is as far as a rounding-size
    // perturbation: the chaos floor; the seed-ensemble bias is what can show convergence.
    auto find = [&](const std::string& n) -> const Row* {
      for (const Row& r : rows)
        if (r.rung.name == n) return &r;
      return nullptr;
    };
    const Row* finer = find("finer");
    const Row* floor_run = find("perturbed");
    const Row* cheapest = nullptr;
    for (const Row& r : rows)
      if (r.rung.name != "reference" && r.rung.name != "finer" && r.rung.name != "perturbed" &&
          (!cheapest || r.wall < cheapest->wall))
        cheapest = &r;
    if (finer && cheapest) {
      md += fmt::format(
          "\nConvergence of the reference: a step finer (`finer`) changes Y_t by {} pointwise and "
          "{} in the "
          "ensemble mean, P(y) by {}; the cheapest setting (`{}`, {:.1f}x) by {} / {} and {}.",
          fmt_e(finer->e_tip), fmt_e(finer->b_tip), fmt_e(finer->b_prof), cheapest->rung.name,
          ref_wall / cheapest->wall, fmt_e(cheapest->e_tip), fmt_e(cheapest->b_tip),
          fmt_e(cheapest->b_prof));
      if (floor_run)
        md += fmt::format(
            " The chaos floor (`perturbed`: the reference with every grain moved by 1e-9 d) is Y_t "
            "{}, P {}, "
            "rho_s {} pointwise: pointwise errors at that size say only that the trajectory was "
            "disturbed.",
            fmt_e(floor_run->e_tip), fmt_e(floor_run->e_p), fmt_e(floor_run->e_rho));
      md += "\n";
    }
    write_file_atomic(out / "tradeoff.csv", csv);
    write_file_atomic(out / "tradeoff.md", md);
    write_file_atomic(out / "tradeoff.dat", dat);
    const std::string gp = fmt::format(
        "set terminal pngcairo size 1000,700\nset output 'tradeoff.png'\nset logscale xy\n"
        "set xlabel 'wall time (s)'\nset ylabel 'error against the reference (relative L2)'\n"
        "set title 'aerofrac tradeoff: error against time (reference wall {1:.1f} s)'\nset key top "
        "right\nset grid\n"
        "plot 'tradeoff.dat' u 1:2 w p pt 7 ps 1.5 t 'Y_t(t) error', '' u 1:2:4 w labels offset "
        "0,1 font ',8' noenhanced notitle, "
        "'' u 1:3 w p pt 5 ps 1.2 t 'pressure field error', '' u 1:5 w p pt 6 ps 1.5 t 'Y_t(t) "
        "bias (seed ensemble)', "
        "'' u 1:6 w p pt 4 ps 1.2 t 'P(y) bias (seed ensemble)'\n",
        out.string(), ref_wall);
    // The chaos floor of the ensemble means as dashed lines: bias below them is not resolved.
    std::string floor_lines;
    for (const Row& r : rows)
      if (r.rung.name == "perturbed" && seeds.size() > 1)
        floor_lines = fmt::format(
            "set arrow from graph 0, first {0:.4g} to graph 1, first {0:.4g} nohead dt 2 lc rgb "
            "'#e69f00'\n"
            "set label 'Y_t bias floor (perturbed)' at graph 0.02, first {0:.4g} offset 0,0.6 font "
            "',8' tc rgb '#e69f00'\n"
            "set arrow from graph 0, first {1:.4g} to graph 1, first {1:.4g} nohead dt 2 lc rgb "
            "'#c8b400'\n"
            "set label 'P(y) bias floor (perturbed)' at graph 0.02, first {1:.4g} offset 0,0.6 "
            "font ',8' tc rgb '#c8b400'\n",
            r.b_tip, r.b_prof);
    const std::size_t plot_at = gp.find("plot '");
    write_file_atomic(out / "tradeoff.gp",
                      gp.substr(0, plot_at) + floor_lines + gp.substr(plot_at));
    // Relative paths: `cd DIR && gnuplot tradeoff.gp` redraws it wherever the folder is copied.
    const int rc = run_gnuplot_in(out);
    if (rc != 0)
      std::fprintf(stderr, "aerofrac tradeoff: gnuplot failed (exit %d); the table is written\n",
                   rc);
    std::fputs(md.c_str(), stdout);
    // A setting that failed is missing from the table: said above, and the exit code says it.
    exit_code = rows.empty() || any_failed ? 1 : 0;
  });
}

}  // namespace af::app
