#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <filesystem>
#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/fingering.hpp"
#include "analysis/gnuplot.hpp"
#include "analysis/power_law_fit.hpp"
#include "analysis/run_data.hpp"

namespace af::analysis {

// Reads every run folder, sorted by P_I, then seed, then folder name (so the output does not
// depend on the order given). nullopt and *error naming the file on bad input.
std::optional<std::vector<RunData>> load_runs(const std::vector<std::filesystem::path>& dirs,
                                              std::string* error);

// The runs of one point: the same value of every varied key (a key whose value differs between
// the runs given), and different seeds. What is not a point's key: run.seed, the length and
// output grid of a run (run.end_time, run.output_interval, run.stop_after_tip_stall), its
// checkpoints, dumps and frames (run.checkpoint_*, run.dump_*, render.*) and grains.from_kind
// and grains.from_hash (they follow grains.from). P_I compares with a relative tolerance of 1e-9.
// A sweep of P_I alone gives one group per P_I, as before grids; seeds of a point are averaged,
// other points are separate curves.
struct RunGroup {
  double injection_pressure = 0.0;  // Pa
  // The varied keys other than gas.injection_pressure, with this group's values.
  std::vector<std::pair<std::string, std::string>> point;
  std::string label;                 // "P_I = 200 kPa, viscosity = 0.018"
  std::vector<const RunData*> runs;  // by seed
};
// Groups in the order of load_runs (P_I, then seed and folder name of their first run). With
// `units` (a key's SI unit by its name, "gas.viscosity" -> "Pa s"), each value in a label is
// followed by its key's unit.
std::vector<RunGroup> group_runs(const std::vector<RunData>& runs,
                                 const std::map<std::string, std::string>* units = nullptr);

// The mean and spread over a group's seeds of one metric. The time grid is the output times of
// the group's first seed inside the range every seed covers, the others interpolated linearly
// onto it; a time is kept only when every seed has a value there (for k_mean: > 0 on both
// bracketing outputs, since 0 means "no finger yet").
struct SeedStats {
  std::vector<double> t, mean, min, max, stddev;  // stddev: sample (n - 1), 0 for one seed
  int seeds = 0;
};
enum class Metric { tip_y, k_mean, tip_radius };  // tip_radius: a radial run's R_t
SeedStats seed_stats(const RunGroup& g, Metric m);

// One figure the command produced or tried to produce.
struct FigureRecord {
  std::string id;   // "fig4", ...
  std::string png;  // file names inside the output folder; empty when not applicable
  std::string pdf;  // the same figure for a paper (vector where gnuplot draws it)
  std::string csv;
  std::string script;
  bool drawn = false;  // the PNG exists
  std::string note;    // what it shows, or why it was not drawn
};

struct FiguresOptions {
  std::filesystem::path out_dir;
  // figures.json's "aerofrac": what made the figures (the caller's provenance_object()); null
  // when not given.
  nlohmann::ordered_json provenance;
  EarlyWindow window;
  // The gnuplot program: a name looked up in PATH or a path. Empty: write the CSVs and scripts
  // but do not draw.
  std::string gnuplot = "gnuplot";
  // Figures made by the caller (the density and pressure montages), recorded in figures.json.
  std::vector<FigureRecord> extra;
  // The SI unit of each scene key ("gas.viscosity" -> "Pa s") for the curves' labels; the
  // caller gives it (analysis/ does not know the scene's keys). Empty: values without units.
  std::map<std::string, std::string> key_units;
};

struct FiguresResult {
  int exit_code =
      0;  // 0 ok; 1 when a file could not be written or a gnuplot asked for is missing or failed
  BetaFit beta;
  SeedBetas seed_betas;  // beta seed by seed over beta's window (empty unless beta.ok)
  // beta is fitted over the runs that finger; this one over all runs, when some do not (else
  // not ok). For comparison only: no figure's key prints it.
  BetaFit beta_all_runs;
  std::vector<FingeringClass> fingering;  // per run, in the order of `runs`
  // v ~ P_I^gamma of the tip speed on the linear stretch (analysis/tip_speed.hpp) over the runs
  // that finger; nullopt when it cannot be fitted.
  std::optional<PowerLawFit> speed_exponent;
  std::vector<FigureRecord> figures;
};

// Writes, in out_dir, figs. 4 to 6 (PNG, CSV and gnuplot script each; one curve per group),
// fig. 7 (beta(t)), fig. 8 (the tip speed against P_I) and figures.json (beta, its window and
// uncertainty, which runs finger, the tip speeds and their exponent, per-run and per-group
// summaries, the figure list). Every file goes to a
// temporary name first and is renamed. Messages go to `log`.
FiguresResult write_figures(const std::vector<RunData>& runs, const FiguresOptions& opt,
                            std::ostream& log);

}  // namespace af::analysis
