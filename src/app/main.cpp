// aerofrac: gas injected into a confined granular layer. The command line.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>

#include "app/commands.hpp"
#include "app/report_error.hpp"
#include "core/parallel.hpp"
#include "core/version.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "scene/scene_parser.hpp"

namespace {

// OMP_NUM_THREADS as --threads takes it (1 to af::kMaxThreads): libgomp would start whatever it
// says (100,000 threads crash after the run folder is claimed). Its list form ("4,2") counts by
// its first entry. An empty value is OpenMP's default.
bool omp_threads_ok() {
  const char* v = std::getenv("OMP_NUM_THREADS");
  if (!v || !*v) return true;
  const std::string s(v);
  const std::string first = s.substr(0, s.find(','));
  const auto b = first.find_first_not_of(" \t"), e = first.find_last_not_of(" \t");
  const std::string n = b == std::string::npos ? "" : first.substr(b, e - b + 1);
  if (n.empty() || n.size() > 9 || n.find_first_not_of("0123456789") != std::string::npos ||
      std::stol(n) < 1 || std::stol(n) > af::kMaxThreads) {
    std::fprintf(stderr,
                 "aerofrac: OMP_NUM_THREADS=%s: give a thread count from 1 to %d (or unset it; "
                 "--threads N sets it for one command)\n",
                 af::clip_for_message(s).c_str(), af::kMaxThreads);
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (!omp_threads_ok()) return 2;
  // A write past `ulimit -f` fails with EFBIG, as on a full disk (a message, the last checkpoint
  // kept), instead of SIGXFSZ killing the run half way through a file.
  std::signal(SIGXFSZ, SIG_IGN);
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
  } catch (...) {
    return af::app::report_error();
  }
  return exit_code;
}
