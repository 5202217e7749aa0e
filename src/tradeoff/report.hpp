#pragma once
// The tradeoff's report: one row per setting, the convergence sentence, the plot's data file and
// its gnuplot script (tradeoff.dat is what the plot is always drawn from: --replot too).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tradeoff/ladder.hpp"

namespace af::tradeoff {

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

// "1.23e-05", or "-" for NaN (a column a run did not fill).
std::string fmt_e(double v);

const Row* find_row(const std::vector<Row>& rows, const std::string& name);

// Is the reference converged? The sentence of tradeoff.md that says it (empty without the
// `finer` row or a cheaper setting).
std::string convergence_text(const std::vector<Row>& rows, double ref_wall);

// One point of the plot, as tradeoff.dat holds it: the plot is drawn from that file alone, so
// `aerofrac tradeoff --replot --out DIR` can draw it again where the runs are gone.
struct PlotPoint {
  std::string name;
  double wall = 0, e_tip = 0, e_p = 0, b_tip = 0, b_prof = 0;
};

std::string plot_data(const std::vector<PlotPoint>& points, double ref_wall, std::size_t seeds);
std::string plot_script(const std::vector<PlotPoint>& points, double ref_wall, std::size_t seeds);

// tradeoff.dat read back: its points, the reference's wall time and the seeds. The plot is always
// drawn from this (a run's own plot too), so --replot gives the same script as the run.
struct PlotData {
  std::vector<PlotPoint> points;
  double ref_wall = 0;
  unsigned long long seeds = 0;
};

// The parsed data, or an error naming the line (empty on success).
std::string parse_plot_data(const std::string& text, const std::string& where, PlotData* out);

// tradeoff.png and .pdf from DIR/tradeoff.gp with gnuplot; false (said) when it is missing or
// fails.
bool draw_plot(const std::filesystem::path& dir);
// --replot: tradeoff.gp and the plots again from DIR/tradeoff.dat (the runs may be gone); the
// exit code.
int replot(const std::filesystem::path& dir);

}  // namespace af::tradeoff
