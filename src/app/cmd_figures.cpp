// `aerofrac figures RUN... --out DIR`: the paper's figures from finished (or running) run folders.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "analysis/figures.hpp"
#include "app/commands.hpp"

namespace af::app {

namespace {

struct FiguresArgs {
  std::vector<std::string> runs;
  std::string out;
  analysis::EarlyWindow window;
  std::string gnuplot = "gnuplot";
};

// TODO(montage): figs. 2 and 3 (density and pressure montages) come from the renderer's
// af::render::make_montage, declared in src/render/montage.hpp once it lands. Until then they
// are recorded in figures.json as not drawn, and the message says so.
std::vector<analysis::FigureRecord> make_montages(const std::vector<analysis::RunData>& runs,
                                                  const std::string& out_dir) {
  std::vector<analysis::FigureRecord> out;
  for (auto [id, what] : {std::pair{"fig2", "density"}, {"fig3", "pressure"}}) {
    analysis::FigureRecord r;
    r.id = id;
    r.note = std::string("TODO: the ") + what +
             " montage needs the renderer's make_montage (src/render/montage.hpp), not built in "
             "yet";
    std::cerr << "aerofrac figures: " << id << " (" << what
              << " montage) not made: the renderer's montage is not built in yet\n";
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
    opt.extra = make_montages(*runs, args->out);
    analysis::FiguresResult res = analysis::write_figures(*runs, opt, std::cerr);
    exit_code = res.exit_code;
  });
}

}  // namespace af::app
