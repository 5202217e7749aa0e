#include "analysis/figures.hpp"
#include "core/json_text.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <ostream>
#include <system_error>

#include "analysis/figure_files.hpp"
#include "analysis/fingering.hpp"
#include "analysis/tip_speed.hpp"
#include "io/atomic_file.hpp"

namespace af::analysis {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Fig. 5 divides by sqrt(P_I / 1e5 Pa) rather than sqrt(P_I in Pa) so that the scaled tip stays
// in centimetres and equals Y_t itself at P_I = 1e5 Pa.
constexpr double kPressureRef = 1e5;

bool same_pressure(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

std::string pressure_label(double p) {
  return fmt::format("{:g} kPa", p / 1e3);
}

// Value of metric v at time x (the end values up to `tol` beyond the ends), or NaN. For k_mean,
// a 0 on either side of x means "no finger yet" there, so no value.
double sample(const std::vector<double>& t, const std::vector<double>& v, double x,
              bool positive_only, double tol) {
  if (t.empty() || !(x >= t.front() - tol && x <= t.back() + tol)) return kNaN;
  auto ok = [&](double a) { return std::isfinite(a) && (!positive_only || a > 0.0); };
  if (x <= t.front()) return ok(v.front()) ? v.front() : kNaN;
  if (x >= t.back()) return ok(v.back()) ? v.back() : kNaN;
  auto it = std::lower_bound(t.begin(), t.end(), x);
  std::size_t k = static_cast<std::size_t>(it - t.begin());
  if (t[k] == x) return ok(v[k]) ? v[k] : kNaN;
  if (!ok(v[k - 1]) || !ok(v[k])) return kNaN;
  double w = (x - t[k - 1]) / (t[k] - t[k - 1]);
  return v[k - 1] + w * (v[k] - v[k - 1]);
}

struct LinePlot {
  std::string id;    // fig4
  std::string stem;  // fig4_tip
  std::string title;
  std::string ylabel;
  std::string column;  // CSV value column prefix, with its unit
  Metric metric;
  std::function<double(double p)> scale;  // SI value -> plotted value, for a P_I
  bool window_lines = false;
  std::string note;
  bool y_from_zero = true;  // the values are never negative: the y axis starts at 0
};

}  // namespace

std::optional<std::vector<RunData>> load_runs(const std::vector<fs::path>& dirs,
                                              std::string* error) {
  std::vector<RunData> runs;
  for (const fs::path& d : dirs) {
    auto r = read_run(d, error);
    if (!r) return std::nullopt;
    runs.push_back(std::move(*r));
  }
  std::stable_sort(runs.begin(), runs.end(), [](const RunData& a, const RunData& b) {
    if (a.injection_pressure != b.injection_pressure)
      return a.injection_pressure < b.injection_pressure;
    if (a.seed != b.seed) return a.seed < b.seed;
    return a.dir.string() < b.dir.string();
  });
  return runs;
}

namespace {

// Keys that do not make a point: how long a run goes and what it writes, and what follows
// grains.from.
bool point_key(const std::string& key) {
  static const char* const kNot[] = {"run.seed",
                                     "run.end_time",
                                     "run.output_interval",
                                     "run.metrics_interval",
                                     "run.stop_after_tip_stall",
                                     "run.tip_stall_fraction",
                                     "run.checkpoint_interval",
                                     "run.checkpoint_wall_minutes",
                                     "run.dump_fields",
                                     "run.dump_grains",
                                     "grains.from_kind",
                                     "grains.from_hash"};
  if (key.starts_with("render.")) return false;
  return std::none_of(std::begin(kNot), std::end(kNot), [&](const char* k) { return key == k; });
}

std::string value_of(const RunData& r, const std::string& key) {
  for (const auto& [k, v] : r.keys)
    if (k == key) return v;
  return "(none)";
}

}  // namespace

std::vector<RunGroup> group_runs(const std::vector<RunData>& runs,
                                 const std::map<std::string, std::string>* units) {
  // The varied keys: those whose value differs between the runs (or that some lack).
  std::vector<std::string> varied;
  for (const RunData& r : runs)
    for (const auto& [k, v] : r.keys)
      if (k != "gas.injection_pressure" && point_key(k) &&
          std::find(varied.begin(), varied.end(), k) == varied.end() &&
          std::any_of(runs.begin(), runs.end(),
                      [&](const RunData& o) { return value_of(o, k) != v; }))
        varied.push_back(k);
  std::sort(varied.begin(), varied.end());
  bool pressures_vary = false;
  for (const RunData& r : runs)
    pressures_vary =
        pressures_vary || !same_pressure(r.injection_pressure, runs.front().injection_pressure);
  std::vector<RunGroup> groups;
  for (const RunData& r : runs) {
    std::vector<std::pair<std::string, std::string>> point;
    for (const std::string& k : varied) point.emplace_back(k, value_of(r, k));
    auto it = std::find_if(groups.begin(), groups.end(), [&](const RunGroup& g) {
      return same_pressure(g.injection_pressure, r.injection_pressure) && g.point == point;
    });
    if (it == groups.end()) {
      RunGroup g{r.injection_pressure, point, "", {}};
      // The label: P_I (when it varies, or when nothing else does), then each other key by
      // its name after the section.
      if (pressures_vary || point.empty())
        g.label = "P_I = " + pressure_label(r.injection_pressure);
      for (const auto& [k, v] : point) {
        g.label += (g.label.empty() ? "" : ", ") + k.substr(k.find('.') + 1) + " = " + v;
        const auto unit =
            units ? units->find(k) : std::map<std::string, std::string>::const_iterator{};
        if (units && unit != units->end() && !unit->second.empty() && unit->second != "1")
          g.label += " " + unit->second;
      }
      groups.push_back(std::move(g));
      it = groups.end() - 1;
    }
    it->runs.push_back(&r);
  }
  // By P_I, then by the varied keys' values (as numbers where both are: p0 = 50000 before
  // p0 = 100000), so that the curves and the key run in the order of the values.
  std::stable_sort(groups.begin(), groups.end(), [](const RunGroup& a, const RunGroup& b) {
    if (!same_pressure(a.injection_pressure, b.injection_pressure))
      return a.injection_pressure < b.injection_pressure;
    for (std::size_t i = 0; i < a.point.size() && i < b.point.size(); ++i) {
      const std::string &va = a.point[i].second, &vb = b.point[i].second;
      if (va == vb) continue;
      char* ea = nullptr;
      char* eb = nullptr;
      const double na = std::strtod(va.c_str(), &ea), nb = std::strtod(vb.c_str(), &eb);
      if (!va.empty() && !vb.empty() && *ea == '\0' && *eb == '\0' && na != nb) return na < nb;
      return va < vb;
    }
    return false;
  });
  for (RunGroup& g : groups)
    std::stable_sort(g.runs.begin(), g.runs.end(),
                     [](const RunData* a, const RunData* b) { return a->seed < b->seed; });
  return groups;
}

SeedStats seed_stats(const RunGroup& g, Metric m) {
  SeedStats s;
  s.seeds = static_cast<int>(g.runs.size());
  if (g.runs.empty()) return s;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (const RunData* r : g.runs) {
    if (r->t.empty()) return s;
    lo = std::max(lo, r->t.front());
    hi = std::min(hi, r->t.back());
  }
  const bool k = m == Metric::k_mean;
  const double tol = time_tolerance(g.runs.front()->t);
  lo -= tol;
  hi += tol;
  auto values = [&](const RunData& r) -> const std::vector<double>& {
    return k ? r.k_mean : m == Metric::tip_radius ? r.tip_radius : r.tip_y;
  };
  std::vector<double> v(g.runs.size());
  for (double t : g.runs.front()->t) {
    if (t < lo || t > hi) continue;
    bool ok = true;
    for (std::size_t i = 0; i < g.runs.size() && ok; ++i) {
      v[i] = sample(g.runs[i]->t, values(*g.runs[i]), t, k, tol);
      ok = std::isfinite(v[i]);
    }
    if (!ok) continue;
    double sum = 0.0, mn = v[0], mx = v[0];
    for (double x : v) {
      sum += x;
      mn = std::min(mn, x);
      mx = std::max(mx, x);
    }
    double mean = sum / v.size();
    double var = 0.0;
    for (double x : v) var += (x - mean) * (x - mean);
    s.t.push_back(t);
    s.mean.push_back(mean);
    s.min.push_back(mn);
    s.max.push_back(mx);
    s.stddev.push_back(v.size() > 1 ? std::sqrt(var / (v.size() - 1)) : 0.0);
  }
  return s;
}

namespace {

// A line figure's CSV: one block of rows per group with data; *labels gets the key of each block.
std::string plot_csv(const LinePlot& lp, const std::vector<RunGroup>& groups,
                     std::vector<std::string>* labels_out) {
  std::vector<std::string>& labels = *labels_out;
  std::string csv =
      fmt::format("group,P_I_Pa,t_ms,{0}_mean,{0}_min,{0}_max,{0}_std,seeds\n", lp.column);
  for (const RunGroup& g : groups) {
    if (!(lp.scale(g.injection_pressure) > 0.0 && std::isfinite(lp.scale(g.injection_pressure))))
      continue;
    SeedStats s = seed_stats(g, lp.metric);
    if (s.t.empty()) continue;
    const double f = lp.scale(g.injection_pressure);
    const int gi = static_cast<int>(labels.size());
    for (std::size_t i = 0; i < s.t.size(); ++i)
      csv += fmt::format("{},{:.10g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", gi,
                         g.injection_pressure, s.t[i] * 1e3, s.mean[i] * f, s.min[i] * f,
                         s.max[i] * f, s.stddev[i] * f, s.seeds);
    std::string label = g.label;
    if (s.seeds > 1) label += fmt::format(" ({} seeds)", s.seeds);
    labels.push_back(label);
  }
  return csv;
}

// A line figure's gnuplot script, drawing its CSV into `outfile` (default STEM.FORMAT) as a PNG
// or (format = "pdf") a PDF. Typeset for a paper: enhanced text (P_I, Y_t with subscripts, beta
// and +- as symbols), no title inside the plot (what it shows goes in the key's heading and in
// figures.json), the key outside the axes so that it never crosses a curve, and the time axis
// ending where the data end.
std::string plot_script(const LinePlot& lp, const std::vector<std::string>& labels,
                        const BetaFit& beta, const std::string& left_out) {
  std::string gp;
  gp += fmt::format(
      "# {0}.gp, written by `aerofrac figures`. Restyle it freely, then redraw in this folder:\n"
      "#   gnuplot {0}.gp                                         (the PNG)\n"
      "#   gnuplot -e \"format='pdf'\" {0}.gp                      (the PDF)\n"
      "# Data: {0}.csv, one block of rows per group of runs (column 'group': a P_I, or a point of\n"
      "# the varied keys; the key names it): the mean over\n"
      "# seeds (line) and, where there are several seeds, their min-max band.\n",
      lp.stem);
  gp += format_terminals("1200,640", 12, "17cm,9cm", 9);
  gp += fmt::format("if (!exists(\"outfile\")) outfile = \"{}.\" . format\n", lp.stem);
  gp += "set output outfile\n";
  gp += "set datafile separator comma\n";
  gp += "set grid\n";
  gp += "set key outside right top Left reverse samplen 2\n";
  gp += "set autoscale xfix\n";
  if (lp.y_from_zero) gp += "set yrange [0:*]\n";
  gp += "set xlabel \"{/:Italic t} (ms)\"\n";
  gp += "set ylabel " + gnuplot_string(lp.ylabel) + "\n";
  std::string heading;
  if (lp.window_lines && beta.ok) {
    heading = fmt::format(
        "{{/:Italic Y}}_{{t}} ∝ {{/:Italic P}}_{{I}}^{{β}}: β = {:.3f} ± {:.3f}\n"
        "(fitted between the dashed lines{})",
        beta.beta, beta.beta_uncertainty,
        left_out.empty() ? std::string() : ",\nwithout " + typeset_label(left_out));
    gp += fmt::format("# The window of the fit of beta (figures.json).\n");
    gp += fmt::format(
        "set arrow 1 from {:.9g}, graph 0 to {:.9g}, graph 1 nohead dt 2 lc "
        "rgb \"gray40\"\n",
        beta.t_begin * 1e3, beta.t_begin * 1e3);
    gp += fmt::format(
        "set arrow 2 from {:.9g}, graph 0 to {:.9g}, graph 1 nohead dt 2 lc "
        "rgb \"gray40\"\n",
        beta.t_end * 1e3, beta.t_end * 1e3);
  }
  gp += "# What it shows: " + lp.title + "\n";
  if (!heading.empty()) gp += "set key title " + gnuplot_string(heading) + " left\n";
  gp += fmt::format("ngroups = {}\n", labels.size());
  if (!labels.empty()) {
    gp += label_array(labels);
    // Rows of other groups evaluate to NaN, which gnuplot skips.
    gp += fmt::format(
        "plot for [g=0:ngroups-1] \"{0}.csv\" skip 1 using 3:(column(1)==g ? column(5) : NaN):"
        "(column(1)==g ? column(6) : NaN) \\\n"
        "       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \\\n"
        "     for [g=0:ngroups-1] \"{0}.csv\" skip 1 using 3:(column(1)==g ? column(4) : NaN) \\\n"
        "       with lines lw 2 lc g+1 title label[g+1]\n",
        lp.stem);
  }
  return gp;
}

PlotOutcome make_line_plot(const LinePlot& lp, const std::vector<RunGroup>& groups,
                           const BetaFit& beta, const std::string& left_out,
                           const FiguresOptions& opt, const std::string& gnuplot,
                           std::ostream& log) {
  std::vector<std::string> labels;
  const std::string csv = plot_csv(lp, groups, &labels);
  const std::string gp = plot_script(lp, labels, beta, left_out);
  return emit_plot(figure_record(lp.id, lp.stem, lp.note), csv, gp, !labels.empty(), opt, gnuplot,
                   log);
}

// The pixel size of a PNG (its IHDR), or {0, 0}.
std::pair<unsigned, unsigned> png_size(const fs::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof h)) return {0, 0};
  auto be = [&](int at) {
    return (unsigned{h[at]} << 24) | (unsigned{h[at + 1]} << 16) | (unsigned{h[at + 2]} << 8) |
           unsigned{h[at + 3]};
  };
  return {be(16), be(20)};
}

