// `aerofrac figures RUN... --out DIR`: the paper's figures from finished (or running) run folders.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/figures.hpp"
#include "app/commands.hpp"
#include "render/montage.hpp"

namespace af::app {

namespace {

struct FiguresArgs {
  std::vector<std::string> runs;
  std::string out;
  analysis::EarlyWindow window;
  std::string gnuplot = "gnuplot";
  std::vector<double> montage_times;  // s
};

// Figs. 2 and 3 from the frames the runs wrote (the renderer's montage). One row per P_I: the
// first seed of each, since a montage of every seed would bury the pressure trend. Columns:
// the given times, else five times evenly spread up to the end of the shortest run. A run
// without frames (render.enabled = false) leaves the montage undrawn, with a message; that is not
// an error of the command.
std::vector<analysis::FigureRecord> make_montages(const std::vector<analysis::RunData>& runs,
                                                  std::vector<double> times,
                                                  const std::filesystem::path& out_dir) {
  std::vector<std::filesystem::path> dirs;
  double t_end = std::numeric_limits<double>::infinity();
  for (const analysis::PressureGroup& g : analysis::group_by_pressure(runs)) {
    dirs.push_back(g.runs.front()->dir);
    for (const analysis::RunData* r : g.runs) t_end = std::min(t_end, r->t.back());
  }
  if (times.empty())
    for (int c = 1; c <= 5; ++c) times.push_back(t_end * c / 5.0);
  std::vector<analysis::FigureRecord> out;
  for (auto [id, kind, png] : {std::tuple{"fig2", "density", "fig2_density.png"},
                               {"fig3", "pressure", "fig3_pressure.png"}}) {
    analysis::FigureRecord r;
    r.id = id;
    r.png = png;
    std::string error;
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    try {
      r.drawn = render::make_montage(dirs, times, kind, out_dir / png, &error);
    } catch (const std::exception& e) {
      r.drawn = false;
      error = e.what();
    }
    std::string when;
    for (double t : times) when += (when.empty() ? "" : ", ") + fmt::format("{:g}", t * 1e3);
    if (r.drawn) {
      r.note = std::string(kind) +
               " montage: one row per P_I (first seed), columns at t = " + when + " ms";
    } else {
      r.png.clear();
      r.note = std::string(kind) + " montage not made: " + error;
      std::cerr << "aerofrac figures: " << id << " (" << kind << " montage) not made: " << error
                << "\n";
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

void register_figures_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<FiguresArgs>();
  CLI::App* cmd = app.add_subcommand(
      "figures",
      "Make the paper's figures from run folders: fig4_tip.png (Y_t(t) per P_I), "
      "fig5_tip_scaled.png (Y_t / sqrt(P_I)), fig6_k_mean.png (<k>(t)), each with its CSV and "
      "gnuplot script, and figures.json with the fitted beta of Y_t ~ P_I^beta. Runs with the "
      "same gas.injection_pressure are seeds of one scene: their mean and min-max band are drawn.");
  cmd->add_option("runs", args->runs, "Run folders (each holds scene.toml and metrics.csv)")
      ->required();
  cmd->add_option("--out", args->out, "Output folder (made if missing)")->required();
  cmd->add_option("--fit-t-min", args->window.t_min, "Earliest time (s) of the beta fit window")
      ->capture_default_str();
  cmd->add_option("--fit-t-max", args->window.t_max,
                  "Latest time (s) of the beta fit window (the paper: f(t) almost linear for "
                  "t < 0.01 s)")
      ->capture_default_str();
  cmd->add_option("--fit-y-max", args->window.y_max_fraction,
                  "The fit window ends once a run's Y_t reaches this fraction of the cell length")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--fit-stall", args->window.stall_fraction,
                  "The fit window ends once a run's Y_t reaches this fraction of its own largest "
                  "Y_t (its fingers have stopped); above 1 turns this off")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--montage-times", args->montage_times,
                  "Times (s, comma-separated) of the montage columns (figs. 2 and 3); default: "
                  "five times evenly spread up to the end of the shortest run")
      ->delimiter(',');
  cmd->add_option("--gnuplot", args->gnuplot,
                  "gnuplot program (name in PATH or path); empty: write CSVs and scripts only")
      ->capture_default_str();

  cmd->callback([args, &exit_code]() {
    if (!(args->window.t_max > args->window.t_min)) {
      std::cerr << "aerofrac figures: --fit-t-max (" << args->window.t_max
                << ") must be above --fit-t-min (" << args->window.t_min << ")\n";
      exit_code = 2;
      return;
    }
    std::vector<std::filesystem::path> dirs(args->runs.begin(), args->runs.end());
    std::string error;
    auto runs = analysis::load_runs(dirs, &error);
    if (!runs) {
      std::cerr << "aerofrac figures: " << error << "\n";
      exit_code = 2;
      return;
    }
    analysis::FiguresOptions opt;
    opt.out_dir = args->out;
    opt.window = args->window;
    opt.gnuplot = args->gnuplot;
    opt.extra = make_montages(*runs, args->montage_times, opt.out_dir);
    analysis::FiguresResult res = analysis::write_figures(*runs, opt, std::cerr);
    exit_code = res.exit_code;
  });
}

}  // namespace af::app
