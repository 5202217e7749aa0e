#pragma once
// sweep/ may include core/, io/, scene/, analysis/ and its own headers; never app/.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "scene/scene_def.hpp"
#include "sweep/sweep_file.hpp"

namespace af::sweep {

// One run of the sweep: a scene at one seed, with every override applied.
struct PlannedRun {
  std::string name;  // folder name: <scene stem>-s<seed>
  std::filesystem::path scene_file;
  SceneDef scene;
  std::string scene_text;  // resolved_scene_toml(scene)
  std::filesystem::path dir;
};

// Checks a resolved scene beyond the parser (the run loop's output-count limit); throws
// SceneError.
using SceneCheck = std::function<void(const SceneDef&)>;

// Every run of the sweep, scenes in file order, each over the seeds: the scene file, then the
// preset (if any), then the sweep's overrides, then run.seed, as on `run`. Folders are
// out/<scene stem>-s<seed>. Throws SweepError at the scene's line for a scene the overrides make
// invalid, a reserved name ("figures", "logs") or two runs that would share a folder.
std::vector<PlannedRun> plan_runs(const SweepDef& def, const std::filesystem::path& out,
                                  const std::string& preset, const SceneCheck& check = {});

}  // namespace af::sweep