// A raster figure (a montage) as a PDF too: the PNG at its own aspect, 17 cm wide, through a
// script beside it. The image stays raster; the PDF is for a paper's toolchain.
bool image_pdf(FigureRecord& r, const fs::path& dir, const std::string& gnuplot,
               std::ostream& log) {
  const auto [w, h] = png_size(dir / r.png);
  if (w == 0 || h == 0) {
    log << "aerofrac figures: " << (dir / r.png).string() << ": not a readable PNG\n";
    return false;
  }
  const std::string stem = r.png.substr(0, r.png.rfind('.'));
  const std::string gp = fmt::format(
      "# {0}.gp, written by `aerofrac figures`: {0}.png as a PDF (17 cm wide), for a paper.\n"
      "#   gnuplot {0}.gp\n"
      "if (!exists(\"outfile\")) outfile = \"{0}.pdf\"\n"
      "set terminal pdfcairo size 17cm,{1:.4f}cm\n"
      "set output outfile\n"
      "unset border\nunset tics\nunset key\nset margins 0, 0, 0, 0\nset size ratio -1\n"
      "set xrange [-0.5:{2}-0.5]\nset yrange [-0.5:{3}-0.5]\n"
      "plot \"{0}.png\" binary filetype=png with rgbimage\n",
      stem, 17.0 * h / w, w, h);
  r.script = stem + ".gp";
  if (!write_atomic(dir / r.script, gp, log)) return false;
  r.pdf = stem + ".pdf";
  if (!draw(gnuplot, dir, r.script, r.pdf, "pdf", log)) {
    r.pdf.clear();
    return false;
  }
  return true;
}

}  // namespace

