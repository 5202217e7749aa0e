#pragma once
// The run folder's claim by the run loop: the folder rules of io/run_folder.hpp applied with
// the run's messages (SceneError: bad input, exit 2), under the folder's lock.
#include <filesystem>
#include <optional>
#include <string>

#include "io/run_folder.hpp"

namespace af::run {

// Takes `dir` for a new run of the scene `scene_text`: creates it when missing, locks it into
// `lock`, and refuses (SceneError, nothing written) a folder that is not new, empty or a run of
// this scene, and one whose checkpoint is of an interrupted run or cannot be read unless
// `restart` (which removes that checkpoint). RunFolderError when another process holds the lock,
// IoError when the folder cannot be created.
void claim_run_dir(const std::filesystem::path& dir, const std::string& scene_text, bool restart,
                   std::optional<RunFolderLock>& lock);

// The checks of claim_run_dir without touching anything: a new run looks before it builds its
// simulation (which can take a while), and claim_run_dir looks again under the lock.
void check_run_dir(const std::filesystem::path& dir, const std::string& scene_text);

// Under the folder's lock: removes the temporaries a killed writer left (NAME.tmp.<pid>), with a
// note naming them. IoError when one cannot be removed.
void clear_stale_temporaries(const std::filesystem::path& dir);

// A simulated time in messages: "0.0015 s".
std::string fmt_t(double t);

}  // namespace af::run
