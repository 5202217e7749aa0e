#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "scene/scene_def.hpp"

namespace af::app {

struct RunOptions {
  std::filesystem::path out_dir;
  int threads = 0;           // 0 = OpenMP's default
  bool dump_fields = false;  // --dump-fields (or run.dump_fields)
  bool progress = true;      // progress line on stderr when it is a terminal
  bool quiet = false;        // no summary lines on stdout
  // Continue the run in out_dir from out_dir/checkpoint.bin (`run --resume RUN`). The scene
  // must be the one of out_dir/scene.toml; only the keys of resume_may_change() may differ.
  bool resume = false;
  // Moves every grain of the packing by up to this much (m) before the run (0: none); the
  // tradeoff's chaos-floor run. Not a scene key: it is no physics a user would choose.
  double perturb = 0.0;
};

struct RunResult {
  long steps = 0;
  double sim_time = 0.0;
  double wall_s = 0.0;
  std::uint64_t state_hash = 0;
  double final_tip_y = 0.0;
  int stop_signal = 0;          // SIGINT or SIGTERM when the run stopped on a signal, else 0
  long resumed_from_step = -1;  // the checkpoint's step on --resume, else -1
};

// Runs a scene into out_dir: scene.toml, metrics.csv, summary.json, frames/, fields/, and
// checkpoint.bin (every run.checkpoint_interval simulated seconds, every
// run.checkpoint_wall_minutes wall minutes, on SIGINT/SIGTERM and at the end).
// Throws af::SceneError for a scene the run folder cannot take, af::CheckpointError for a
// checkpoint that cannot be resumed (both: bad input, nothing written) and af::IoError on
// failed writes (the message says where the last checkpoint is).
RunResult run_scene(const SceneDef& scene, const RunOptions& opt);

// The scene keys `run --resume` lets --set change: they do not change the physics or the
// outputs up to the checkpoint.
bool resume_may_change(const std::string& key);

}  // namespace af::app
