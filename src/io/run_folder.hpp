#pragma once
// io/ may include core/ only. The rules of a run folder: one writer at a time (an advisory lock),
// written only when new, empty or a run of the same scene, and cleared of nothing but the files
// a run writes.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>
#include "core/error.hpp"
#include "io/run_files.hpp"

namespace af {

// A run folder aerofrac refuses to use: in use by another process, or holding something that
// is not a run of this scene. Bad input: exit code 2, nothing written.
class RunFolderError : public Error {
 public:
  explicit RunFolderError(const std::string& what) : Error(what, ExitCode::bad_input) {}
};

inline constexpr const char* kLockFileName = ".lock";

// An exclusive flock on DIR/.lock (the file holds the holder's pid), taken for as long as a
// process writes DIR. The kernel drops the lock when the holder dies, so a lock file left by a
// killed process (a dead pid in it) does not block. Taking it again in the process that holds
// it succeeds (run_scene inside a sweep child that cleared the folder, or inside tradeoff); the
// last release removes the lock file. Throws RunFolderError when another process holds it,
// naming that pid; IoError when the lock file cannot be created. DIR must exist.
class RunFolderLock {
 public:
  explicit RunFolderLock(const std::filesystem::path& dir);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

  struct Held;  // the open, locked file; shared by the locks of one process on one folder

 private:
  std::shared_ptr<Held> held_;
};

// What an existing folder holds, against a run about to be written into it.
enum class FolderContent {
  absent,       // no such folder
  empty,        // nothing, or only a lock file and temporaries (is_run_temporary) of a killed run
  same_scene,   // scene.toml with exactly this resolved scene
  other_scene,  // scene.toml of another scene
  not_a_run,    // files, but no scene.toml
  not_a_folder,
};
FolderContent inspect_folder(const std::filesystem::path& dir, const std::string& scene_text);

// Whether `rel` (a path relative to a run folder, '/'-separated) names a file the run loop
// writes (io/run_files.hpp's run_files(): scene.toml, metrics.csv, ..., and the temporaries of
// all of these).
bool is_run_file(const std::string& rel);

// Whether `rel` is the temporary of a run file (NAME.tmp.<pid>, or the movies' NAME.mp4.tmp).
bool is_run_temporary(const std::string& rel);

// Removes the temporaries (is_run_temporary) in `dir` and its subfolders: a writer killed in
// the middle of a write leaves its NAME.tmp.<pid>. Only for the holder of the folder's lock (no
// other writer's temporary can be in flight). Never follows a link. Returns what it removed;
// throws IoError on a failed removal.
std::vector<std::string> remove_stale_temporaries(const std::filesystem::path& dir,
                                                  const RunFileSet& files = run_files());

// Removes the files of `files` from `dir` (and its subfolders once empty); never
// follows a link, never touches anything else. Returns what it left (relative paths), for the
// caller to say. Throws IoError on a failed removal.
std::vector<std::string> remove_run_files(const std::filesystem::path& dir,
                                          const RunFileSet& files = run_files());

// What remove_run_files(dir) would leave, without removing anything: empty when `dir` holds
// nothing but a run's files (a folder a command may clear). Throws IoError when it cannot list.
std::vector<std::string> foreign_files(const std::filesystem::path& dir,
                                       const RunFileSet& files = run_files());

}  // namespace af
