#pragma once
// app/ is the command line: it may include every other folder.
#include <CLI/CLI.hpp>

namespace af::app {

// Each subcommand lives in its own cmd_*.cpp and registers itself on the top-level CLI11 app.
// A subcommand's callback stores its process exit code in `exit_code` (0 ok, 2 bad input, 1
// runtime failure) and never calls std::exit, so that main can flush and clean up.
void register_run_command(CLI::App& app, int& exit_code);
void register_bench_command(CLI::App& app, int& exit_code);
void register_movie_command(CLI::App& app, int& exit_code);     // cmd_render.cpp
void register_montage_command(CLI::App& app, int& exit_code);   // cmd_render.cpp
void register_export_command(CLI::App& app, int& exit_code);    // cmd_export.cpp
void register_figures_command(CLI::App& app, int& exit_code);   // cmd_figures.cpp
void register_sweep_command(CLI::App& app, int& exit_code);     // cmd_sweep.cpp
void register_tradeoff_command(CLI::App& app, int& exit_code);  // cmd_tradeoff.cpp

}  // namespace af::app
