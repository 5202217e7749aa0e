#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "scene/scene_def.hpp"

namespace af::app {

struct RunOptions {
  std::filesystem::path out_dir;
  int threads = 0;          // 0 = OpenMP's default
  bool dump_fields = false; // --dump-fields (or run.dump_fields)
  bool progress = true;     // progress line on stderr when it is a terminal
  bool quiet = false;       // no summary lines on stdout
};

struct RunResult {
  long steps = 0;
  double sim_time = 0.0;
  double wall_s = 0.0;
  std::uint64_t state_hash = 0;
  double final_tip_y = 0.0;
};

// Runs a scene into out_dir: scene.toml, metrics.csv, summary.json, frames/, fields/.
// Throws af::SceneError for a scene the run folder cannot take and af::IoError on failed writes.
RunResult run_scene(const SceneDef& scene, const RunOptions& opt);

}  // namespace af::app
