#pragma once
// sweep/ may include core/, io/, scene/, analysis/ and its own headers; never app/.
//
// The sweep's process pool: the plan's unfinished runs, `jobs` at a time, each one another
// aerofrac process (`aerofrac sweep FILE --only NAME ...`, core/process.hpp's spawn), so that
// one run's crash does not end the sweep and each run starts from a clean process. Each run's
// stdout and stderr go to OUT/logs/NAME.log (a fresh log for a fresh run, a resumed run's goes
// on). SIGINT/SIGTERM to the sweep stop starting runs and, after a grace time, send each running
// run one SIGTERM: it writes a checkpoint and stops; the next sweep resumes it.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sweep/run_state.hpp"
#include "sweep/sweep_plan.hpp"

namespace af::sweep {

struct PoolOptions {
  std::filesystem::path out;  // the sweep folder (its logs/ is made by the caller)
  int jobs = 1;
  // Each run is `program args... --only NAME`.
  std::string program;
  std::vector<std::string> args;
};

// Runs every run not finished; returns the sweep's exit code: 0, 1 (a run failed or was stopped
// from outside, its own SIGTERM), 128 + the signal that stopped the sweep.
int run_pool(const std::vector<PlannedRun>& runs, const std::vector<RunState>& states,
             const PoolOptions& options);

// In a run the pool started (`--only` with the pool's environment entry): ends with the pool
// (SIGTERM when it dies), and at once when it has already died. Does nothing otherwise.
void follow_pool_parent();

}  // namespace af::sweep
