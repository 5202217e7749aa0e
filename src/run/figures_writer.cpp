#include "run/figures_writer.hpp"

#include "figures/make_figures.hpp"
#include "io/run_files.hpp"

namespace af::run {

int FiguresWriter::write(const std::filesystem::path& dir, std::ostream& log) {
  figures::FiguresRequest req;
  req.runs = {dir};
  req.out_dir = dir / run_file::kFigures;
  return figures::make_figures(req, log);
}

}  // namespace af::run
