#include "tradeoff/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "analysis/gnuplot.hpp"
#include "io/atomic_file.hpp"

namespace af::tradeoff {
namespace fs = std::filesystem;

std::string fmt_e(double v) {
  return std::isnan(v) ? "-" : fmt::format("{:.3g}", v);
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

}  // namespace af::tradeoff
