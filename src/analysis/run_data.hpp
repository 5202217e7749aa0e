#pragma once
// analysis/ may include core/, io/ and its own headers only.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace af::analysis {

// What the figures need from one run folder (the run folder contract of issue A):
// RUN/scene.toml, the resolved scene, and RUN/metrics.csv, one row per output time.
struct RunData {
  std::filesystem::path dir;
  double injection_pressure = 0.0;  // Pa, gas.injection_pressure (required)
  std::uint64_t seed = 0;           // run.seed (0 when the scene has none)
  double length = 0.0;              // m, cell.length; 0 when the scene has none
  double width = 0.0;               // m, cell.width; 0 when the scene has none
  // cell.shape = "radial": the table has the pattern from the hole (tip_radius and the rest
  // below) and no tip_y or k_mean.
  bool radial = false;
  double hole_radius = 0.0, outer_radius = 0.0;  // m, a radial run's cell.hole_radius, .radius
  std::vector<double> t;                         // s
  std::vector<double> tip_y;                     // m
  std::vector<double> k_mean;                    // rad/m; 0 where there were no fingers
  // A radial run's (run/metrics_row.hpp's radial columns; NaN where the table has NaN).
  std::vector<double> tip_radius, finger_count, compacted_radius, dimension_box, dimension_mass;
  std::vector<double> mass_balance;  // mass_balance_rel, when the file has that column
  // The shape of the fingers (analysis/finger_shape.hpp), when the file has the columns (runs
  // from before them do not; NaN in rows a resumed run wrote before them).
  std::vector<double> gap_depth;      // m
  std::vector<double> finger_length;  // m
  std::vector<double> branch_points;  // 1
  // Every key of scene.toml ("section.key") with its value as text (a number as the shortest
  // text that reads back the same), in key order: what tells the runs of one point apart.
  std::vector<std::pair<std::string, std::string>> keys;
  std::vector<std::string> warnings;
};

// Reads RUN. Returns nullopt and sets *error to a message naming the file (and line or column)
// when the folder, a file, a key or a column is missing or a value is malformed. Time must
// increase strictly. A last line without its newline and with too few fields is taken for a
// row the run is still writing: it is left out, with a warning.
std::optional<RunData> read_run(const std::filesystem::path& dir, std::string* error);

}  // namespace af::analysis
