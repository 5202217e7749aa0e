// `aerofrac figures RUN... --out DIR`: the paper's figures from finished (or running) run folders.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "figures/make_figures.hpp"
#include "scene/scene_keys.hpp"

namespace af::app {

void register_figures_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<figures::FiguresRequest>();
  auto runs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "figures",
      "Make the paper's figures from run folders: fig4_tip.png (Y_t(t) per P_I), "
      "fig5_tip_scaled.png (Y_t / sqrt(P_I)), fig6_k_mean.png (<k>(t)), each with a PDF beside "
      "it, its CSV and gnuplot script, the montages fig2_density and fig3_pressure (PNG and PDF) "
      "from the runs' frames, and figures.json with the fitted beta of Y_t ~ P_I^beta. Runs that "
      "differ only in run.seed are seeds of one point: their mean and min-max band are drawn.");
  cmd->add_option("runs", *runs, "Run folders (each holds scene.toml and metrics.csv)")->required();
  cmd->add_option("--out", *out, "Output folder (made if missing)")->required();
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

  cmd->callback([args, runs, out, &exit_code]() {
    args->runs.assign(runs->begin(), runs->end());
    args->out_dir = *out;
    args->key_units = scene_key_units();
    exit_code = figures::make_figures(*args, std::cerr);
  });
}

}  // namespace af::app
