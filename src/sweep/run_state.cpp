#include "sweep/run_state.hpp"

#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_files.hpp"
#include "scene/scene_parser.hpp"

namespace af::sweep {

namespace fs = std::filesystem;

namespace {

// The resolved scene of a run folder, or nullopt when it has none or it no longer parses.
std::optional<SceneDef> folder_scene(const fs::path& dir) {
  std::error_code ec;
  const fs::path p = dir / run_file::kScene;
  if (!fs::exists(p, ec)) return std::nullopt;
  try {
    // read_scene_file: a FIFO planted as scene.toml must not hang the sweep.
    return load_scene_text(read_scene_file(p), p.string());
  } catch (const SceneError&) {
    return std::nullopt;
  }
}

bool checkpoint_readable(const fs::path& dir) {
  try {
    (void)read_checkpoint(dir / run_file::kCheckpoint);
    return true;
  } catch (const CheckpointError&) {
    return false;
  }
}

// Results of a run in a folder without a readable scene.toml: nothing proves whose they are.
bool holds_results(const fs::path& dir) {
  std::error_code ec;
  for (const char* f : {run_file::kCheckpoint, run_file::kSummary, run_file::kMetrics})
    if (fs::exists(fs::symlink_status(dir / f, ec))) return true;
  for (const std::string& sub : run_files().folders())
    if (fs::is_directory(dir / sub, ec) && !fs::is_empty(dir / sub, ec)) return true;
  return false;
}

}  // namespace

RunState inspect(const PlannedRun& r) {
  std::error_code ec;
  if (!fs::exists(r.dir, ec)) return RunState::fresh;
  const bool summary = fs::exists(r.dir / run_file::kSummary, ec);
  const bool checkpoint = fs::exists(r.dir / run_file::kCheckpoint, ec);
  auto readable = [&] { return checkpoint_readable(r.dir); };
  const std::optional<SceneDef> done = folder_scene(r.dir);
  // A scene this aerofrac cannot read (written by a newer one, say), or none: what the folder
  // holds is not provably this sweep's to clear; --restart says it may go.
  if (!done) return holds_results(r.dir) ? RunState::changed : RunState::restart;
  // Scenes are compared resolved, not as texts: a key added to aerofrac since the run keeps its
  // default in both, and the comments may change. The keys a resume may change (run.end_time,
  // the checkpoint intervals) do not change the physics up to the run's end.
  SceneDef same = *done;
  same.run.end_time = r.scene.run.end_time;
  same.run.checkpoint_interval = r.scene.run.checkpoint_interval;
  same.run.checkpoint_wall_minutes = r.scene.run.checkpoint_wall_minutes;
  same.run.stop_after_tip_stall = r.scene.run.stop_after_tip_stall;
  same.run.tip_stall_fraction = r.scene.run.tip_stall_fraction;
  // Another scene (two sweep files whose runs share names, or the sweep file changed): its
  // checkpoint and results are not this sweep's to delete.
  if (resolved_scene_toml(same) != r.scene_text) return RunState::changed;
  const double t_done = done->run.end_time, t_want = r.scene.run.end_time;
  // Another stall rule on a finished run: go on from its end checkpoint under the new rule (a
  // run still stalled ends at once; one the rule stopped early goes on).
  const bool stall_changed = done->run.stop_after_tip_stall != r.scene.run.stop_after_tip_stall ||
                             done->run.tip_stall_fraction != r.scene.run.tip_stall_fraction;
  if (t_done == t_want && summary && stall_changed && checkpoint)
    return readable() ? RunState::extend : RunState::unreadable;
  if (t_done == t_want) {
    if (summary) return RunState::finished;
    if (!checkpoint) return RunState::restart;
    return readable() ? RunState::resume : RunState::unreadable;
  }
  if (t_done < t_want && checkpoint) {
    if (!readable()) return RunState::unreadable;
    return summary ? RunState::extend : RunState::resume;
  }
  // A finished run to another end time that cannot be extended (shorter, or no checkpoint):
  // its results are kept unless --restart; an unfinished one without a checkpoint has nothing
  // to keep.
  if (summary) return RunState::changed;
  return checkpoint && !readable() ? RunState::unreadable : RunState::restart;
}

const char* state_text(RunState s) {
  switch (s) {
    case RunState::fresh:
      return "new";
    case RunState::finished:
      return "finished";
    case RunState::resume:
      return "unfinished (no summary.json), with a checkpoint: resumed";
    case RunState::extend:
      return "finished to an earlier end time or under another tip-stall rule: continued from "
             "its checkpoint";
    case RunState::restart:
      return "unfinished (no summary.json), no checkpoint: restarted";
    case RunState::unreadable:
      return "unfinished, its checkpoint cannot be read: restarted (--restart)";
    case RunState::changed:
      return "holds the run of another scene: cleared and run again (--restart)";
  }
  return "";
}

bool resumes(RunState s) {
  return s == RunState::resume || s == RunState::extend;
}

bool clears(RunState s) {
  return s == RunState::restart || s == RunState::changed || s == RunState::unreadable;
}

std::optional<std::string> refusal(const std::vector<PlannedRun>& runs,
                                   const std::vector<RunState>& states, bool restart) {
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (states[i] == RunState::unreadable && !restart) {
      std::string why;
      try {
        (void)read_checkpoint(runs[i].dir / run_file::kCheckpoint);
      } catch (const CheckpointError& e) {
        why = e.what();
      }
      return why + "\naerofrac sweep: " + runs[i].dir.string() +
             ": this checkpoint cannot be read, and the sweep does not overwrite it: resume it "
             "with the aerofrac version that wrote it, move it away, or start the run over (the "
             "checkpoint is lost) with `aerofrac sweep ... --restart`";
    }
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (states[i] == RunState::changed && !restart) {
      const std::optional<SceneDef> there = folder_scene(runs[i].dir);
      std::string what = "a scene this aerofrac cannot read";
      if (there) {
        const SceneDifference d = first_scene_difference(*there, runs[i].scene);
        what = d.key.empty()
                   ? "the same scene to another end time"
                   : "another scene (" + d.key + " = " + d.a + " there, " + d.b + " in this sweep)";
      }
      return runs[i].dir.string() + " holds the run of " + what +
             "; the sweep deletes only what it wrote for its own scenes: give this sweep another "
             "--out (two sweep files whose runs share names need one each), move the folder "
             "away, or clear it and run again with `aerofrac sweep ... --restart`";
    }
  // Only a folder the run loop could have made is cleared: is_run_file names every file in it.
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!clears(states[i])) continue;
    std::vector<std::string> foreign;
    try {
      foreign = foreign_files(runs[i].dir);
    } catch (const IoError& e) {
      foreign = {e.what()};
    }
    if (!foreign.empty())
      return runs[i].dir.string() + " holds files a run does not write (" + foreign.front() +
             "); not deleting it (move it away or choose another --out)";
  }
  return std::nullopt;
}

std::vector<std::string> prepare_folder(const PlannedRun& r, RunState state,
                                        std::optional<RunFolderLock>& lock) {
  std::vector<std::string> left;
  if (clears(state) || state == RunState::extend) lock.emplace(r.dir);
  if (clears(state)) left = remove_run_files(r.dir);
  std::error_code ec;
  if (state == RunState::extend) fs::remove(r.dir / run_file::kSummary, ec);
  if (ec) throw IoError((r.dir / run_file::kSummary).string() + ": cannot remove: " + ec.message());
  return left;
}

}  // namespace af::sweep