namespace {

// The warnings of the runs themselves, and of the groups: a seed given twice, a seed that ends
// before the others of its P_I.
std::vector<std::string> group_warnings(const std::vector<RunData>& runs,
                                        const std::vector<RunGroup>& groups) {
  std::vector<std::string> warnings;
  for (const RunData& r : runs)
    for (const std::string& w : r.warnings) warnings.push_back(w);
  for (const RunGroup& g : groups) {
    for (std::size_t i = 1; i < g.runs.size(); ++i)
      if (g.runs[i]->seed == g.runs[i - 1]->seed)
        warnings.push_back(fmt::format("{} and {} are of one point ({}) and seed {}: both counted",
                                       g.runs[i - 1]->dir.string(), g.runs[i]->dir.string(),
                                       g.label, g.runs[i]->seed));
    double end = 0.0;
    for (const RunData* r : g.runs) end = std::max(end, r->t.back());
    const double tol = time_tolerance(g.runs.front()->t);
    for (const RunData* r : g.runs)
      if (r->t.back() < end - tol)
        warnings.push_back(fmt::format(
            "{} ends at t = {:g} s, before other seeds of {}: the mean over seeds stops "
            "there",
            r->dir.string(), r->t.back(), g.label));
  }

  return warnings;
}

// The three line figures: what each shows and how.
std::vector<LinePlot> line_plots() {
  return {
      {"fig4", "fig4_tip", "Most advanced finger tip", "{/:Italic Y}_{t} (cm)", "tip_cm",
       Metric::tip_y, [](double) { return 100.0; }, true,
       "Y_t(t), the most advanced finger tip, for each group of runs (a P_I, or a point of the "
       "varied keys: mean over seeds, min-max band)"},
      {"fig5", "fig5_tip_scaled", "Finger tip rescaled by sqrt(P_I / 100 kPa)",
       "{/:Italic Y}_{t} / ({/:Italic P}_{I} / 100 kPa)^{1/2} (cm)", "tip_scaled_cm", Metric::tip_y,
       [](double p) { return p > 0.0 ? 100.0 / std::sqrt(p / kPressureRef) : kNaN; }, true,
       "Y_t / sqrt(P_I / 1e5 Pa) against t: the curves collapse when Y_t = sqrt(P_I) f(t)"},
      {"fig6", "fig6_k_mean", "Mean finger wavenumber <k> (Eq. 4)", "⟨{/:Italic k}⟩ (rad/mm)",
       "k_mean_rad_per_mm", Metric::k_mean, [](double) { return 1e-3; }, false,
       "<k>(t) = sum k S(k) / sum S(k) over the rows between the inlet and the tip; times "
       "without fingers (k_mean = 0) left out",
       false},
  };
}

using nlohmann::ordered_json;

// v when it applies (the fit succeeded, the scene gave the size), else null.
ordered_json or_null(bool applies, double v) {
  return applies ? ordered_json(v) : ordered_json(nullptr);
}

// figures.json's beta_fit.by_seed: each seed's own fit over the ensemble fit's window.
ordered_json seed_betas_json(const SeedBetas& s) {
  const bool any = !s.betas.empty();
  return {{"method",
           "the runs of each seed (across P_I) fitted alone as above, over the window below; "
           "mean and sample standard deviation over the seeds: how much beta moves from one "
           "packing to another"},
          {"seeds", s.seeds},
          {"betas", s.betas},
          {"mean", or_null(any, s.mean)},
          {"stddev", or_null(any, s.stddev)},
          {"unfitted_seeds", s.unfitted}};
}

// figures.json's "beta_fit" object: the fit, its method and its window.
ordered_json beta_json(const BetaFit& b, const SeedBetas& sb, const EarlyWindow& w) {
  ordered_json j;
  j["ok"] = b.ok;
  if (!b.ok) j["reason"] = b.reason;
  j["model"] = "Y_t = A P_I^beta f(t)";
  j["method"] =
      "at each window time, a least-squares line through (log P_I, log Y_t) of every run "
      "(seeds as separate points) gives beta(t) and its standard error; beta is the mean of "
      "beta(t) over the window; beta_uncertainty = sqrt(beta_spread^2 + beta_stderr_mean^2), "
      "beta_spread the standard deviation of beta(t) over the window, beta_stderr_mean the "
      "mean standard error of beta(t). pooled_beta: one least-squares fit of log Y_t = beta "
      "log P_I + c(t) over all window times (its stderr ignores the correlation between "
      "times, so it is too small)";
  j["beta"] = or_null(b.ok, b.beta);
  j["beta_uncertainty"] = or_null(b.ok, b.beta_uncertainty);
  j["beta_spread"] = or_null(b.ok, b.beta_spread);
  j["beta_stderr_mean"] = or_null(b.ok, b.beta_stderr_mean);
  j["pooled_beta"] = or_null(b.ok, b.pooled_beta);
  j["pooled_stderr"] = or_null(b.ok, b.pooled_stderr);
  j["by_seed"] = seed_betas_json(sb);
  j["window"] = {
      {"rule",
       fmt::format(
           "the first unbroken stretch of output times t (the first run's, others interpolated) "
           "with {} s <= t <= {} s, inside every run's time range, where every run has 0 < Y_t "
           "< {} L (L = cell.length of its scene) and Y_t < {} of its own largest Y_t (its "
           "fingers have not yet stopped)",
           w.t_min, w.t_max, w.y_max_fraction, w.stall_fraction)},
      {"t_min_s", w.t_min},
      {"t_max_s", w.t_max},
      {"y_max_fraction_of_L", w.y_max_fraction},
      {"stall_fraction", w.stall_fraction},
      {"t_begin_s", or_null(b.ok, b.t_begin)},
      {"t_end_s", or_null(b.ok, b.t_end)},
      {"times", b.times.size()}};
  j["runs"] = b.runs;
  j["pressures"] = b.pressures;
  j["per_time"] = ordered_json::array();
  for (std::size_t i = 0; i < b.times.size(); ++i)
    j["per_time"].push_back({{"t_s", b.times[i]}, {"beta", b.slopes[i]}, {"stderr", b.stderrs[i]}});
  return j;
}

// figures.json's "groups" list: per group (one curve of the line figures: a point of the
// varied keys), its label, its point, P_I, its seeds and runs, and the final tip over them.
ordered_json groups_json(const std::vector<RunGroup>& groups) {
  ordered_json list = ordered_json::array();
  for (const RunGroup& g : groups) {
    const SeedStats s = seed_stats(g, Metric::tip_y);
    ordered_json point = ordered_json::object(), seeds = ordered_json::array(),
                 dirs = ordered_json::array();
    for (const auto& [k, v] : g.point) point[k] = v;
    for (const RunData* r : g.runs) {
      seeds.push_back(r->seed);
      dirs.push_back(r->dir.string());
    }
    ordered_json j = {{"label", g.label},
                      {"point", point},
                      {"injection_pressure_Pa", g.injection_pressure},
                      {"seeds", seeds},
                      {"runs", dirs}};
    if (!s.t.empty()) {
      j["t_end_s"] = s.t.back();
      j["final_tip_y_m"] = {{"mean", s.mean.back()},
                            {"min", s.min.back()},
                            {"max", s.max.back()},
                            {"std", s.stddev.back()}};
    }
    list.push_back(std::move(j));
  }
  return list;
}

// figures.json's "runs" list: per run folder, its scene and final values.
ordered_json runs_json(const std::vector<RunData>& runs) {
  ordered_json list = ordered_json::array();
  for (const RunData& r : runs) {
    const double tip_max = *std::max_element(r.tip_y.begin(), r.tip_y.end());
    const bool has_length = r.length > 0;
    list.push_back({{"dir", r.dir.string()},
                    {"injection_pressure_Pa", r.injection_pressure},
                    {"seed", r.seed},
                    {"cell_length_m", or_null(has_length, r.length)},
                    {"cell_width_m", or_null(r.width > 0, r.width)},
                    {"rows", r.t.size()},
                    {"t_end_s", r.t.back()},
                    {"final_tip_y_m", r.tip_y.back()},
                    {"max_tip_y_m", tip_max},
                    {"final_tip_fraction_of_L", or_null(has_length, r.tip_y.back() / r.length)},
                    {"final_k_mean_rad_per_m", r.k_mean.back()}});
  }
  return list;
}

// beta(t) as a curve (fig7): the slope of log Y_t on log P_I at each output time, with its
// standard error, over every time where all fitted runs have a tip (not only the fit window:
// the drift of beta(t) is what the window's mean hides). Set 0 is the runs that finger; set 1,
// when some runs were left out, all runs.
PlotOutcome make_beta_t_plot(const BetaFit& window_fit, const BetaFit& fingers, const BetaFit& all,
                             const std::string& left_out, const FiguresOptions& opt,
                             const std::string& gnuplot, std::ostream& log) {
  std::string csv = "set,t_ms,beta,stderr\n";
  std::vector<std::string> labels;
  auto add = [&](const BetaFit& b, const std::string& label) {
    if (!b.ok) return;
    const int set = static_cast<int>(labels.size());
    for (std::size_t i = 0; i < b.times.size(); ++i)
      csv += fmt::format("{},{:.9g},{:.9g},{:.9g}\n", set, b.times[i] * 1e3, b.slopes[i],
                         b.stderrs[i]);
    labels.push_back(label);
  };
  add(fingers, left_out.empty() ? "all runs" : "runs that finger");
  if (!left_out.empty()) add(all, "all runs, with " + left_out);
  std::string gp = script_head("fig7_beta_t",
                               "beta(t), the slope of log Y_t on log P_I at each time, and its\n"
                               "# standard error (band); set 0 the runs that finger, set 1 (if "
                               "any run was left out) all.");
  gp += "set autoscale xfix\n";
  gp += "set xlabel \"{/:Italic t} (ms)\"\n";
  gp += "set ylabel \"β({/:Italic t})\"\n";
  gp += "# The paper's exponent, 1/2.\n";
  gp += "set arrow 3 from graph 0, first 0.5 to graph 1, first 0.5 nohead dt 3 lc rgb \"black\"\n";
  if (window_fit.ok) {
    gp += fmt::format(
        "set key title \"β = {:.3f} ± {:.3f} over the window\\n(dashed lines; dotted: 1/2)\" "
        "left\n",
        window_fit.beta, window_fit.beta_uncertainty);
    gp += fmt::format(
        "set arrow 1 from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 2 lc rgb \"gray40\"\n"
        "set arrow 2 from {1:.9g}, graph 0 to {1:.9g}, graph 1 nohead dt 2 lc rgb \"gray40\"\n",
        window_fit.t_begin * 1e3, window_fit.t_end * 1e3);
  }
  gp += fmt::format("nsets = {}\n", labels.size());
  if (!labels.empty()) {
    gp += label_array(labels);
    gp +=
        "plot for [g=0:nsets-1] \"fig7_beta_t.csv\" skip 1 using 2:(column(1)==g ? "
        "column(3)-column(4) : NaN):(column(1)==g ? column(3)+column(4) : NaN) \\\n"
        "       with filledcurves fs transparent solid 0.2 noborder lc g+1 notitle, \\\n"
        "     for [g=0:nsets-1] \"fig7_beta_t.csv\" skip 1 using 2:(column(1)==g ? column(3) : "
        "NaN) \\\n"
        "       with lines lw 2 lc g+1 title label[g+1]\n";
  }
  return emit_plot(figure_record("fig7", "fig7_beta_t",
                                 "beta(t): the slope of log Y_t on log P_I at each output time "
                                 "(band: its standard error), against the paper's 1/2"),
                   csv, gp, !labels.empty(), opt, gnuplot, log);
}

// The tip speed on the linear stretch against P_I (fig8), every run a point (open: a run that
// does not finger), and the power law fitted to the fingering runs.
PlotOutcome make_speed_plot(const std::vector<RunData>& runs,
                            const std::vector<FingeringClass>& classes,
                            const std::vector<TipSpeed>& speeds, const PowerLawFit* fit,
                            const FiguresOptions& opt, const std::string& gnuplot,
                            std::ostream& log) {
  std::string csv = "P_I_kPa,seed,speed_m_per_s,fingers\n";
  int points = 0;
  bool pushed = false;
  double p_lo = kNaN, p_hi = kNaN, v_lo = kNaN, v_hi = kNaN;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (!speeds[r].ok || !(speeds[r].speed > 0.0)) continue;
    const double p = runs[r].injection_pressure / 1e3, v = speeds[r].speed;
    p_lo = std::fmin(p_lo, p), p_hi = std::fmax(p_hi, p);
    v_lo = std::fmin(v_lo, v), v_hi = std::fmax(v_hi, v);
    pushed = pushed || classes[r].kind == FingeringKind::pushed;
    csv += fmt::format("{:.10g},{},{:.9g},{}\n", runs[r].injection_pressure / 1e3, runs[r].seed,
                       speeds[r].speed, classes[r].kind == FingeringKind::pushed ? 0 : 1);
    ++points;
  }
  std::string gp = script_head("fig8_tip_speed",
                               "a row per run: P_I, seed, the tip speed on the linear\n"
                               "# stretch, and whether it fingers (figures.json's tip_speed "
                               "gives the rule).");
  // Tics a factor 2 apart (50, 100, 200 kPa; 2, 4, 8 m/s): a decade is wider than the data.
  gp += "set logscale xy\nset xtics 12.5, 2\nset ytics 0.125, 2\nset mxtics 2\nset mytics 2\n";
  gp += "set xlabel \"{/:Italic P}_{I} (kPa)\"\n";
  gp += "set ylabel \"tip speed {/:Italic v} (m/s)\"\n";
  // The data's own decade or less, with a margin: log axes would round out to whole decades.
  if (points > 0)
    gp += fmt::format("set xrange [{:.6g}:{:.6g}]\nset yrange [{:.6g}:{:.6g}]\n", p_lo / 1.25,
                      p_hi * 1.25, v_lo / 1.25, v_hi * 1.25);
  std::string fit_curve;
  if (fit) {
    gp += fmt::format("A = {:.9g}\ngamma = {:.9g}\n", fit->prefactor * std::pow(1e3, fit->beta),
                      fit->beta);
    fit_curve = fmt::format(
        ", \\\n     A * x**gamma with lines lw 2 lc rgb \"black\" title "
        "\"{{/:Italic v}} ∝ {{/:Italic P}}_{{I}}^{{γ}}, γ = {:.3f} ± {:.3f}\"",
        fit->beta, fit->beta_stderr);
  }
  gp +=
      "plot \"fig8_tip_speed.csv\" skip 1 using 1:(column(4)==1 ? column(3) : NaN) with points "
      "pt 7 ps 1.3 lc 1 title \"runs that finger\"" +
      std::string(pushed ? ", \\\n     \"fig8_tip_speed.csv\" skip 1 using 1:(column(4)==0 ? "
                           "column(3) : NaN) with points pt 6 ps 1.3 lc 2 title \"runs that do "
                           "not finger\""
                         : "") +
      fit_curve + "\n";
  return emit_plot(figure_record("fig8", "fig8_tip_speed",
                                 "the tip speed on the linear stretch of Y_t(t) against P_I, a "
                                 "point per run, and the power law fitted to the runs that "
                                 "finger"),
                   csv, gp, points > 0, opt, gnuplot, log);
}

