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

bool write_atomic(const fs::path& path, const std::string& text, std::ostream& log) {
  try {
    write_file_atomic(path, text);
  } catch (const IoError& e) {
    log << "aerofrac figures: cannot write: " << e.what() << "\n";
    return false;
  }
  return true;
}

std::string gnuplot_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Text for gnuplot's enhanced mode: its markup characters printed as themselves.
std::string enhanced_literal(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~')
      out += '\\';
    out += c;
  }
  return out;
}

// A curve's label as a paper prints it: P_I with its subscript, the rest literally.
std::string typeset_label(const std::string& label) {
  std::string out = enhanced_literal(label);
  const std::string plain = enhanced_literal("P_I");
  for (std::size_t at = out.find(plain); at != std::string::npos; at = out.find(plain, at))
    out.replace(at, plain.size(), "{/:Italic P}_{I}");
  return out;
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

std::vector<RunGroup> group_runs(const std::vector<RunData>& runs) {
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
      for (const auto& [k, v] : point)
        g.label += (g.label.empty() ? "" : ", ") + k.substr(k.find('.') + 1) + " = " + v;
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
    return k ? r.k_mean : r.tip_y;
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

// Draws `script` in `dir` into `image` (its format: "png" or "pdf") through a temporary file.
// False, with a message, on failure.
bool draw(const std::string& gnuplot, const fs::path& dir, const std::string& script,
          const std::string& image, const std::string& format, std::ostream& log) {
  const fs::path final_image = dir / image;
  const std::string tmp = temp_path(final_image).filename().string();
  std::error_code ec;
  const fs::path tmp_path = dir / tmp;
  // gnuplot opens its output following links: only a fresh name, and only over a regular file.
  try {
    check_regular_target(final_image);
    if (fs::is_symlink(tmp_path, ec) || fs::exists(tmp_path, ec)) fs::remove(tmp_path, ec);
  } catch (const IoError& e) {
    log << "aerofrac figures: " << e.what() << "\n";
    return false;
  }
  log.flush();
  const int status =
      run_gnuplot(gnuplot, dir, {"-e", "outfile='" + tmp + "'; format='" + format + "'", script});
  if (status != 0) {
    log << "aerofrac figures: gnuplot failed on " << (dir / script).string() << " (exit " << status
        << ")\n";
    fs::remove(tmp_path, ec);
    return false;
  }
  if (!fs::is_regular_file(tmp_path, ec) || fs::file_size(tmp_path, ec) == 0) {
    log << "aerofrac figures: gnuplot wrote no image for " << (dir / script).string() << "\n";
    fs::remove(tmp_path, ec);
    return false;
  }
  fs::rename(tmp_path, final_image, ec);
  if (ec) {
    log << "aerofrac figures: cannot rename " << tmp_path.string() << ": " << ec.message() << "\n";
    fs::remove(tmp_path, ec);
    return false;
  }
  return true;
}

struct PlotOutcome {
  FigureRecord record;
  bool write_failed = false;
  bool plot_failed = false;
};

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
                        const BetaFit& beta) {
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
        "(fitted between the dashed lines)",
        beta.beta, beta.beta_uncertainty);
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
    gp += fmt::format("array label[{}] = [", labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i)
      gp += (i ? ", " : "") + gnuplot_string(typeset_label(labels[i]));
    gp += "]\n";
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
                           const BetaFit& beta, const FiguresOptions& opt,
                           const std::string& gnuplot, std::ostream& log) {
  PlotOutcome o;
  o.record.id = lp.id;
  o.record.png = lp.stem + ".png";
  o.record.pdf = lp.stem + ".pdf";
  o.record.csv = lp.stem + ".csv";
  o.record.script = lp.stem + ".gp";
  o.record.note = lp.note;
  std::vector<std::string> labels;
  const std::string csv = plot_csv(lp, groups, &labels);
  const std::string gp = plot_script(lp, labels, beta);
  const fs::path dir = opt.out_dir;
  if (!write_atomic(dir / o.record.csv, csv, log) ||
      !write_atomic(dir / o.record.script, gp, log)) {
    o.write_failed = true;
    o.record.note = "could not write its files";
    return o;
  }
  if (labels.empty()) {
    o.record.note = "no data to draw: " + lp.note;
    log << "aerofrac figures: " << lp.stem << ": no run has data for it; CSV and script written, "
        << "no image\n";
    return o;
  }
  if (gnuplot.empty()) {
    // --gnuplot "" asks for the data and scripts only: not a failure. A gnuplot that was asked
    // for and not found is.
    o.plot_failed = !opt.gnuplot.empty();
    o.record.note = std::string(opt.gnuplot.empty() ? "drawing turned off" : "gnuplot not found") +
                    ": run `gnuplot " + o.record.script + "` in this folder";
    return o;
  }
  if (!draw(gnuplot, dir, o.record.script, o.record.png, "png", log) ||
      !draw(gnuplot, dir, o.record.script, o.record.pdf, "pdf", log)) {
    o.plot_failed = true;
    o.record.note = "gnuplot failed: " + lp.note;
    return o;
  }
  o.record.drawn = true;
  return o;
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

// A file name inside the output folder; null when not applicable.
ordered_json file_or_null(const std::string& name) {
  return name.empty() ? ordered_json(nullptr) : ordered_json(name);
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

// figures.json's "figures" list.
ordered_json figure_list_json(const std::vector<FigureRecord>& all) {
  ordered_json list = ordered_json::array();
  for (const FigureRecord& f : all)
    list.push_back({{"id", f.id},
                    {"png", file_or_null(f.png)},
                    {"pdf", file_or_null(f.pdf)},
                    {"csv", file_or_null(f.csv)},
                    {"script", file_or_null(f.script)},
                    {"drawn", f.drawn},
                    {"note", f.note}});
  return list;
}

// figures.json: what made it, the fit, the groups, the runs, the figures, the warnings.
std::string figures_json(const ordered_json& provenance, const BetaFit& b, const SeedBetas& sb,
                         const EarlyWindow& w, const std::vector<RunGroup>& groups,
                         const std::vector<RunData>& runs, const std::vector<FigureRecord>& all,
                         const std::vector<std::string>& warnings) {
  ordered_json j;
  j["aerofrac"] = provenance;
  j["beta_fit"] = beta_json(b, sb, w);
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
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec || !fs::is_directory(opt.out_dir)) {
    log << "aerofrac figures: cannot make the output folder " << opt.out_dir.string() << "\n";
    res.exit_code = 1;
    return res;
  }
  const std::vector<RunGroup> groups = group_runs(runs);
  std::vector<std::string> warnings = group_warnings(runs, groups);
  std::vector<TipCurve> curves;
  for (const RunData& r : runs)
    curves.push_back(TipCurve{r.injection_pressure, r.length, r.t, r.tip_y});
  // Y_t ~ P_I^beta holds the other keys fixed: runs that also vary another key (two
  // viscosities) would give a beta of the mixture, so none is fitted.
  std::string other;
  for (const RunGroup& g : groups)
    if (other.empty() && !g.point.empty()) other = g.point.front().first;
  if (other.empty()) {
    res.beta = fit_beta_early(curves, opt.window);
  } else {
    res.beta.reason = "the runs vary " + other +
                      " besides P_I; Y_t ~ P_I^beta is fitted at one value of every other key "
                      "(make the figures of each value's runs apart)";
  }
  if (!res.beta.ok) warnings.push_back("beta not fitted: " + res.beta.reason);
  if (res.beta.ok) {
    std::vector<std::uint64_t> seeds;
    for (const RunData& r : runs) seeds.push_back(r.seed);
    // The ensemble's window times, give or take the step by which seeds' output times differ
    // (each seed's own time grid is its first run's).
    const double tol = time_tolerance(curves.front().t);
    EarlyWindow same = opt.window;
    same.t_min = res.beta.t_begin - tol, same.t_max = res.beta.t_end + tol;
    res.seed_betas = fit_beta_by_seed(curves, seeds, same);
  }
  for (const std::string& w : warnings) log << "aerofrac figures: warning: " << w << "\n";

  std::string gnuplot = find_program(opt.gnuplot);
  if (gnuplot.empty()) {
    log << "aerofrac figures: "
        << (opt.gnuplot.empty() ? std::string("drawing turned off")
                                : "gnuplot not found (looked for '" + opt.gnuplot +
                                      "'; on Debian: sudo apt-get install gnuplot-nox)")
        << ": writing the CSVs and gnuplot scripts only; draw later with `gnuplot FILE.gp` in "
        << opt.out_dir.string() << "\n";
  }

  bool write_failed = false, plot_failed = false;
  for (const LinePlot& lp : line_plots()) {
    PlotOutcome o = make_line_plot(lp, groups, res.beta, opt, gnuplot, log);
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
  const std::string j =
      figures_json(opt.provenance, b, res.seed_betas, opt.window, groups, runs, all, warnings);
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
