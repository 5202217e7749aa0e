#pragma once
// run/ is the run layer: one scene run into its run folder. It may include core, grains, gas,
// coupling, scene, io and analysis; render only for the frames and movies of a run, figures only
// for its own figures (run.figures); never app (the command line parses options and calls
// run_scene).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coupling/simulation.hpp"
#include "scene/scene_def.hpp"

namespace af::run {

enum class Progress { off, line, thermo };

struct StartFile;
class OutputWriter;

struct RunOptions {
  std::filesystem::path out_dir;
  int threads = 0;           // 0 = OpenMP's default
  bool dump_fields = false;  // --dump-fields (or run.dump_fields)
  // What the console shows (`run --progress`); RUN/log.txt gets the intro, a thermo row per
  // output and the end whatever is chosen. thermo: a row per output on stdout (a column header
  // first, LAMMPS's thermo style), and on a terminal the progress line on stderr beneath; line:
  // the progress line alone; off: neither.
  Progress progress = Progress::thermo;
  bool quiet = false;  // nothing on stdout (the intro, rows and end line go to log.txt only)
  // Continue the run in out_dir from out_dir/checkpoint.bin (`run --resume RUN`). The scene
  // must be the one of out_dir/scene.toml; only the keys of resume_may_change() may differ.
  bool resume = false;
  // Start over in a folder whose checkpoint is interrupted or cannot be read (`run --restart`):
  // without it such a checkpoint is never overwritten.
  bool restart = false;
  // Moves every grain of the packing by up to this much (m) before the run (0: none); the
  // tradeoff's chaos-floor run. Not a scene key: it is no physics a user would choose.
  double perturb = 0.0;
  // Called after every step, before the step's output: the end-to-end watchdog test makes the
  // run unstable on demand through it (app/ installs it from AEROFRAC_TEST_NAN_AT_STEP).
  std::function<void(Simulation&)> on_step;
  // The start file (grains.from) as `run` read it to resolve the scene, so that the run does not
  // read it again; null: the run reads it. Owned by the caller.
  const StartFile* start_file = nullptr;
  // Writers called at every output after the run's own (run/output_writers.hpp): a tool's (or
  // a test's) extra output; their files must be in the folder rules' list to be cleared.
  std::vector<std::shared_ptr<OutputWriter>> extra_writers;
};

struct RunResult {
  long steps = 0;
  double sim_time = 0.0;
  double wall_s = 0.0;
  std::uint64_t state_hash = 0;
  double final_tip_y = 0.0;
  int stop_signal = 0;          // SIGINT or SIGTERM when the run stopped on a signal, else 0
  long resumed_from_step = -1;  // the checkpoint's step on --resume, else -1
  // Why a completed run ended: "end_time" (run.end_time reached), "tip_stall"
  // (run.stop_after_tip_stall) or "tip_slowed" (run.tip_stall_fraction); empty when it stopped
  // on a signal.
  std::string stop_reason;
  // The run is complete but its movies (render.movie) failed, with a message on stderr; not set
  // when a signal stopped the encoding (then render::last_movie_stop_signal() says which).
  bool movie_failed = false;
};

// Runs a scene into out_dir: scene.toml, metrics.csv, summary.json, frames/, fields/, and
// checkpoint.bin (every run.checkpoint_interval simulated seconds, every
// run.checkpoint_wall_minutes wall minutes, on SIGINT/SIGTERM and at the end).
// Throws af::SceneError for a scene the run folder cannot take (a folder that is not new, empty
// or a run of this scene; an interrupted or unreadable checkpoint without opt.restart; too many
// outputs), af::RunFolderError for a folder another process writes, af::CheckpointError for a
// checkpoint that cannot be resumed (all: bad input, nothing written), af::WatchdogError for a
// run gone unstable (the last good state is the checkpoint) and af::IoError on failed writes
// (the message says where the last checkpoint is). The folder is locked (RUN/.lock) from
// before the first check to the end.
RunResult run_scene(const SceneDef& scene, const RunOptions& opt);

// The most output times a run may have: each writes a metrics row and frames, and millions of
// them (a tiny run.output_interval) fill a disk long before the run ends.
inline constexpr double kMaxOutputs = 100000;

// Throws af::SceneError naming run.output_interval, the count and the limit when the scene has
// more than kMaxOutputs output times.
void check_output_count(const SceneDef& scene);

}  // namespace af::run
