#include "tradeoff/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/run_summary.hpp"
#include "io/atomic_file.hpp"
#include "run/run_scene.hpp"
#include "scene/scene_parser.hpp"

namespace af::tradeoff {
namespace fs = std::filesystem;
using run::run_scene;
using run::RunOptions;
using run::RunResult;
namespace {

void accumulate(std::vector<double>& sum, const std::vector<double>& v, std::size_t n) {
  if (sum.empty()) sum.assign(v.size(), 0.0);
  for (std::size_t i = 0; i < v.size() && i < sum.size(); ++i) sum[i] += v[i] / n;
}

}  // namespace

bool Tradeoff::setup() {
  base_ = a_.sets;
  if (a_.size > 0) {
    // A radial cell's box follows its radius: --size is its diameter.
    bool radial = false;
    try {
      const std::optional<fs::path> f =
          a_.scene.empty() ? file_ : std::optional<fs::path>(a_.scene);
      radial = load_scene(f, a_.sets).cell.shape == "radial";
    } catch (const SceneError&) {
      // reported below, with the size's keys
    }
    if (radial) {
      base_.push_back(fmt::format("cell.radius={:.9g}", 0.5 * a_.size));
    } else {
      base_.push_back(fmt::format("cell.width={:.9g}", a_.size));
      base_.push_back(fmt::format("cell.length={:.9g}", a_.size));
    }
  }
  if (a_.end_time > 0) {
    base_.push_back(fmt::format("run.end_time={:.9g}", a_.end_time));
    base_.push_back(fmt::format("run.output_interval={:.9g}", a_.end_time / 10));
  }
  base_.push_back("render.movie=false");
  if (!a_.scene.empty()) file_ = a_.scene;
  try {
    s0_ = load_scene(file_, base_);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    return false;
  }
  outputs_ = static_cast<int>(std::lround(s0_.run.end_time / s0_.run.output_interval)) + 1;
  std::error_code out_ec;
  if (fs::exists(out_, out_ec) && !fs::is_directory(out_, out_ec)) {
    std::fprintf(stderr, "aerofrac: --out %s: exists and is not a folder; give a folder\n",
                 out_.c_str());
    return false;
  }
  fs::create_directories(out_ / "runs");
  for (int k = 1; k <= a_.seeds; ++k)
    seeds_.push_back(a_.seeds == 1 ? s0_.run.seed : static_cast<std::uint64_t>(k));
  return true;
}

// Every run folder is locked for the whole tradeoff (one writer at a time) and is rerun after
// removing only the files a run writes: a folder holding anything else is refused up front
// (exit 2), before anything runs or is removed.
bool Tradeoff::lock_folders() {
  const std::string refuse =
      "aerofrac deletes nothing it did not write: move it away or choose another --out";
  try {
    for (const Rung& rung : ladder()) {
      if (!wanted(rung)) continue;
      for (std::size_t si = 0; si < seeds_.size(); ++si) {
        const fs::path dir = out_ / "runs" / run_name(rung, si);
        std::error_code ec;
        const bool existed = fs::exists(fs::symlink_status(dir, ec));
        if (existed && !fs::is_directory(fs::symlink_status(dir, ec)))
          throw RunFolderError(dir.string() + ": exists and is not a folder (or is a link); " +
                               refuse);
        fs::create_directories(dir);
        locks_.push_back(std::make_unique<RunFolderLock>(dir));
        const std::vector<std::string> foreign = foreign_files(dir);
        if (!foreign.empty())
          throw RunFolderError(dir.string() + ": holds " + (dir / foreign.front()).string() +
                               (foreign.size() > 1 ? fmt::format(" and {} more", foreign.size() - 1)
                                                   : std::string()) +
                               ", not a file a run writes; " + refuse);
      }
    }
  } catch (const RunFolderError& e) {
    std::fprintf(stderr, "aerofrac tradeoff: %s\n", e.what());
    return false;
  }
  return true;
}

// Runs seed si of the rung, adds its speed to r; its fields, or nullopt when it failed (said).
std::optional<RunFields> Tradeoff::run_one(const Rung& rung, std::size_t si, Row& r) {
  RungSettings rs = resolve_rung(rung, base_, s0_);
  if (a_.seeds > 1) rs.sets.push_back(fmt::format("run.seed={}", seeds_[si]));
  const std::string name = run_name(rung, si);
  const fs::path dir = out_ / "runs" / name;
  const double n = static_cast<double>(seeds_.size());
  std::string error;
  try {
    // Under the lock taken above (run_scene shares it): only the files a run writes go.
    for (const std::string& f : remove_run_files(dir))
      std::printf("aerofrac tradeoff: %s: left %s (not a file a run writes)\n", name.c_str(),
                  f.c_str());
    const SceneDef sc = load_scene(file_, rs.sets);
    RunOptions opt;
    opt.out_dir = dir, opt.threads = a_.threads, opt.dump_fields = true,
    opt.progress = run::Progress::off, opt.quiet = true;
    opt.perturb = rs.perturb;
    std::printf("aerofrac tradeoff: %-22s %s ...\n", name.c_str(), rung.what.c_str());
    std::fflush(stdout);
    const RunResult res = run_scene(sc, opt);
    r.wall += res.wall_s, r.steps += res.steps;
    const auto summary = analysis::read_summary(dir, &error);
    if (!summary) throw std::runtime_error(error);
    r.gsps += summary->number("grain_steps_per_s").value_or(NAN) / n;
    r.grains += summary->number("grains").value_or(NAN) / n;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerofrac tradeoff: %s failed: %s\n", name.c_str(), e.what());
    return std::nullopt;
  }
  auto fields = analysis::read_run_fields(dir, outputs_, &error);
  if (!fields)
    std::fprintf(stderr, "aerofrac tradeoff: %s failed: %s\n", name.c_str(), error.c_str());
  return fields;
}

// The rung over every seed; nullopt when a run failed.
std::optional<Row> Tradeoff::run_rung(const Rung& rung) {
  Row r;
  r.rung = rung;
  r.balance = 0;
  const std::size_t n = seeds_.size();
  double e_tip = 0, e_p = 0, e_rho = 0;
  std::vector<double> tip_mean, prof_mean;
  for (std::size_t si = 0; si < n; ++si) {
    std::optional<RunFields> run = run_one(rung, si, r);
    if (!run) return std::nullopt;
    if (rung.name == "reference") ref_runs_.push_back(*run);
    const RunFields& ref = ref_runs_[si];
    const analysis::RunErrors e = analysis::compare_runs(*run, ref);
    e_tip += e.tip / n, e_p += e.pressure / n, e_rho += e.solid_fraction / n;
    r.balance = std::max(r.balance, e.balance);
    accumulate(tip_mean, analysis::tip_on(*run, ref), n);
    accumulate(prof_mean, analysis::profile_on(*run, ref), n);
    if (rung.name == "reference")
      accumulate(ref_tip_mean_, analysis::tip_of(ref.metrics), n),
          accumulate(ref_prof_mean_, analysis::profile_on(ref, ref), n);
  }
  r.wall /= n, r.steps /= n;
  r.e_tip = e_tip, r.e_p = e_p, r.e_rho = e_rho;
  r.b_tip = analysis::relative_l2(tip_mean, ref_tip_mean_);
  r.b_prof = analysis::relative_l2(prof_mean, ref_prof_mean_);
  std::printf(
      "  wall %.1f s, %.3g grain-steps/s, error Y_t %s, P %s, rho_s %s, balance %s; bias Y_t "
      "%s, P(y) %s\n",
      r.wall, r.gsps, fmt_e(r.e_tip).c_str(), fmt_e(r.e_p).c_str(), fmt_e(r.e_rho).c_str(),
      fmt_e(r.balance).c_str(), fmt_e(r.b_tip).c_str(), fmt_e(r.b_prof).c_str());
  std::fflush(stdout);
  return r;
}

int Tradeoff::run() {
  if (!setup() || !lock_folders()) return 2;
  bool any_failed = false;
  std::vector<Row> rows;
  for (const Rung& rung : ladder()) {
    if (!wanted(rung)) continue;
    std::optional<Row> r = run_rung(rung);
    if (!r) {
      any_failed = true;
      // Without the reference of every seed there is nothing to compare against.
      if (rung.name == "reference") break;
      continue;
    }
    rows.push_back(*r);
  }
  write_report(rows);
  // A setting that failed is missing from the table: said above, and the exit code says it.
  return rows.empty() || any_failed ? 1 : 0;
}

void Tradeoff::write_report(const std::vector<Row>& rows) const {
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
      a_.scene.empty() ? "default" : a_.scene, s0_.cell.width, s0_.cell.length, s0_.run.end_time,
      s0_.gas.injection_pressure, seeds_.size());
  std::vector<PlotPoint> points;
  for (const Row& r : rows) {
    csv += fmt::format(
        "{},\"{}\",{:.0f},{:.0f},{:.3f},{:.4g},{:.3g},{:.4g},{:.4g},{:.4g},{:.3g},{:.4g},{:.4g},{"
        "}\n",
        r.rung.name, r.rung.what, r.grains, r.steps, r.wall, r.gsps, ref_wall / r.wall, r.e_tip,
        r.e_p, r.e_rho, r.balance, r.b_tip, r.b_prof, seeds_.size());
    md += fmt::format(
        "| `{}` | {} | {:.0f} | {:.1f} | {:.3g} | {:.2f} | {} | {} | {} | {} | {} | {} |\n",
        r.rung.name, r.rung.what, r.grains, r.wall, r.gsps, ref_wall / r.wall, fmt_e(r.e_tip),
        fmt_e(r.e_p), fmt_e(r.e_rho), fmt_e(r.b_tip), fmt_e(r.b_prof), fmt_e(r.balance));
    if (r.rung.name != "reference")
      points.push_back({r.rung.name, r.wall, std::max(r.e_tip, 1e-6), std::max(r.e_p, 1e-6),
                        std::max(r.b_tip, 1e-6), std::max(r.b_prof, 1e-6)});
  }
  md += convergence_text(rows, ref_wall);
  write_file_atomic(out_ / "tradeoff.csv", csv);
  write_file_atomic(out_ / "tradeoff.md", md);
  const std::string dat = plot_data(points, ref_wall, seeds_.size());
  write_file_atomic(out_ / "tradeoff.dat", dat);
  PlotData d;
  if (parse_plot_data(dat, "tradeoff.dat", &d).empty()) {
    write_file_atomic(out_ / "tradeoff.gp", plot_script(d.points, d.ref_wall, d.seeds));
    draw_plot(out_);
  }
  std::fputs(md.c_str(), stdout);
}

}  // namespace af::tradeoff
