// aerofrac: gas injected into a confined granular layer. The command line.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"aerofrac: aerofractures in a Hele-Shaw cell (grains + compressible gas)"};
  app.require_subcommand(1);
  int exit_code = 0;
  af::app::register_run_command(app, exit_code);
  af::app::register_bench_command(app, exit_code);
  af::app::register_movie_command(app, exit_code);
  af::app::register_montage_command(app, exit_code);
  af::app::register_figures_command(app, exit_code);
  af::app::register_sweep_command(app, exit_code);
  af::app::register_tradeoff_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return exit_code;
}