// figures.json's "fingering": the rule and each run's class.
ordered_json fingering_json(const std::vector<RunData>& runs,
                            const std::vector<FingeringClass>& classes) {
  ordered_json list = ordered_json::array();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    ordered_json j = {{"dir", runs[r].dir.string()},
                      {"class", fingering_name(classes[r].kind)},
                      {"gap_fraction",
                       or_null(classes[r].kind != FingeringKind::unknown, classes[r].gap_fraction)},
                      {"rows", classes[r].rows}};
    if (!classes[r].reason.empty()) j["reason"] = classes[r].reason;
    list.push_back(std::move(j));
  }
  return {{"rule",
           fmt::format("a run is 'pushed' (the packing pushed off the inlet as a block, no thin "
                       "fingers) when the median of gap_depth / Y_t over its growth (Y_t from "
                       "0.1 to 0.9 of its largest value) is at least {}; 'fingers' below; "
                       "'unknown' without a gap_depth column or with fewer than {} such rows. "
                       "Pushed runs are left out of beta, beta(t) and the speed exponent",
                       kPushedGapFraction, kMinFingeringRows)},
          {"threshold", kPushedGapFraction},
          {"runs", list}};
}

// figures.json's "tip_speed": the rule, each run's speed, each group's, and the exponent.
ordered_json speed_json(const std::vector<RunData>& runs, const std::vector<RunGroup>& groups,
                        const std::vector<TipSpeed>& speeds, const PowerLawFit* fit,
                        const std::string& fit_reason, const BetaFit& window) {
  ordered_json per_run = ordered_json::array(), per_group = ordered_json::array();
  for (std::size_t r = 0; r < runs.size(); ++r)
    per_run.push_back({{"dir", runs[r].dir.string()},
                       {"injection_pressure_Pa", runs[r].injection_pressure},
                       {"seed", runs[r].seed},
                       {"speed_m_per_s", or_null(speeds[r].ok, speeds[r].speed)},
                       {"t_first_s", or_null(speeds[r].ok, speeds[r].t_first)},
                       {"t_last_s", or_null(speeds[r].ok, speeds[r].t_last)},
                       {"points", speeds[r].points}});
  for (const RunGroup& g : groups) {
    std::vector<double> v;
    for (const RunData* run : g.runs) {
      const std::size_t r = static_cast<std::size_t>(run - runs.data());
      if (speeds[r].ok) v.push_back(speeds[r].speed);
    }
    double mean = 0.0;
    for (double x : v) mean += x;
    if (!v.empty()) mean /= v.size();
    per_group.push_back(
        {{"label", g.label},
         {"injection_pressure_Pa", g.injection_pressure},
         {"mean_m_per_s", or_null(!v.empty(), mean)},
         {"min_m_per_s",
          or_null(!v.empty(), v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()))},
         {"max_m_per_s",
          or_null(!v.empty(), v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()))},
         {"runs", v.size()}});
  }
  ordered_json j;
  j["rule"] = fmt::format(
      "the least-squares slope of Y_t(t) over the fit window of beta (t_begin_s to t_end_s) at "
      "the times where Y_t is at least {} of its value at t_end_s (the start-up left out); the "
      "exponent gamma of v ~ P_I^gamma is a least-squares line through (log P_I, log v) of the "
      "runs that finger, seeds as separate points; the paper's Y_t = sqrt(P_I) f(t) gives 0.5",
      kSpeedStartFraction);
  j["t_begin_s"] = or_null(window.ok, window.t_begin);
  j["t_end_s"] = or_null(window.ok, window.t_end);
  j["exponent"] = or_null(fit != nullptr, fit ? fit->beta : 0.0);
  j["exponent_stderr"] = or_null(fit != nullptr && std::isfinite(fit ? fit->beta_stderr : 0.0),
                                 fit ? fit->beta_stderr : 0.0);
  j["prefactor_SI"] = or_null(fit != nullptr, fit ? fit->prefactor : 0.0);
  j["points"] = fit ? fit->points : 0;
  if (!fit) j["reason"] = fit_reason;
  j["groups"] = per_group;
  j["runs"] = per_run;
  return j;
}

