#pragma once
// sweep/ may include core/, io/, scene/, analysis/ and its own headers; never app/.
//
// The run-folder state machine of a sweep. A run folder with summary.json whose scene.toml
// resolves to the scene the sweep would run is finished and left alone. One without summary.json
// (the sweep was stopped during that run) continues from its checkpoint.bin; without a
// checkpoint its files are removed and it is run again; with one that cannot be read the sweep
// refuses unless --restart says to start it over. A finished run whose end time the sweep has
// since raised, or whose tip-stall rule changed, continues from its end checkpoint. A sweep
// deletes only what it can prove it wrote for this same scene: a folder with another scene's
// run (another sweep file whose runs share names, a changed sweep file, a scene this aerofrac
// cannot read, a finished run to another end time it cannot extend) is refused unless
// --restart, as `run` refuses it. Clearing removes only the files a run writes (is_run_file); a
// folder holding anything else is refused up front.
#include <optional>
#include <string>
#include <vector>

#include "io/run_folder.hpp"
#include "sweep/sweep_plan.hpp"

namespace af::sweep {

// What a run folder holds, against the run the sweep would make.
enum class RunState {
  fresh,       // no folder: run
  finished,    // summary.json, the same scene: skip
  resume,      // stopped (no summary.json) with a checkpoint of this scene: continue from it
  extend,      // finished, the end time grew or the stall rule changed, a checkpoint: continue
  restart,     // stopped without a checkpoint: clear and run again
  changed,     // another scene's run: refused, or with --restart cleared and run again
  unreadable,  // stopped, its checkpoint cannot be read: refused, or with --restart run again
};

RunState inspect(const PlannedRun& run);

// For the sweep's listing: "new", "finished", ...
const char* state_text(RunState s);

// The run continues from its checkpoint (run --resume).
bool resumes(RunState s);
// The run's files are removed before it runs again.
bool clears(RunState s);

// Why the sweep must not start: a run whose checkpoint cannot be read or a folder of another
// scene's run (unless `restart`; the message names the first differing key), or a folder to
// clear that holds files a run does not write. nullopt when it may start.
std::optional<std::string> refusal(const std::vector<PlannedRun>& runs,
                                   const std::vector<RunState>& states, bool restart);

// Makes the folder ready for its run, under `lock` (taken here for a folder to clear or extend,
// held by the caller until the run ends, so that no other writer comes between the look at the
// folder and the run): clears it (returns what was left, not being a run's file), or removes the
// summary.json of a run to extend (it is unfinished until it reaches its new end). Throws
// RunFolderError or IoError.
std::vector<std::string> prepare_folder(const PlannedRun& run, RunState state,
                                        std::optional<RunFolderLock>& lock);

}  // namespace af::sweep
