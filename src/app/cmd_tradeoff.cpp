// aerofrac tradeoff [SCENE]: speed against accuracy, measured (issue E item 2). Runs a reference
// at a converged setting, a finer check of it, and a ladder of cheaper settings of the same
// scene; compares each with the reference in Y_t(t), the pressure field and the solid fraction at
// the output times, and the gas mass balance; writes tradeoff.csv, tradeoff.md and tradeoff.png.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "app/commands.hpp"
#include "app/run_loop.hpp"
#include "io/atomic_file.hpp"
#include "scene/scene_parser.hpp"
#include "scene/presets.hpp"

namespace af::app {
namespace fs = std::filesystem;
namespace {

struct Grid {
  int nx = 0, ny = 0;
  std::vector<double> v;  // row-major (ny, nx), row 0 at the inlet
  bool empty() const { return v.empty(); }
  // Bilinear sample at the fractional position (fx, fy) in [0, 1] of the cell.
  double at(double fx, double fy) const {
    const double x = std::clamp(fx * nx - 0.5, 0.0, nx - 1.0), y = std::clamp(fy * ny - 0.5, 0.0, ny - 1.0);
    const int i = std::min(static_cast<int>(x), nx - 2 < 0 ? 0 : nx - 2);
    const int j = std::min(static_cast<int>(y), ny - 2 < 0 ? 0 : ny - 2);
    const double ax = nx > 1 ? x - i : 0.0, ay = ny > 1 ? y - j : 0.0;
    auto g = [&](int a, int b) { return v[static_cast<std::size_t>(std::min(b, ny - 1)) * nx + std::min(a, nx - 1)]; };
    return (1 - ay) * ((1 - ax) * g(i, j) + ax * g(i + 1, j)) + ay * ((1 - ax) * g(i, j + 1) + ax * g(i + 1, j + 1));
  }
};

Grid read_npy(const fs::path& p) {
  Grid g;
  std::ifstream f(p, std::ios::binary);
  if (!f) return g;
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (s.size() < 10 || s.compare(1, 5, "NUMPY") != 0) return g;
  std::size_t hlen, off;
  if (s[6] == 1) hlen = static_cast<unsigned char>(s[8]) | (static_cast<unsigned char>(s[9]) << 8), off = 10;
  else hlen = static_cast<unsigned char>(s[8]) | (static_cast<unsigned char>(s[9]) << 8) |
              (static_cast<std::size_t>(static_cast<unsigned char>(s[10])) << 16), off = 12;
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
  auto col = [&](const char* n) { return static_cast<int>(std::find(head.begin(), head.end(), n) - head.begin()); };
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

struct Row {
  Rung rung;
  double wall = 0, gsps = 0, grains = 0, steps = 0;
  double e_tip = NAN, e_p = NAN, e_rho = NAN, balance = NAN;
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

// Errors of the run in `dir` against the reference run in `ref`.
void compare(Row& r, const fs::path& dir, const fs::path& ref, int outputs) {
  const Metrics a = read_metrics(dir / "metrics.csv"), b = read_metrics(ref / "metrics.csv");
  double num = 0, den = 0;
  for (std::size_t i = 0; i < b.t.size(); ++i) {
    const double d = interp(a.t, a.tip, b.t[i]) - b.tip[i];
    num += d * d, den += b.tip[i] * b.tip[i];
  }
  r.e_tip = den > 0 ? std::sqrt(num / den) : (num > 0 ? INFINITY : 0.0);
  r.balance = 0;
  for (double v : a.balance) r.balance = std::max(r.balance, std::abs(v));
  // Fields at every output time, sampled on the reference grid. The pressure error is on P - P0.
  double pn = 0, pd = 0, rn = 0, rd = 0;
  const double p0 = 0.0;
  for (int k = 0; k < outputs; ++k) {
    const std::string idx = fmt::format("{:05d}", k);
    const Grid pa = read_npy(dir / "fields" / ("pressure_" + idx + ".npy"));
    const Grid pb = read_npy(ref / "fields" / ("pressure_" + idx + ".npy"));
    const Grid sa = read_npy(dir / "fields" / ("solid_fraction_" + idx + ".npy"));
    const Grid sb = read_npy(ref / "fields" / ("solid_fraction_" + idx + ".npy"));
    if (pa.empty() || pb.empty() || sa.empty() || sb.empty()) continue;
    const double base = pb.v[static_cast<std::size_t>(pb.ny - 1) * pb.nx];  // outlet row ~ P0
    (void)p0;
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
  r.e_p = pd > 0 ? std::sqrt(pn / pd) : NAN;
  r.e_rho = rd > 0 ? rn / rd : NAN;
}

std::vector<Rung> ladder() {
  return {
      {"reference", "n = 40 steps per contact, explicit gas every step", {"grains.steps_per_contact=40"}},
      {"finer", "n = 80 (convergence check of the reference)", {"grains.steps_per_contact=80"}},
      {"n20", "n = 20 (the default)", {"grains.steps_per_contact=20"}},
      {"n10", "n = 10", {"grains.steps_per_contact=10"}},
      {"n5", "n = 5", {"grains.steps_per_contact=5"}},
      {"gas_every_5", "n = 20, gas every 5 grain steps", {"grains.steps_per_contact=20", "gas.update_interval=5"}},
      {"gas_every_20", "n = 20, gas every 20 grain steps", {"grains.steps_per_contact=20", "gas.update_interval=20"}},
      {"implicit", "n = 20, implicit gas (theta = 1)", {"grains.steps_per_contact=20", "gas.solver=\"implicit\""}},
      {"implicit_every_10", "n = 20, implicit gas every 10 steps", {"grains.steps_per_contact=20", "gas.solver=\"implicit\"", "gas.update_interval=10"}},
      {"skin_0.5", "n = 20, Verlet skin 0.5 d", {"grains.steps_per_contact=20", "grains.skin=0.5"}},
      {"frames_256", "n = 20, frames 256 px", {"grains.steps_per_contact=20", "render.long_side_px=256"}},
      {"grains_x2", "n = 20, grains 2x the diameter (1/4 as many; dx = 3 d follows)", {"grains.steps_per_contact=20", "grains.diameter=DIAM2"}},
      {"preset_preview", "the preview preset", {"PRESET=preview"}},
      {"preset_standard", "the standard preset", {"PRESET=standard"}},
  };
}

std::string fmt_e(double v) { return std::isnan(v) ? "-" : fmt::format("{:.3g}", v); }

}  // namespace

void register_tradeoff_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("tradeoff", "Speed against accuracy: a reference and a ladder of cheaper settings");
  struct Args {
    std::string scene, out = "runs/tradeoff";
    std::vector<std::string> sets, only;
    double size = 0, end_time = 0;
    int threads = 0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "Scene file (TOML; default: the built-in default scene)");
  cmd->add_option("--set", a->sets, "Override a scene key for every setting")->take_all();
  cmd->add_option("--out", a->out, "Output folder (tradeoff.csv, tradeoff.md, tradeoff.png, runs/)");
  cmd->add_option("--size", a->size, "Cell width and length, m (a reduced scene: fewer grains)");
  cmd->add_option("--end-time", a->end_time, "Simulated time, s");
  cmd->add_option("--threads", a->threads, "OpenMP threads per run")->check(CLI::Range(1, 1024));
  cmd->add_option("--only", a->only, "Run only these settings (names from the table)")->take_all();
  cmd->callback([a, &exit_code] {
    std::vector<std::string> base = a->sets;
    if (a->size > 0) base.push_back(fmt::format("cell.width={:.9g}", a->size)), base.push_back(fmt::format("cell.length={:.9g}", a->size));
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
    fs::create_directories(out / "runs");
    std::vector<Row> rows;
    for (const Rung& rung : ladder()) {
      if (!a->only.empty() && rung.name != "reference" &&
          std::find(a->only.begin(), a->only.end(), rung.name) == a->only.end())
        continue;
      std::vector<std::string> sets = base;
      for (std::string kv : rung.sets) {
        if (kv.rfind("PRESET=", 0) == 0) {
          for (const auto& p : preset_overrides(kv.substr(7))) sets.insert(sets.begin(), p);
          continue;
        }
        if (kv == "grains.diameter=DIAM2") kv = fmt::format("grains.diameter={:.9g}", 2 * s0.grains.diameter);
        sets.push_back(kv);
      }
      Row r;
      r.rung = rung;
      const fs::path dir = out / "runs" / rung.name;
      std::error_code ec;
      fs::remove_all(dir, ec);
      try {
        const SceneDef sc = load_scene(file, sets);
        RunOptions opt;
        opt.out_dir = dir, opt.threads = a->threads, opt.dump_fields = true, opt.progress = false, opt.quiet = true;
        std::printf("aerofrac tradeoff: %-18s %s ...\n", rung.name.c_str(), rung.what.c_str());
        std::fflush(stdout);
        const RunResult res = run_scene(sc, opt);
        r.wall = res.wall_s, r.steps = res.steps;
        r.gsps = json_number(dir / "summary.json", "grain_steps_per_s");
        r.grains = json_number(dir / "summary.json", "grains");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "aerofrac tradeoff: %s failed: %s\n", rung.name.c_str(), e.what());
        continue;
      }
      compare(r, dir, out / "runs" / "reference", outputs);
      std::printf("  wall %.1f s, %.3g grain-steps/s, error Y_t %s, P %s, rho_s %s, balance %s\n", r.wall,
                  r.gsps, fmt_e(r.e_tip).c_str(), fmt_e(r.e_p).c_str(), fmt_e(r.e_rho).c_str(), fmt_e(r.balance).c_str());
      std::fflush(stdout);
      rows.push_back(r);
    }
    std::string csv = "setting,description,grains,steps,wall_s,grain_steps_per_s,speedup,err_tip_l2,err_pressure_l2,err_solid_fraction_l1,mass_balance_max\n";
    const double ref_wall = rows.empty() ? 1.0 : rows.front().wall;
    std::string md = fmt::format(
        "Scene: {}, cell {:.3g} x {:.3g} m, {:.3g} s simulated, P_I = {:.3g} Pa. Errors against `reference`; "
        "speed-up = reference wall time / wall time.\n\n"
        "| setting | what | grains | wall s | grain-steps/s | speed-up | Y_t err (L2) | P err (L2) | rho_s err (L1) | mass balance |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n",
        a->scene.empty() ? "default" : a->scene, s0.cell.width, s0.cell.length, s0.run.end_time, s0.gas.injection_pressure);
    std::string dat;
    for (const Row& r : rows) {
      csv += fmt::format("{},\"{}\",{:.0f},{:.0f},{:.3f},{:.4g},{:.3g},{:.4g},{:.4g},{:.4g},{:.3g}\n", r.rung.name, r.rung.what,
                         r.grains, r.steps, r.wall, r.gsps, ref_wall / r.wall, r.e_tip, r.e_p, r.e_rho, r.balance);
      md += fmt::format("| `{}` | {} | {:.0f} | {:.1f} | {:.3g} | {:.2f} | {} | {} | {} | {} |\n", r.rung.name, r.rung.what,
                        r.grains, r.wall, r.gsps, ref_wall / r.wall, fmt_e(r.e_tip), fmt_e(r.e_p), fmt_e(r.e_rho), fmt_e(r.balance));
      if (r.rung.name != "reference")
        dat += fmt::format("{:.4g} {:.4g} {:.4g} {}\n", r.wall, std::max(r.e_tip, 1e-6), std::max(r.e_p, 1e-6), r.rung.name);
    }
    write_file_atomic(out / "tradeoff.csv", csv);
    write_file_atomic(out / "tradeoff.md", md);
    write_file_atomic(out / "tradeoff.dat", dat);
    const std::string gp = fmt::format(
        "set terminal pngcairo size 1000,700\nset output 'tradeoff.png'\nset logscale xy\n"
        "set xlabel 'wall time (s)'\nset ylabel 'error against the reference (relative L2)'\n"
        "set title 'aerofrac tradeoff: error against time (reference wall {1:.1f} s)'\nset key top right\nset grid\n"
        "plot 'tradeoff.dat' u 1:2 w p pt 7 ps 1.5 t 'Y_t(t)', '' u 1:2:4 w labels offset 0,1 font ',8' noenhanced notitle, "
        "'' u 1:3 w p pt 5 ps 1.2 t 'pressure field'\n",
        out.string(), ref_wall);
    write_file_atomic(out / "tradeoff.gp", gp);
    // Relative paths: `cd DIR && gnuplot tradeoff.gp` redraws it wherever the folder is copied.
    const int rc = std::system(("cd '" + out.string() + "' && /usr/bin/gnuplot tradeoff.gp").c_str());
    if (rc != 0) std::fprintf(stderr, "aerofrac tradeoff: gnuplot failed (exit %d); the table is written\n", rc);
    std::fputs(md.c_str(), stdout);
    exit_code = rows.empty() ? 1 : 0;
  });
}

}  // namespace af::app
