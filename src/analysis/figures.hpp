#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "analysis/gnuplot.hpp"
#include "analysis/power_law_fit.hpp"
#include "analysis/run_data.hpp"

namespace af::analysis {

// Reads every run folder, sorted by P_I, then seed, then folder name (so the output does not
// depend on the order given). nullopt and *error naming the file on bad input.
std::optional<std::vector<RunData>> load_runs(const std::vector<std::filesystem::path>& dirs,
                                              std::string* error);

// Runs with the same P_I (relative difference below 1e-9) and different seeds: one scene.
struct PressureGroup {
  double injection_pressure = 0.0;   // Pa
  std::vector<const RunData*> runs;  // by seed
};
std::vector<PressureGroup> group_by_pressure(const std::vector<RunData>& runs);

// The mean and spread over a group's seeds of one metric. The time grid is the output times of
// the group's first seed inside the range every seed covers, the others interpolated linearly
// onto it; a time is kept only when every seed has a value there (for k_mean: > 0 on both
// bracketing outputs, since 0 means "no finger yet").
struct SeedStats {
  std::vector<double> t, mean, min, max, stddev;  // stddev: sample (n - 1), 0 for one seed
  int seeds = 0;
};
enum class Metric { tip_y, k_mean };
SeedStats seed_stats(const PressureGroup& g, Metric m);

// One figure the command produced or tried to produce.
struct FigureRecord {
  std::string id;   // "fig4", ...
  std::string png;  // file names inside the output folder; empty when not applicable
  std::string csv;
  std::string script;
  bool drawn = false;  // the PNG exists
  std::string note;    // what it shows, or why it was not drawn
};

struct FiguresOptions {
  std::filesystem::path out_dir;
  EarlyWindow window;
  // The gnuplot program: a name looked up in PATH or a path. Empty: write the CSVs and scripts
  // but do not draw.
  std::string gnuplot = "gnuplot";
  // Figures made by the caller (the density and pressure montages), recorded in figures.json.
  std::vector<FigureRecord> extra;
};

struct FiguresResult {
  int exit_code =
      0;  // 0 ok; 1 when a file could not be written or a gnuplot asked for is missing or failed
  BetaFit beta;
  std::vector<FigureRecord> figures;
};

// Writes, in out_dir, figs. 4 to 6 (PNG, CSV and gnuplot script each) and figures.json (beta, its
// window and uncertainty, per-run and per-P_I summaries, the figure list). Every file goes to a
// temporary name first and is renamed. Messages go to `log`.
FiguresResult write_figures(const std::vector<RunData>& runs, const FiguresOptions& opt,
                            std::ostream& log);

}  // namespace af::analysis
