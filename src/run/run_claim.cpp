#include "run/run_claim.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_files.hpp"
#include "run/checkpoint_state.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
namespace fs = std::filesystem;

std::string fmt_t(double t) {
  return fmt::format("{:.6g} s", t);
}

namespace {

// aerofrac writes only into a folder that is new, empty or a run of the same scene, and never
// over an interrupted or unreadable checkpoint without --restart. Checked once before the lock
// (so that a refused folder gets no lock file either) and again under it, where it counts: no
// other writer comes between the check and the writes.
// The same scene written by another aerofrac (another number format, a key since added with its
// default) is the same scene: compared resolved, as the sweep compares them.
bool same_scene_resolved(const fs::path& dir, const std::string& scene_text) {
  try {
    const fs::path f = dir / run_file::kScene;
    return resolved_scene_toml(load_scene_text(read_scene_file(f), f.string())) ==
           resolved_scene_toml(load_scene_text(scene_text, "scene"));
  } catch (const SceneError&) {
    return false;
  }
}

}  // namespace

void check_run_dir(const fs::path& dir, const std::string& scene_text) {
  switch (inspect_folder(dir, scene_text)) {
    case FolderContent::other_scene: {
      if (same_scene_resolved(dir, scene_text)) return;
      // Name the first key that differs, and the command that fits: a key a resume may change
      // (a later end time) continues the run; any other needs another folder.
      std::string what, hint = "choose another --out folder";
      try {
        const fs::path f = dir / run_file::kScene;
        const SceneDifference d = first_scene_difference(
            load_scene_text(read_scene_file(f), f.string()), load_scene_text(scene_text, "scene"));
        if (!d.key.empty()) {
          what = ": " + d.key + " = " + d.a + " there, " + d.b + " here";
          if (resume_may_change(d.key))
            hint = "to continue that run with the new value: aerofrac run --resume " +
                   dir.string() + " --set " + d.key + "=" + d.b + "; or choose another --out";
        }
      } catch (const SceneError&) {
        what = " (its scene.toml does not parse here)";
      }
      throw SceneError(dir.string() + ": this folder holds the run of a different scene (" +
                       (dir / run_file::kScene).string() + what + "); " + hint);
    }
    case FolderContent::not_a_run:
      throw SceneError(dir.string() +
                       ": this folder holds files but no aerofrac run (no scene.toml); aerofrac "
                       "writes only into a new or empty folder or a run folder of the same "
                       "scene: choose another --out folder");
    case FolderContent::not_a_folder:
      throw SceneError(dir.string() + ": exists and is not a folder; choose another --out folder");
    default:
      return;
  }
}

void claim_run_dir(const fs::path& dir, const std::string& scene_text, bool restart,
                   std::optional<RunFolderLock>& lock) {
  check_run_dir(dir, scene_text);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot create the run folder: " + ec.message());
  lock.emplace(dir);
  check_run_dir(dir, scene_text);
  clear_stale_temporaries(dir);
  // A run that starts (again) here: the previous run's summary.json and movies said it had
  // finished; they go before the first write, so that an interrupted rerun does not look
  // finished to `sweep`.
  auto forget_finished = [&] {
    for (const char* name : {run_file::kSummary, "density.mp4", "pressure.mp4"}) {
      const fs::path f = dir / name;
      if (fs::is_regular_file(fs::symlink_status(f, ec)) && ::unlink(f.c_str()) != 0)
        throw IoError(f.string() +
                      ": cannot remove the previous run's file: " + std::strerror(errno));
    }
  };
  // Starting over would overwrite the folder's checkpoint at the first checkpoint.
  const fs::path ck = dir / run_file::kCheckpoint;
  if (!fs::exists(fs::symlink_status(ck, ec))) return forget_finished();
  const std::string again = "`aerofrac run ... --out " + dir.string() + " --restart`";
  if (restart) {
    if (::unlink(ck.c_str()) != 0)
      throw IoError(ck.string() + ": cannot remove it to start over: " + std::strerror(errno));
    std::fprintf(stderr, "aerofrac: --restart: removed %s; this run starts over\n", ck.c_str());
    return forget_finished();
  }
  LoadedCheckpoint c;
  try {
    c = read_checkpoint(ck);
  } catch (const CheckpointError& e) {
    throw SceneError(std::string(e.what()) +
                     "\naerofrac: this checkpoint cannot be read, and aerofrac does not overwrite "
                     "it: resume it with the aerofrac version that wrote it, or move it away, or "
                     "start the run over (the checkpoint is lost) with " +
                     again);
  }
  if (!c.header.finished)
    throw SceneError(dir.string() + ": this folder holds an interrupted run (checkpoint at t = " +
                     fmt_t(c.header.time) + ", step " + std::to_string(c.header.step) +
                     "): continue it with `aerofrac run --resume " + dir.string() +
                     "`, or start it over (the checkpoint is lost) with " + again);
  forget_finished();
}

void clear_stale_temporaries(const fs::path& dir) {
  const std::vector<std::string> removed = remove_stale_temporaries(dir);
  if (removed.empty()) return;
  std::fprintf(stderr,
               "aerofrac: removed %zu temporary file%s of an interrupted writer of %s (%s%s)\n",
               removed.size(), removed.size() == 1 ? "" : "s", dir.c_str(), removed.front().c_str(),
               removed.size() > 1 ? ", ..." : "");
}

}  // namespace af::run
