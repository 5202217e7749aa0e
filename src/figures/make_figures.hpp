#pragma once
// figures/ may include core/, io/, analysis/, render/ and its own headers; never app/.
#include <filesystem>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/figures.hpp"

namespace af::figures {

// What `aerofrac figures RUN... --out DIR [options]` asks for.
struct FiguresRequest {
  std::vector<std::filesystem::path> runs;  // run folders (scene.toml, metrics.csv, frames/)
  std::filesystem::path out_dir;
  analysis::EarlyWindow window;  // the window of the fit of beta
  // gnuplot: a name in PATH or a path; empty: the CSVs and scripts only.
  std::string gnuplot = "gnuplot";
  std::vector<double> montage_times;  // s; empty: five times up to the end of the shortest run
  // Each scene key's SI unit, for the curves' labels (analysis::FiguresOptions::key_units).
  std::map<std::string, std::string> key_units;
};

// Figs. 2 to 6 and figures.json into out_dir (analysis::write_figures and the montages of the
// runs' frames). Messages go to `log`, each "aerofrac figures: ...". Returns the exit code: 0 ok,
// 1 a file could not be written or a gnuplot asked for is missing or failed, 2 bad input (a
// run folder, a file or the window; nothing written).
int make_figures(const FiguresRequest& req, std::ostream& log);

}  // namespace af::figures
