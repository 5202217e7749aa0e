#include "figures/make_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <ostream>
#include <tuple>

#include "analysis/radial_figures.hpp"
#include "core/version.hpp"
#include "render/montage.hpp"

namespace af::figures {

namespace {

namespace fs = std::filesystem;

// Figs. 2 and 3 from the frames the runs wrote (the renderer's montage). One row per group (a P_I
// or a point of the varied keys): the first seed of each, since a montage of every seed would
// bury the trend. Columns:
// the given times, else five frames on the output grid evenly spread up to the end of the
// shortest run (the montage's own default); each panel is labelled, and the note lists, the
// time of the frame shown. A time with no frame within half an output interval leaves the
// montage undrawn with the montage's message, as does a run without frames
// (render.enabled = false); neither is an error of the command.
std::vector<analysis::FigureRecord> make_montages(const std::vector<analysis::RunData>& runs,
                                                  const std::vector<double>& times,
                                                  const fs::path& out_dir, std::ostream& log) {
  std::vector<fs::path> dirs;
  for (const analysis::RunGroup& g : analysis::group_runs(runs))
    dirs.push_back(g.runs.front()->dir);
  std::vector<analysis::FigureRecord> out;
  for (auto [id, kind, png] : {std::tuple{"fig2", "density", "fig2_density.png"},
                               {"fig3", "pressure", "fig3_pressure.png"}}) {
    analysis::FigureRecord r;
    r.id = id;
    r.png = png;
    std::string error;
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    std::vector<double> shown;
    try {
      r.drawn = render::make_montage(dirs, times, kind, out_dir / png, &error, {}, &shown);
    } catch (const std::exception& e) {
      r.drawn = false;
      error = e.what();
    }
    std::string when;
    for (double t : shown) when += (when.empty() ? "" : ", ") + fmt::format("{:g}", t * 1e3);
    if (r.drawn) {
      r.note = std::string(kind) +
               " montage: one row per group of runs (a P_I or a point; its first seed), columns at "
               "t = " +
               when + " ms";
    } else {
      r.png.clear();
      r.note = std::string(kind) + " montage not made: " + error;
      log << "aerofrac figures: " << id << " (" << kind << " montage) not made: " << error << "\n";
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

int make_figures(const FiguresRequest& req, std::ostream& log) {
  if (auto e = analysis::window_error(req.window)) {
    log << "aerofrac figures: " << *e << "\n";
    return 2;
  }
  std::string error;
  auto runs = analysis::load_runs(req.runs, &error);
  if (!runs) {
    log << "aerofrac figures: " << error << "\n";
    return 2;
  }
  // A radial run's table has its own columns and figures: the runs given are one shape or the
  // other.
  const auto radial = std::count_if(runs->begin(), runs->end(),
                                    [](const analysis::RunData& r) { return r.radial; });
  if (radial > 0 && radial < static_cast<long>(runs->size())) {
    log << "aerofrac figures: " << radial << " of the " << runs->size()
        << " runs are radial (cell.shape = \"radial\") and the rest channels: make the figures "
           "of each shape apart\n";
    return 2;
  }
  analysis::FiguresOptions opt;
  opt.out_dir = req.out_dir;
  opt.window = req.window;
  opt.gnuplot = req.gnuplot;
  opt.key_units = req.key_units;
  opt.extra = make_montages(*runs, req.montage_times, opt.out_dir, log);
  opt.provenance = provenance_object();
  if (radial > 0) return analysis::write_radial_figures(*runs, opt, log).exit_code;
  return analysis::write_figures(*runs, opt, log).exit_code;
}

}  // namespace af::figures
