#include "analysis/radial_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "analysis/figure_files.hpp"
#include "analysis/radial_pattern.hpp"
#include "core/json_text.hpp"
#include "io/npy.hpp"

namespace af::analysis {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double key_number(const RunData& r, const std::string& key, double fallback) {
  for (const auto& [k, v] : r.keys)
    if (k == key) {
      try {
        return std::stod(v);
      } catch (const std::exception&) {
        return fallback;
      }
    }
  return fallback;
}

ordered_json number_or_null(double v) {
  return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr);
}

double last_finite(const std::vector<double>& v) {
  for (auto it = v.rbegin(); it != v.rend(); ++it)
    if (std::isfinite(*it)) return *it;
  return kNaN;
}

// R_t at time t (linear between rows), NaN outside the run.
double tip_at(const RunData& r, double t) {
  if (r.t.empty() || t < r.t.front() || t > r.t.back()) return kNaN;
  const auto it = std::lower_bound(r.t.begin(), r.t.end(), t);
  const auto k = static_cast<std::size_t>(it - r.t.begin());
  if (r.t[k] == t || k == 0) return r.tip_radius[k];
  const double w = (t - r.t[k - 1]) / (r.t[k] - r.t[k - 1]);
  return r.tip_radius[k - 1] + w * (r.tip_radius[k] - r.tip_radius[k - 1]);
}

// A log P_I axis over the runs' pressures, a factor 1.5 beyond them: gnuplot cannot size one
// from a single pressure.
std::string pressure_range(const std::vector<RunData>& runs) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const RunData& r : runs)
    if (r.injection_pressure > 0.0)
      lo = std::min(lo, r.injection_pressure), hi = std::max(hi, r.injection_pressure);
  if (!(hi > 0.0)) return "";
  return fmt::format("set xrange [{:.6g}:{:.6g}]\n", lo / 1.5e3, hi * 1.5 / 1e3);
}

// A curve per group of `csv` (group, P_I, x, mean, min, max, ...): the mean drawn `with`
// lines or steps over the band of the seeds' range.
std::string band_plot(const std::string& csv, const std::vector<std::string>& labels,
                      const std::string& with) {
  std::string gp = fmt::format("nsets = {}\n", labels.size());
  if (labels.empty()) return gp;
  gp += label_array(labels);
  gp += fmt::format(
      "plot for [g=0:nsets-1] \"{0}\" skip 1 using 3:(column(1)==g ? column(5) : NaN):"
      "(column(1)==g ? column(6) : NaN) \\\n"
      "       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \\\n"
      "     for [g=0:nsets-1] \"{0}\" skip 1 using 3:(column(1)==g ? column(4) : NaN) \\\n"
      "       with {1} lw 2 lc g+1 title label[g+1]\n",
      csv, with);
  return gp;
}

PlotOutcome tip_t_plot(const std::vector<RunGroup>& groups, const FiguresOptions& opt,
                       const std::string& gnuplot, std::ostream& log) {
  std::string csv = "group,P_I_Pa,t_ms,R_t_mm_mean,R_t_mm_min,R_t_mm_max,seeds\n";
  std::vector<std::string> labels;
  for (const RunGroup& g : groups) {
    const SeedStats s = seed_stats(g, Metric::tip_radius);
    if (s.t.empty()) continue;
    for (std::size_t i = 0; i < s.t.size(); ++i)
      csv += fmt::format("{},{:.10g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", labels.size(),
                         g.injection_pressure, s.t[i] * 1e3, s.mean[i] * 1e3, s.min[i] * 1e3,
                         s.max[i] * 1e3, s.seeds);
    labels.push_back(g.label + (s.seeds > 1 ? fmt::format(" ({} seeds)", s.seeds) : ""));
  }
  std::string gp = script_head("radial_tip_t",
                               "a block per group: t, the mean of R_t over its seeds and their\n"
                               "# range (band).");
  gp += "set autoscale xfix\nset xlabel \"{/:Italic t} (ms)\"\n";
  gp += "set ylabel \"{/:Italic R}_{t} (mm), from the hole's edge\"\n";
  gp += band_plot("radial_tip_t.csv", labels, "lines");
  return emit_plot(figure_record("radial1", "radial_tip_t",
                                 "R_t(t), the tip radius from the hole's edge: a curve per group, "
                                 "the mean over its seeds (band: their range)"),
                   csv, gp, !labels.empty(), opt, gnuplot, log);
}

