#pragma once
// RUN/figures/ (io/run_files.hpp's "figures"), with run.figures: the run's own figures, drawn
// once the run has ended, as `aerofrac figures RUN --out RUN/figures` draws them (for a radial
// run R_t(t), R_t against P_I, the fingers against the radius and the fractal dimensions; for a
// channel Figs. 4 to 8 of its one run), the montages of its frames with them.
#include <filesystem>
#include <ostream>

namespace af::run {

struct FiguresWriter {
  static constexpr const char* kFiles = "figures";  // its entry in io/run_files.hpp
  // 0, or the figures command's exit code (1: a file or gnuplot failed; 2: the folder could not
  // be read); what went wrong is said on `log`. The run is complete either way.
  static int write(const std::filesystem::path& dir, std::ostream& log);
};

}  // namespace af::run
