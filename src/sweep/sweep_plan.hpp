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
  // Folder name: <scene stem>-s<seed>; with varied keys <scene stem>-<point>-s<seed>, the point
  // as name=value,name=value (name: the key after its section, the whole key where two varied
  // keys share it; the built-in scene adds no stem).
  std::string name;
  std::filesystem::path scene_file;  // empty: the built-in default scene
  // The varied keys' values of its point, as given (key, value text), in SweepDef::varied order;
  // a key an explicit point does not give is left out.
  std::vector<std::pair<std::string, std::string>> point;
  SceneDef scene;
  std::string scene_text;  // resolved_scene_toml(scene)
  std::filesystem::path dir;
};

// Checks a resolved scene beyond the parser (the run loop's output-count limit), and may complete
// it; throws SceneError.
using SceneCheck = std::function<void(SceneDef&)>;

// Every run of the sweep, scenes in file order, each over the points, each over the seeds: the
// scene file, then the preset (if any), then the sweep's overrides, then the point's keys, then
// run.seed, as on `run`. Folders are out/<name>. `check` may complete the scene (the start file
// of grains.from). Throws SweepError at the scene's (or the point's) line for a scene the
// overrides make invalid, a reserved name ("figures", "logs") or two runs that would share a
// folder.
std::vector<PlannedRun> plan_runs(const SweepDef& def, const std::filesystem::path& out,
                                  const std::string& preset, const SceneCheck& check = {});

}  // namespace af::sweep