PlotOutcome tip_pi_plot(const std::vector<RunData>& runs, double t_common,
                        const FiguresOptions& opt, const std::string& gnuplot, std::ostream& log) {
  std::string csv = "P_I_kPa,seed,R_t_mm_at_common_t,R_t_mm_final,t_final_ms\n";
  int points = 0;
  for (const RunData& r : runs) {
    if (r.tip_radius.empty()) continue;
    csv += fmt::format("{:.10g},{},{:.9g},{:.9g},{:.9g}\n", r.injection_pressure / 1e3, r.seed,
                       tip_at(r, t_common) * 1e3, r.tip_radius.back() * 1e3, r.t.back() * 1e3);
    ++points;
  }
  std::string gp = script_head("radial_tip_pi",
                               "a row per run: P_I, seed, R_t at the latest time every run\n"
                               "# reached, R_t at the run's end and that end's time.");
  gp += "set logscale x\nset xlabel \"{/:Italic P}_{I} (kPa)\"\n" + pressure_range(runs);
  gp += "set ylabel \"{/:Italic R}_{t} (mm)\"\nset yrange [0:*]\n";
  gp += fmt::format(
      "plot \"radial_tip_pi.csv\" skip 1 using 1:3 with points pt 7 ps 1.3 lc 1 title "
      "\"at {{/:Italic t}} = {:.3g} ms\", \\\n"
      "     \"radial_tip_pi.csv\" skip 1 using 1:4 with points pt 6 ps 1.3 lc 2 title "
      "\"at the run's end\"\n",
      t_common * 1e3);
  return emit_plot(figure_record("radial2", "radial_tip_pi",
                                 fmt::format("R_t against P_I, a point per run: at t = {:.3g} ms "
                                             "(the latest time every run reached) and at its end",
                                             t_common * 1e3)),
                   csv, gp, points > 0, opt, gnuplot, log);
}

PlotOutcome fingers_plot(const std::vector<RunGroup>& groups,
                         const std::vector<const FingerProfile*>& profile_of_run,
                         const std::vector<RunData>& runs, const FiguresOptions& opt,
                         const std::string& gnuplot, std::ostream& log) {
  std::string csv = "group,P_I_Pa,r_mm,count_mean,count_min,count_max,seeds\n";
  std::vector<std::string> labels;
  for (const RunGroup& g : groups) {
    // The seeds' profiles on the first's radii (they share the grid): the radii all reach.
    std::vector<const FingerProfile*> ps;
    for (const RunData* r : g.runs) {
      const auto k = static_cast<std::size_t>(r - runs.data());
      if (profile_of_run[k] && !profile_of_run[k]->r.empty()) ps.push_back(profile_of_run[k]);
    }
    if (ps.empty()) continue;
    std::size_t n = ps.front()->r.size();
    for (const FingerProfile* p : ps) n = std::min(n, p->r.size());
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0, lo = ps.front()->count[i], hi = lo;
      for (const FingerProfile* p : ps)
        sum += p->count[i], lo = std::min(lo, p->count[i]), hi = std::max(hi, p->count[i]);
      csv += fmt::format("{},{:.10g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", labels.size(),
                         g.injection_pressure, ps.front()->r[i] * 1e3, sum / ps.size(), lo, hi,
                         ps.size());
    }
    labels.push_back(g.label + (ps.size() > 1 ? fmt::format(" ({} seeds)", ps.size()) : ""));
  }
  std::string gp = script_head("radial_fingers_r",
                               "a block per group: r from the centre, the fingers a circle of\n"
                               "# that radius crosses in each run's last field, the mean over "
                               "the seeds and their range.");
  gp += "set xlabel \"{/:Italic r} (mm), from the centre\"\nset ylabel \"fingers on the circle\"\n";
  gp += "set yrange [0:*]\n";
  gp += band_plot("radial_fingers_r.csv", labels, "steps");
  return emit_plot(figure_record("radial3", "radial_fingers_r",
                                 "the number of fingers on circles of growing radius in each "
                                 "run's last field (run.dump_fields), a group's mean over its "
                                 "seeds (band: their range)"),
                   csv, gp, !labels.empty(), opt, gnuplot, log);
}

PlotOutcome dimension_plot(const std::vector<RunData>& runs, const FiguresOptions& opt,
                           const std::string& gnuplot, std::ostream& log) {
  std::string csv = "P_I_kPa,seed,dimension_box,dimension_mass\n";
  int points = 0;
  for (const RunData& r : runs) {
    const double b = last_finite(r.dimension_box), m = last_finite(r.dimension_mass);
    if (!std::isfinite(b) && !std::isfinite(m)) continue;
    csv += fmt::format("{:.10g},{},{:.6g},{:.6g}\n", r.injection_pressure / 1e3, r.seed, b, m);
    ++points;
  }
  std::string gp = script_head("radial_dimension",
                               "a row per run: P_I, seed, the pattern's box-counting and\n"
                               "# mass-radius dimensions at its last row that has them (NaN: "
                               "too small a pattern).");
  gp += "set logscale x\nset xlabel \"{/:Italic P}_{I} (kPa)\"\nset ylabel \"dimension\"\n";
  gp += pressure_range(runs) + "set yrange [1:2.1]\n";
  gp +=
      "plot \"radial_dimension.csv\" skip 1 using 1:3 with points pt 7 ps 1.3 lc 1 title "
      "\"box counting\", \\\n"
      "     \"radial_dimension.csv\" skip 1 using 1:4 with points pt 6 ps 1.3 lc 2 title "
      "\"mass-radius\"\n";
  return emit_plot(figure_record("radial4", "radial_dimension",
                                 "the pattern's fractal dimension at the end against P_I, box "
                                 "counting and mass-radius, a point per run"),
                   csv, gp, points > 0, opt, gnuplot, log);
}

}  // namespace

