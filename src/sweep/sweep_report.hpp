#pragma once
// sweep/ may include core/, io/, scene/, setup/, analysis/ and its own headers;
// never app/. What a sweep tells a workflow engine and its user: the plan as JSON (`aerofrac
// sweep FILE --plan`, read by workflow/Snakefile: the runs, their folders and states, the
// figure groups and each run's estimated cores, memory and time) and sweep.csv (one row per
// run: its parameters and what it ended with).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/run_summary.hpp"
#include "setup/setup.hpp"
#include "sweep/run_state.hpp"
#include "sweep/sweep_plan.hpp"

namespace af::sweep {

// What one run asks of a scheduler.
struct RunResources {
  int threads = 1;
  double grains = 0.0;   // estimated, as the preflight counts them
  double steps = 0.0;    // run.end_time / dt, dt of the lightest pair (the ceiling: a stop
                         // condition ends a run sooner)
  double mem_mb = 0.0;   // the preflight's peak estimate, with a margin
  double minutes = 0.0;  // steps x grains at the measured late-phase cost
};

// `resident_bytes` is the run's preflight estimate (run/preflight's estimate_memory). The time
// is steps x grains x kSecondsPerGrainStep (68 ns: the coupled step's late phase at 200,000 grains
// on one core, bench/HISTORY.md) over Amdahl's speed-up with the measured serial fraction 0.12.
// dt is the setup's dt_bound: that of a grain of the smallest diameter the distribution allows.
RunResources estimate_resources(const SceneSetup& setup, int threads, double resident_bytes);

// The plan as JSON: {"sweep", "out", "runs": [{name, dir, scene_file (null: the built-in
// scene), seed, injection_pressure, point (with varied keys: {key: value}), state, threads,
// grains, steps, mem_mb, minutes}], "groups": [{name, dir, runs}]}. One figure group today:
// "all", every run, figures into OUT/figures (what `aerofrac sweep` makes; the figures draw one
// curve per point).
std::string plan_json(const SweepDef& def, const std::filesystem::path& out,
                      const std::vector<PlannedRun>& runs, const std::vector<RunState>& states,
                      const std::vector<RunResources>& res);

// sweep.csv: a header, then per run its name, scene file ("(built-in)" for the built-in scene),
// seed, each varied key's value (a column per key, named by the key), injection pressure, cell
// size, end time, then from its summary.json (empty columns for a run without one) the steps,
// the simulated time reached, why it stopped, Y_t at the end, the wall time and the state hash.
std::string sweep_csv(const std::vector<PlannedRun>& runs,
                      const std::vector<std::optional<analysis::RunSummary>>& summaries);

}  // namespace af::sweep