// figures.json: what made it, the fit, the groups, the runs, the figures, the warnings.
std::string figures_json(const ordered_json& provenance, const BetaFit& b, const SeedBetas& sb,
                         const EarlyWindow& w, const std::vector<RunGroup>& groups,
                         const std::vector<RunData>& runs, const std::vector<FigureRecord>& all,
                         const std::vector<std::string>& warnings, const ordered_json& extra) {
  ordered_json j;
  j["aerofrac"] = provenance;
  j["beta_fit"] = beta_json(b, sb, w);
  for (const auto& [k, v] : extra.items()) j[k] = v;
  j["groups"] = groups_json(groups);
  j["runs"] = runs_json(runs);
  j["figures"] = figure_list_json(all);
  j["warnings"] = warnings;
  return json_file_text(j);
}

}  // namespace

FiguresResult write_figures(const std::vector<RunData>& runs, const FiguresOptions& opt,
                            std::ostream& log) {
  FiguresResult res;
  if (!make_out_dir(opt, log)) {
    res.exit_code = 1;
    return res;
  }
  const std::vector<RunGroup> groups = group_runs(runs, &opt.key_units);
  std::vector<std::string> warnings = group_warnings(runs, groups);
  // Runs that do not finger (the packing pushed off the inlet as a block) are left out of
  // every fit: their Y_t measures another thing, and pooled with the fingers it pulls beta
  // (the paper's cell: 0.42 over the fingering runs, 0.50 with 50 kPa).
  std::vector<FingeringClass> classes;
  std::vector<TipCurve> curves, all_curves;
  std::vector<std::uint64_t> seeds;
  std::string left_out;
  for (const RunData& r : runs) {
    classes.push_back(classify_fingering(r));
    all_curves.push_back(TipCurve{r.injection_pressure, r.length, r.t, r.tip_y});
    if (classes.back().kind == FingeringKind::pushed) {
      const std::string p = "P_I = " + pressure_label(r.injection_pressure);
      if (left_out.find(p) == std::string::npos) left_out += (left_out.empty() ? "" : ", ") + p;
      continue;
    }
    curves.push_back(all_curves.back());
    seeds.push_back(r.seed);
  }
  if (!left_out.empty())
    log << "aerofrac figures: runs that do not finger (" << left_out
        << ") are left out of beta and the speed exponent (figures.json: fingering)\n";
  // Y_t ~ P_I^beta holds the other keys fixed: runs that also vary another key (two
  // viscosities) would give a beta of the mixture, so none is fitted.
  std::string other;
  for (const RunGroup& g : groups)
    if (other.empty() && !g.point.empty()) other = g.point.front().first;
  BetaFit all_beta, beta_curve, all_beta_curve;
  // beta(t) over every time all runs have a tip, not only the window.
  const EarlyWindow open_window{0.0, 1e9, 1.0, 2.0};
  if (!other.empty()) {
    res.beta.reason = "the runs vary " + other +
                      " besides P_I; Y_t ~ P_I^beta is fitted at one value of every other key "
                      "(make the figures of each value's runs apart)";
  } else if (curves.empty()) {
    res.beta.reason = "no run fingers (figures.json: fingering)";
  } else {
    res.beta = fit_beta_early(curves, opt.window);
    beta_curve = fit_beta_early(curves, open_window);
    if (!left_out.empty()) {
      all_beta = fit_beta_early(all_curves, opt.window);
      all_beta_curve = fit_beta_early(all_curves, open_window);
    }
  }
  if (!res.beta.ok) warnings.push_back("beta not fitted: " + res.beta.reason);
  const double tol = curves.empty() ? 0.0 : time_tolerance(curves.front().t);
  if (res.beta.ok) {
    // The ensemble's window times, give or take the step by which seeds' output times differ
    // (each seed's own time grid is its first run's).
    EarlyWindow same = opt.window;
    same.t_min = res.beta.t_begin - tol, same.t_max = res.beta.t_end + tol;
    res.seed_betas = fit_beta_by_seed(curves, seeds, same);
  }
  // The tip speed of every run over the window of the fit; its exponent over the fingering runs.
  std::vector<TipSpeed> speeds(runs.size());
  std::vector<double> fit_p, fit_v;
  std::string speed_reason = res.beta.ok ? "" : "no fit window: " + res.beta.reason;
  if (res.beta.ok)
    for (std::size_t r = 0; r < runs.size(); ++r) {
      speeds[r] = tip_speed(runs[r].t, runs[r].tip_y, res.beta.t_begin - tol, res.beta.t_end + tol);
      if (speeds[r].ok && speeds[r].speed > 0.0 && classes[r].kind != FingeringKind::pushed)
        fit_p.push_back(runs[r].injection_pressure), fit_v.push_back(speeds[r].speed);
    }
  std::optional<PowerLawFit> speed_fit;
  if (res.beta.ok) {
    try {
      speed_fit = fit_power_law(fit_p, fit_v);
    } catch (const std::invalid_argument& e) {
      speed_reason = std::string("cannot fit: ") + e.what();
    }
  }
  if (speed_fit)
    log << fmt::format(
        "aerofrac figures: tip speed on the linear stretch ~ P_I^{:.4f} (+- {:.4f}, {} runs)\n",
        speed_fit->beta, speed_fit->beta_stderr, speed_fit->points);
  for (const std::string& w : warnings) log << "aerofrac figures: warning: " << w << "\n";

  const std::string gnuplot = find_gnuplot(opt, log);

  bool write_failed = false, plot_failed = false;
  for (const LinePlot& lp : line_plots()) {
    PlotOutcome o = make_line_plot(lp, groups, res.beta, left_out, opt, gnuplot, log);
    write_failed = write_failed || o.write_failed;
    plot_failed = plot_failed || o.plot_failed;
    res.figures.push_back(std::move(o.record));
  }
  for (PlotOutcome o :
       {make_beta_t_plot(res.beta, beta_curve, all_beta_curve, left_out, opt, gnuplot, log),
        make_speed_plot(runs, classes, speeds, speed_fit ? &*speed_fit : nullptr, opt, gnuplot,
                        log)}) {
    write_failed = write_failed || o.write_failed;
    plot_failed = plot_failed || o.plot_failed;
    res.figures.push_back(std::move(o.record));
  }
  std::vector<FigureRecord> all = opt.extra;
  for (FigureRecord& r : all)
    if (r.drawn && !r.png.empty() && !gnuplot.empty())
      plot_failed = !image_pdf(r, opt.out_dir, gnuplot, log) || plot_failed;
  all.insert(all.end(), res.figures.begin(), res.figures.end());
  std::sort(all.begin(), all.end(),
            [](const FigureRecord& a, const FigureRecord& b) { return a.id < b.id; });

  const BetaFit& b = res.beta;
  res.beta_all_runs = all_beta;
  res.fingering = classes;
  res.speed_exponent = speed_fit;
  ordered_json extra;
  extra["fingering"] = fingering_json(runs, classes);
  if (!left_out.empty()) {
    extra["beta_fit_all_runs"] = beta_json(all_beta, SeedBetas{}, opt.window);
    extra["beta_fit_all_runs"]["note"] =
        "with the runs that do not finger pooled in: for comparison only; the figures' keys "
        "print beta_fit";
  }
  extra["tip_speed"] =
      speed_json(runs, groups, speeds, speed_fit ? &*speed_fit : nullptr, speed_reason, res.beta);
  const std::string j = figures_json(opt.provenance, b, res.seed_betas, opt.window, groups, runs,
                                     all, warnings, extra);
  if (!write_atomic(opt.out_dir / "figures.json", j, log)) write_failed = true;

  if (b.ok)
    log << fmt::format(
        "aerofrac figures: beta = {:.4f} +- {:.4f} (Y_t ~ P_I^beta, {} runs at {} pressures, "
        "t in [{:g}, {:g}] ms, {} times)\n",
        b.beta, b.beta_uncertainty, b.runs, b.pressures, b.t_begin * 1e3, b.t_end * 1e3,
        b.times.size());
  if (res.seed_betas.betas.size() > 1)
    log << fmt::format(
        "aerofrac figures: seed by seed, beta = {:.4f} +- {:.4f} (mean and standard deviation "
        "over {} seeds)\n",
        res.seed_betas.mean, res.seed_betas.stddev, res.seed_betas.betas.size());
  res.exit_code = (write_failed || plot_failed) ? 1 : 0;
  return res;
}

}  // namespace af::analysis
