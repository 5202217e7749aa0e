// aerofrac: gas injected into a confined granular layer. The command line.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>

#include "app/commands.hpp"
#include "core/version.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "scene/scene_parser.hpp"

int main(int argc, char** argv) {
  // OpenMP threads wait at barriers by spinning unless told otherwise, and libgomp reads
  // OMP_WAIT_POLICY when it loads, before main. Beside one other busy process, a spinning thread
  // holds the core its partner needs: the paper run's late step at 2 threads took 27.5 ms instead
  // of 12.4 with passive waiting, while on an idle machine the two were the same within noise
  // (9.2 and 9.3 ms; bench/RESULTS.md). So unless the user chose a policy, start again with
  // passive waiting (the same process: exec keeps the pid). If the exec fails, go on as is.
  if (!std::getenv("OMP_WAIT_POLICY") && ::setenv("OMP_WAIT_POLICY", "PASSIVE", 1) == 0)
    ::execv("/proc/self/exe", argv);
  CLI::App app{"aerofrac: aerofractures in a Hele-Shaw cell (grains + compressible gas)"};
  app.require_subcommand(1);
  const std::string version = std::string("aerofrac ") + af::version() + " (" + af::commit() +
                              ")\nbuilt with " + af::build_flags();
  app.set_version_flag("--version", version,
                       "Print the version, commit and build flags, then exit");
  int exit_code = 0;
  af::app::register_run_command(app, exit_code);
  af::app::register_bench_command(app, exit_code);
  af::app::register_movie_command(app, exit_code);
  af::app::register_montage_command(app, exit_code);
  af::app::register_export_command(app, exit_code);
  af::app::register_figures_command(app, exit_code);
  af::app::register_sweep_command(app, exit_code);
  af::app::register_tradeoff_command(app, exit_code);
  // The callbacks run inside parse: whatever a command did not catch ends here, as a message and
  // the exit code of its kind (2 bad input, 1 a failure), never in std::terminate.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const af::SceneError& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    return 2;
  } catch (const af::CheckpointError& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    return 2;
  } catch (const af::RunFolderError& e) {  // a folder another process holds
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    return 2;
  } catch (const af::IoError& e) {
    std::fprintf(stderr, "aerofrac: output failed: %s\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "aerofrac: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "aerofrac: stopped by an unknown error\n");
    return 1;
  }
  return exit_code;
}
