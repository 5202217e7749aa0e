// aerofrac tradeoff [SCENE]: speed against accuracy, measured (issue E item 2). Runs a reference
// at a converged setting, a finer check of it, and a ladder of cheaper settings of the same
// scene; compares each with the reference in Y_t(t), the pressure field and the solid fraction at
// the output times, and the gas mass balance (analysis/field_compare.hpp); writes tradeoff.csv,
// tradeoff.md, tradeoff.png and tradeoff.pdf.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "analysis/field_compare.hpp"
#include "analysis/gnuplot.hpp"
#include "analysis/run_summary.hpp"
#include "app/commands.hpp"
#include "app/run_loop.hpp"
#include "core/parallel.hpp"
#include "io/atomic_file.hpp"
#include "io/run_folder.hpp"
#include "scene/presets.hpp"
#include "scene/scene_parser.hpp"
#include "setup/setup.hpp"

namespace af::app {
namespace fs = std::filesystem;
namespace {

using analysis::RunFields;

// One setting of the ladder: scene keys, and at most one change that depends on the base scene
// (its grain diameter d or kernel width W) or is not a scene key at all.
struct Rung {
  enum class Change {
    none,
    perturb,       // every grain moved by factor x d at t = 0 (RunOptions::perturb)
    preset,        // a speed/accuracy preset, applied before the tradeoff's own keys
    diameter,      // grains.diameter = factor x d
    dx_of_kernel,  // gas.dx = W / factor
    kernel_width,  // gas.kernel_width = factor x d
  };
  std::string name, what;
  std::vector<std::string> keys = {};  // as for --set
  Change change = Change::none;
  double factor = 0.0;
  std::string preset = {};
};

// What one run of a rung is: the scene keys in the order they apply, and the perturbation.
struct RungSettings {
  std::vector<std::string> sets;
  double perturb = 0.0;  // m
};

RungSettings resolve(const Rung& rung, const std::vector<std::string>& base, const SceneDef& s0) {
  RungSettings r;
  r.sets = base;
  // Before the base keys, so that the user's --set still wins over the preset.
  if (rung.change == Rung::Change::preset)
    for (const auto& p : preset_overrides(rung.preset)) r.sets.insert(r.sets.begin(), p);
  r.sets.insert(r.sets.end(), rung.keys.begin(), rung.keys.end());
  const double w0 = resolve_scene(s0).gas.kernel_width, d0 = s0.grains.diameter;
  switch (rung.change) {
    case Rung::Change::perturb:
      r.perturb = rung.factor * d0;
      break;
    case Rung::Change::diameter:
      r.sets.push_back(fmt::format("grains.diameter={:.9g}", rung.factor * d0));
      break;
    case Rung::Change::dx_of_kernel:
      r.sets.push_back(fmt::format("gas.dx={:.9g}", w0 / rung.factor));
      break;
    case Rung::Change::kernel_width:
      r.sets.push_back(fmt::format("gas.kernel_width={:.9g}", rung.factor * d0));
      break;
    case Rung::Change::none:
    case Rung::Change::preset:
      break;
  }
  return r;
}

std::vector<Rung> ladder() {
  using C = Rung::Change;
  const std::string n20 = "grains.steps_per_contact=20";
  return {
      {"reference",
       "n = 40 steps per contact, explicit gas every step",
       {"grains.steps_per_contact=40"}},
      {"finer", "n = 80 (convergence check of the reference)", {"grains.steps_per_contact=80"}},
      {"perturbed",
       "the reference, every grain moved by 1e-9 d at t = 0 (the chaos floor)",
       {"grains.steps_per_contact=40"},
       C::perturb,
       1e-9},
      {"n20", "n = 20 (the default)", {n20}},
      {"n10", "n = 10", {"grains.steps_per_contact=10"}},
      {"n5", "n = 5", {"grains.steps_per_contact=5"}},
      {"gas_every_5", "n = 20, gas every 5 grain steps", {n20, "gas.update_interval=5"}},
      {"gas_every_20", "n = 20, gas every 20 grain steps", {n20, "gas.update_interval=20"}},
      {"implicit", "n = 20, implicit gas (theta = 1)", {n20, "gas.solver=\"implicit\""}},
      {"implicit_every_10",
       "n = 20, implicit gas every 10 steps",
       {n20, "gas.solver=\"implicit\"", "gas.update_interval=10"}},
      {"skin_0.5", "n = 20, Verlet skin 0.5 d", {n20, "grains.skin=0.5"}},
      {"frames_256", "n = 20, frames 256 px", {n20, "render.long_side_px=256"}},
      {"grains_x2",
       "n = 20, grains 2x the diameter (1/4 as many; dx = 3 d follows)",
       {n20},
       C::diameter,
       2},
      // The mesh and the averaging kernel (issue I). A grid coarser than the kernel is refused
      // (the cloud-in-cell deposit alone averages over dx), so the mesh rungs only refine.
      {"dx_half",
       "n = 20, gas grid dx = W/2 at the same kernel W = 3 d",
       {n20},
       C::dx_of_kernel,
       2},
      {"dx_third",
       "n = 20, gas grid dx = W/3 at the same kernel W = 3 d",
       {n20},
       C::dx_of_kernel,
       3},
      {"kernel_2d", "n = 20, kernel W = 2 d (and dx = W)", {n20}, C::kernel_width, 2},
      {"kernel_5d", "n = 20, kernel W = 5 d (and dx = W)", {n20}, C::kernel_width, 5},
      {"preset_preview", "the preview preset", {}, C::preset, 0, "preview"},
      {"preset_standard", "the standard preset", {}, C::preset, 0, "standard"},
  };
}

std::vector<std::string> rung_names() {
  std::vector<std::string> names;
  for (const Rung& r : ladder()) names.push_back(r.name);
  return names;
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

std::string fmt_e(double v) {
  return std::isnan(v) ? "-" : fmt::format("{:.3g}", v);
}

struct Args {
  std::string scene, out = "runs/tradeoff";
  std::vector<std::string> sets, only;
  double size = 0, end_time = 0;
  int threads = 0;
  int seeds = 1;
  bool replot = false;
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

// One tradeoff: the base scene, the seeds, the reference runs and their ensemble means.
class Tradeoff {
 public:
  explicit Tradeoff(const Args& a) : a_(a), out_(a.out) {}
  int run();  // the exit code

 private:
  bool setup();         // false: bad input, said, exit 2
  bool lock_folders();  // likewise
  bool wanted(const Rung& rung) const {
    return a_.only.empty() || rung.name == "reference" ||
           std::find(a_.only.begin(), a_.only.end(), rung.name) != a_.only.end();
  }
  std::string run_name(const Rung& rung, std::size_t si) const {
    return a_.seeds > 1 ? fmt::format("{}-s{}", rung.name, seeds_[si]) : rung.name;
  }
  std::optional<Row> run_rung(const Rung& rung);
  std::optional<RunFields> run_one(const Rung& rung, std::size_t si, Row& r);
  void write_report(const std::vector<Row>& rows) const;

  const Args& a_;
  fs::path out_;
  std::optional<fs::path> file_;
  std::vector<std::string> base_;
  SceneDef s0_;
  int outputs_ = 0;
  std::vector<std::uint64_t> seeds_;
  std::vector<std::unique_ptr<RunFolderLock>> locks_;
  std::vector<RunFields> ref_runs_;  // the reference of each seed
  // The reference's ensemble means, made once with its rung: the bias of every rung is against
  // them.
  std::vector<double> ref_tip_mean_, ref_prof_mean_;
};

bool Tradeoff::setup() {
  base_ = a_.sets;
  if (a_.size > 0)
    base_.push_back(fmt::format("cell.width={:.9g}", a_.size)),
        base_.push_back(fmt::format("cell.length={:.9g}", a_.size));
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
  RungSettings rs = resolve(rung, base_, s0_);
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

void accumulate(std::vector<double>& sum, const std::vector<double>& v, std::size_t n) {
  if (sum.empty()) sum.assign(v.size(), 0.0);
  for (std::size_t i = 0; i < v.size() && i < sum.size(); ++i) sum[i] += v[i] / n;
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
      accumulate(ref_tip_mean_, ref.metrics.tip_y, n),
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

const Row* find_row(const std::vector<Row>& rows, const std::string& name) {
  for (const Row& r : rows)
    if (r.rung.name == name) return &r;
  return nullptr;
}

// Is the reference converged? A step finer must change it by much less than the cheapest
// setting's error. Pointwise, every setting (a step finer too) is as far as a rounding-size
// perturbation: the chaos floor; the seed-ensemble bias is what can show convergence.
std::string convergence_text(const std::vector<Row>& rows, double ref_wall) {
  const Row* finer = find_row(rows, "finer");
  const Row* floor_run = find_row(rows, "perturbed");
  const Row* cheapest = nullptr;
  for (const Row& r : rows)
    if (r.rung.name != "reference" && r.rung.name != "finer" && r.rung.name != "perturbed" &&
        (!cheapest || r.wall < cheapest->wall))
      cheapest = &r;
  if (!finer || !cheapest) return {};
  std::string md = fmt::format(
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
  return md + "\n";
}

// One point of the plot, as tradeoff.dat holds it: the plot is drawn from that file alone, so
// `aerofrac tradeoff --replot --out DIR` can draw it again where the runs are gone.
struct PlotPoint {
  std::string name;
  double wall = 0, e_tip = 0, e_p = 0, b_tip = 0, b_prof = 0;
};

std::string plot_data(const std::vector<PlotPoint>& points, double ref_wall, std::size_t seeds) {
  std::string dat = fmt::format(
      "# wall_s err_tip err_pressure setting bias_tip bias_profile (errors floored at 1e-6); "
      "reference_wall_s {:.6g} seeds {}\n",
      ref_wall, seeds);
  for (const PlotPoint& q : points)
    dat += fmt::format("{:.4g} {:.4g} {:.4g} {} {:.4g} {:.4g}\n", q.wall, q.e_tip, q.e_p, q.name,
                       q.b_tip, q.b_prof);
  return dat;
}

// tradeoff.gp: the errors against the wall time, with the chaos floor of the ensemble means as
// dashed lines (bias below them is not resolved). The settings are numbered on the plot and named
// in a list beside the key: their names, written at the points, overlapped where several settings
// cost the same. The axes end a little past the data. Relative paths: `cd DIR && gnuplot
// tradeoff.gp` redraws it wherever the folder is copied.
std::string plot_script(const std::vector<PlotPoint>& points, double ref_wall, std::size_t seeds) {
  double w_lo = ref_wall, w_hi = ref_wall, e_lo = 1.0, e_hi = 1e-6;
  for (const PlotPoint& q : points) {
    w_lo = std::min(w_lo, q.wall);
    w_hi = std::max(w_hi, q.wall);
    for (double e : {q.e_tip, q.e_p, q.b_tip, q.b_prof}) {
      e_lo = std::min(e_lo, e);
      e_hi = std::max(e_hi, e);
    }
  }
  if (e_hi < e_lo) e_lo = 1e-3, e_hi = 1.0;
  std::string gp =
      "# tradeoff.gp, written by `aerofrac tradeoff`: `gnuplot tradeoff.gp` draws tradeoff.png,\n"
      "# `gnuplot -e \"format='pdf'\" tradeoff.gp` tradeoff.pdf.\n" +
      analysis::format_terminals("1200,700", 12, "17cm,11cm", 8) +
      fmt::format(
          "set output 'tradeoff.' . format\nset logscale xy\n"
          "set xrange [{:.4g}:{:.4g}]\nset yrange [{:.4g}:{:.4g}]\n"
          "set xlabel 'wall time (s; the reference: {:.1f} s)'\n"
          "set ylabel 'error against the reference (relative L2)'\n"
          "set rmargin at screen 0.70\n"
          "set key at screen 0.72, screen 0.97 left top Left reverse\nset grid\n",
          w_lo / 1.15, w_hi * 1.15, e_lo / 1.4, e_hi * 1.4, ref_wall);
  // Log-spaced tics that name the range (gnuplot names only the decades).
  std::string tics;
  for (double decade = std::pow(10.0, std::floor(std::log10(w_lo / 1.15))); decade < w_hi * 1.15;
       decade *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade >= w_lo / 1.15 && m * decade <= w_hi * 1.15)
        tics += fmt::format("{}'{:g}' {:g}", tics.empty() ? "" : ", ", m * decade, m * decade);
  if (!tics.empty()) gp += "set xtics (" + tics + ")\n";  // else gnuplot's own
  // Each point's number beside its Y_t error; points closer in wall time than a label's width
  // (2% of the log range) put theirs above and below by turns.
  std::vector<std::size_t> by_wall(points.size());
  for (std::size_t i = 0; i < by_wall.size(); ++i) by_wall[i] = i;
  std::sort(by_wall.begin(), by_wall.end(),
            [&](std::size_t a, std::size_t b) { return points[a].wall < points[b].wall; });
  const double close = 0.02 * std::log(w_hi / w_lo + 1e-300);
  int level = 0;
  for (std::size_t k = 0; k < by_wall.size(); ++k) {
    const PlotPoint& q = points[by_wall[k]];
    level = k > 0 && std::log(q.wall / points[by_wall[k - 1]].wall) < close ? level + 1 : 0;
    // Alone: the number to the right of its point. In a cluster: above and below by turns.
    const bool alone = level == 0 && (k + 1 == by_wall.size() ||
                                      std::log(points[by_wall[k + 1]].wall / q.wall) >= close);
    const double up = level % 2 == 0 ? 0.9 : -0.9;
    gp += alone ? fmt::format(
                      "set label '{}' at first {:.4g}, first {:.4g} left offset 0.8,0 "
                      "font ',8'\n",
                      by_wall[k] + 1, q.wall, q.e_tip)
                : fmt::format(
                      "set label '{}' at first {:.4g}, first {:.4g} center offset 0,{:.1f} "
                      "font ',8'\n",
                      by_wall[k] + 1, q.wall, q.e_tip, up);
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    gp += fmt::format("set label '{:>2}  {}' at screen 0.73, screen {:.4f} font ',9' noenhanced\n",
                      i + 1, points[i].name, 0.74 - 0.034 * static_cast<double>(i));
  for (const PlotPoint& q : points)
    if (q.name == "perturbed" && seeds > 1)
      gp += fmt::format(
          "set arrow from graph 0, first {0:.4g} to graph 1, first {0:.4g} nohead dt 2 lc rgb "
          "'#e69f00'\n"
          "set label 'Y_{{t}} bias floor (perturbed)' at graph 0.02, first {0:.4g} offset 0,0.6 "
          "font ',8' tc rgb '#e69f00'\n"
          "set arrow from graph 0, first {1:.4g} to graph 1, first {1:.4g} nohead dt 2 lc rgb "
          "'#c8b400'\n"
          "set label 'P(y) bias floor (perturbed)' at graph 0.02, first {1:.4g} offset 0,0.6 "
          "font ',8' tc rgb '#c8b400'\n",
          q.b_tip, q.b_prof);
  gp +=
      "plot 'tradeoff.dat' u 1:2 w p pt 7 ps 1.5 lc rgb '#9400d3' "
      "t '{/:Italic Y}_{t}({/:Italic t}) error', "
      "'' u 1:3 w p pt 5 ps 1.2 lc rgb '#009e73' t 'pressure field error', "
      "'' u 1:5 w p pt 6 ps 1.5 lc rgb '#e69f00' "
      "t '{/:Italic Y}_{t}({/:Italic t}) bias (seed ensemble)', "
      "'' u 1:6 w p pt 4 ps 1.2 lc rgb '#c8b400' "
      "t '{/:Italic P}({/:Italic y}) bias (seed ensemble)'\n";
  return gp;
}

bool draw_plot(const fs::path& dir) {
  const std::string gnuplot = analysis::find_program("gnuplot");
  if (gnuplot.empty()) {
    std::fprintf(stderr, "aerofrac tradeoff: gnuplot not found; the table is written\n");
    return false;
  }
  bool ok = true;
  for (const char* format : {"png", "pdf"})
    if (const int rc = analysis::run_gnuplot(
            gnuplot, dir, {"-e", std::string("format='") + format + "'", "tradeoff.gp"});
        rc != 0) {
      std::fprintf(stderr,
                   "aerofrac tradeoff: gnuplot failed on the %s (exit %d); the table is written\n",
                   format, rc);
      ok = false;
    }
  return ok;
}

// tradeoff.dat read back: its points, the reference's wall time and the seeds. The plot is always
// drawn from this (a run's own plot too), so --replot gives the same script as the run.
struct PlotData {
  std::vector<PlotPoint> points;
  double ref_wall = 0;
  unsigned long long seeds = 0;
};

// The parsed data, or an error naming the line (empty on success).
std::string parse_plot_data(const std::string& text, const std::string& where, PlotData* out) {
  PlotData d;
  int line = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string row = text.substr(at, end - at);
    at = end + 1;
    ++line;
    if (row.empty()) continue;
    if (row[0] == '#') {
      const auto k = row.find("reference_wall_s ");
      if (k != std::string::npos && std::sscanf(row.c_str() + k, "reference_wall_s %lf seeds %llu",
                                                &d.ref_wall, &d.seeds) != 2)
        d.ref_wall = 0;
      continue;
    }
    PlotPoint q;
    char name[256];
    if (std::sscanf(row.c_str(), "%lf %lf %lf %255s %lf %lf", &q.wall, &q.e_tip, &q.e_p, name,
                    &q.b_tip, &q.b_prof) != 6)
      return fmt::format(
          "{}:{}: not a row of six fields (wall_s err_tip err_pressure setting bias_tip "
          "bias_profile)",
          where, line);
    q.name = name;
    d.points.push_back(q);
  }
  if (d.ref_wall <= 0)
    return where +
           ": no '# ... reference_wall_s W seeds N' line (a tradeoff.dat of an older aerofrac)";
  *out = std::move(d);
  return {};
}

// --replot: tradeoff.gp and the plots again from DIR/tradeoff.dat (the runs may be gone).
int replot(const fs::path& dir) {
  const fs::path dat_path = dir / "tradeoff.dat";
  std::ifstream in(dat_path);
  if (!in) {
    std::fprintf(stderr,
                 "aerofrac tradeoff: %s: cannot read it (--replot needs a tradeoff's folder)\n",
                 dat_path.string().c_str());
    return 2;
  }
  std::ostringstream text;
  text << in.rdbuf();
  PlotData d;
  if (const std::string err = parse_plot_data(text.str(), dat_path.string(), &d); !err.empty()) {
    std::fprintf(stderr, "aerofrac tradeoff: %s\n", err.c_str());
    return 2;
  }
  write_file_atomic(dir / "tradeoff.gp", plot_script(d.points, d.ref_wall, d.seeds));
  return draw_plot(dir) ? 0 : 1;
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

}  // namespace

void register_tradeoff_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "tradeoff", "Speed against accuracy: a reference and a ladder of cheaper settings");
  auto a = std::make_shared<Args>();
  cmd->add_option("scene", a->scene, "Scene file (TOML; default: the built-in default scene)");
  cmd->add_option("--set", a->sets, "Override a scene key for every setting")->take_all();
  cmd->add_option("--out", a->out,
                  "Output folder (tradeoff.csv, tradeoff.md, tradeoff.png and .pdf, runs/)");
  cmd->add_option("--size", a->size, "Cell width and length, m (a reduced scene: fewer grains)")
      ->check(positive_finite());
  cmd->add_option("--end-time", a->end_time, "Simulated time, s")->check(positive_finite());
  cmd->add_option("--threads", a->threads, "OpenMP threads per run")
      ->check(CLI::Range(1, af::kMaxThreads));
  cmd->add_option(
         "--seeds", a->seeds,
         "Packings per setting (run.seed = 1..N, each against the reference of its seed); the bias "
         "columns need N >= 2")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--only", a->only, "Run only these settings (names from the table)")
      ->take_all()
      ->check(CLI::IsMember(rung_names()));
  cmd->add_flag("--replot", a->replot,
                "Draw tradeoff.gp, .png and .pdf again from --out's tradeoff.dat, running nothing");
  cmd->callback([a, &exit_code] { exit_code = a->replot ? replot(a->out) : Tradeoff(*a).run(); });
}

}  // namespace af::app
