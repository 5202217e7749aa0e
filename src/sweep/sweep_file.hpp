#pragma once
// sweep/ may include core/, io/, scene/, analysis/ and its own headers; never app/.
//
// A sweep file (TOML, every key optional; paths relative to the sweep file):
//   scenes = ["../paper/PI50kPa.toml", ...]  # default: the six of configs/paper/
//   cell = 0.025                # m, cell.width and cell.length (or width = ..., length = ...)
//   end_time = 0.0025           # s, run.end_time
//   output_interval = 1.25e-4   # s, run.output_interval
//   seeds = 3                   # seeds 1, 2, 3 (or a list: seeds = [1, 7]); run.seed
//   set = ["render.movie=false"]  # any scene key, as with `aerofrac run --set`
//   [grid]                      # any scene keys over lists: every combination is a point
//   "gas.viscosity" = [1.8e-5, 1.8e-2]      # (or [grid.gas] viscosity = [...])
//   "gas.injection_pressure" = [1e5, 2e5]
//   [[points]]                  # explicit points, each a table of scene keys, after the grid's
//   "gas.viscosity" = 1.8e-5
//   "gas.injection_pressure" = 3e5
//   [figures]                   # the options of `aerofrac figures`
//   montage_times = [5e-4, 1e-3]   fit_t_min = 0.0   fit_t_max = 0.01   fit_y_max = 0.8
//   fit_stall = 0.9
// The runs are scenes x points x seeds. Without `scenes`, a sweep with [grid] or [[points]] runs
// the built-in default scene, one without them the six paper scenes. Keys within a table are
// read in name order (TOML tables are not ordered): the grid's first key by name varies slowest.
// `aerofrac sweep --help` and docs/guide/sweeps.md say the same for users.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include "core/error.hpp"

#include "analysis/power_law_fit.hpp"

namespace af::sweep {

// A bad sweep file or plan: the message names the file, line and key ("FILE:LINE: key 'K': ...").
class SweepError : public Error {
 public:
  explicit SweepError(const std::string& what) : Error(what, ExitCode::bad_input) {}
};

// One scene-key override and the sweep-file line it came from.
struct Override {
  std::string assignment;  // key=value, as for --set
  std::string at;          // file:line
  std::string sweep_key;   // the sweep key that made it
};

// The [figures] table: only the keys the file gives (the others keep the figures' defaults).
struct FigureKeys {
  std::vector<double> montage_times;  // s; empty: the figures' default columns
  std::optional<double> fit_t_min, fit_t_max, fit_y_max, fit_stall;
  // The figures' fit window with these keys over its defaults.
  analysis::EarlyWindow window() const;
};

// One point of the grid or of [[points]]: a value for each varied key (an override each).
struct Point {
  std::vector<Override> values;
};

// The most runs a sweep may plan (scenes x points x seeds): each is a run folder, a child
// process and a row of every table; a larger study is several sweeps.
inline constexpr double kMaxSweepRuns = 10000;

struct SweepDef {
  std::filesystem::path file;
  struct SceneRef {
    std::filesystem::path path;  // empty: the built-in default scene
    std::string at;              // file:line of its entry (line 1 for the default scenes)
  };
  std::vector<SceneRef> scenes;
  std::vector<Override> overrides;   // cell, width, length, end_time, output_interval, set
  std::vector<std::uint64_t> seeds;  // empty: each scene's own run.seed
  // The scene keys [grid] and [[points]] vary (the grid's by name, then those only explicit
  // points give) and their points: the grid's (its first key slowest), then the explicit ones.
  // Empty: one point, no key varied.
  std::vector<std::string> varied;
  std::vector<Point> points;
  FigureKeys figures;
};

// Reads and checks a sweep file: types, ranges, unknown keys, scene files that exist, each
// override against the built-in scene, the [figures] fit window (before any run, not at the end).
// Without `scenes`, the *.toml of ../paper/ beside the file, else of configs/paper/ below the
// working folder. Throws SweepError.
SweepDef parse_sweep(const std::filesystem::path& file);

}  // namespace af::sweep