FingerProfile finger_profile(const RunData& run, double rho_s0) {
  FingerProfile out;
  out.t = kNaN;
  const fs::path dir = run.dir / "fields";
  std::error_code ec;
  if (!run.radial || !fs::is_directory(dir, ec)) return out;
  int last = -1;
  const std::regex name("solid_fraction_([0-9]{5})\\.npy");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string f = e.path().filename().string();
    if (std::regex_match(f, m, name)) last = std::max(last, std::stoi(m[1].str()));
  }
  if (last < 0) return out;
  const NpyArray a = read_npy(dir / fmt::format("solid_fraction_{:05d}.npy", last));
  const double h = 2.0 * run.outer_radius / a.nx;
  Field2D f(a.nx, a.ny, h, 2.0 * run.outer_radius / a.ny);
  f.data = a.values;
  const RadialFrame frame{run.outer_radius, run.outer_radius, run.hole_radius, run.outer_radius};
  const RadialRegion reg = hole_region(f, frame, 0.5 * rho_s0);
  for (double r = run.hole_radius + h; r <= run.hole_radius + reg.tip_radius + 1e-12; r += h) {
    out.r.push_back(r);
    out.count.push_back(fingers_on_circle(reg, f, frame, r).count);
  }
  if (static_cast<std::size_t>(last) < run.t.size()) out.t = run.t[static_cast<std::size_t>(last)];
  return out;
}

FiguresResult write_radial_figures(const std::vector<RunData>& runs, const FiguresOptions& opt,
                                   std::ostream& log) {
  FiguresResult res;
  if (!make_out_dir(opt, log)) {
    res.exit_code = 1;
    return res;
  }
  const std::vector<RunGroup> groups = group_runs(runs, &opt.key_units);
  double t_common = std::numeric_limits<double>::infinity();
  for (const RunData& r : runs)
    if (!r.t.empty()) t_common = std::min(t_common, r.t.back());
  std::vector<FingerProfile> profiles;
  std::vector<const FingerProfile*> profile_of_run;
  profiles.reserve(runs.size());
  for (const RunData& r : runs) {
    try {
      profiles.push_back(finger_profile(r, key_number(r, "grains.rho_s0", 0.42)));
    } catch (const std::exception& e) {
      log << "aerofrac figures: " << r.dir.string() << ": its last field: " << e.what() << "\n";
      profiles.emplace_back();
    }
    profile_of_run.push_back(&profiles.back());
  }

  const std::string gnuplot = find_gnuplot(opt, log);
  bool write_failed = false, plot_failed = false;
  for (PlotOutcome o :
       {tip_t_plot(groups, opt, gnuplot, log), tip_pi_plot(runs, t_common, opt, gnuplot, log),
        fingers_plot(groups, profile_of_run, runs, opt, gnuplot, log),
        dimension_plot(runs, opt, gnuplot, log)}) {
    write_failed = write_failed || o.write_failed;
    plot_failed = plot_failed || o.plot_failed;
    res.figures.push_back(std::move(o.record));
  }
  std::vector<FigureRecord> all = opt.extra;
  all.insert(all.end(), res.figures.begin(), res.figures.end());

  ordered_json j;
  j["aerofrac"] = opt.provenance;
  j["shape"] = "radial";
  ordered_json list = ordered_json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunData& r = runs[k];
    list.push_back({{"dir", r.dir.string()},
                    {"injection_pressure_pa", r.injection_pressure},
                    {"seed", r.seed},
                    {"t_end_s", r.t.empty() ? ordered_json(nullptr) : ordered_json(r.t.back())},
                    {"tip_radius_m", number_or_null(last_finite(r.tip_radius))},
                    {"finger_count", number_or_null(last_finite(r.finger_count))},
                    {"compacted_radius_m", number_or_null(last_finite(r.compacted_radius))},
                    {"dimension_box", number_or_null(last_finite(r.dimension_box))},
                    {"dimension_mass", number_or_null(last_finite(r.dimension_mass))},
                    {"fields_profile_t_s", number_or_null(profiles[k].t)}});
  }
  j["runs"] = list;
  j["figures"] = figure_list_json(all);
  if (!write_atomic(opt.out_dir / "figures.json", json_file_text(j), log)) write_failed = true;
  res.exit_code = (write_failed || plot_failed) ? 1 : 0;
  return res;
}

}  // namespace af::analysis
