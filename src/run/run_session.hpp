#pragma once
// The parts of run_scene (run_scene.cpp reads as the loop over them): the folder's claim, then
// one session of a run, which owns the simulation, its outputs, checkpoints and watchdog.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "analysis/finger_analysis.hpp"
#include "coupling/simulation.hpp"
#include "coupling/watchdog.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "render/frame_series.hpp"
#include "run/checkpoint_state.hpp"
#include "run/checkpoint_writer.hpp"
#include "run/grain_output.hpp"
#include "run/metrics_writer.hpp"
#include "run/output_writers.hpp"
#include "run/run_log.hpp"
#include "run/run_scene.hpp"
#include "run/schedule.hpp"
#include "run/summary.hpp"

namespace af {
class SignalGuard;
}

namespace af::run {

// The run folder taken by this process: locked, checked, and on --resume its checkpoint read
// and matched to the scene. Nothing is written before all of it has passed.
struct RunClaim {
  SceneSetup setup;        // the scene resolved (resolve_scene), what the simulation is built of
  std::string scene_text;  // the resolved scene
  std::uint64_t scene_hash = 0;
  std::filesystem::path checkpoint_path;
  LoadedCheckpoint checkpoint;  // on --resume
  // The grains to start from (grains.from): the file's on a new run, the checkpoint's own (in id
  // order) on a resume, which needs no file.
  std::optional<StartGrains> start;
  std::optional<RunFolderLock> lock;  // held to the end of the run
};
// Preflight (memory, frame layout), the output count, the start file, then the folder's rules:
// on --resume under its lock, the checkpoint read and matched; for a new run only looked at (the
// RunSession takes the folder once its simulation is built and its limits checked).
void claim_run(const SceneDef& scene, const RunOptions& opt, RunClaim& claim);

// One session of a run: from the start (or the checkpoint) to the end, a signal or a failure.
class RunSession {
 public:
  // Builds the simulation and checks its derived limits (run/run_limits.hpp) before anything is
  // written, takes a new run's folder (claim_run_dir), restores the checkpoint on --resume,
  // writes scene.toml and the metrics table so far, prepares frames and fields, and says what
  // runs.
  RunSession(const SceneDef& scene, const RunOptions& opt, RunClaim& claim);

  // Checks the starting state and makes the first output (not on a resume: it has it).
  void start();
  bool at_end() const { return end_.reached(sim_.steps()); }
  // The stop rule that ends the run at this step: "tip_stall" (run.stop_after_tip_stall),
  // "tip_slowed" (run.tip_stall_fraction), or empty. Checked at outputs, where Y_t is measured;
  // a resumed run that had stopped ends at once.
  std::string stop_rule_at_output() const;
  // One step, with the gas window cut at the next output, and the on_step hook. False when a
  // stop signal gave the step up half way (a long gas update): the state is then not a step's
  // and the caller ends with stopped_inside_step(). A gas update past its limits stops the run
  // as unstable (WatchdogError, the last good state kept as the checkpoint).
  bool step();
  bool output_due() const { return OutputTrigger::due(sim_.steps(), ls_.next_output); }
  // run.metrics_interval: a metrics row between outputs is due (never when it is 0).
  bool metrics_due() const { return metrics_.due(sim_.steps()); }
  // A metrics row alone (no frames, fields or grain dumps).
  void metrics_only();
  // The output of this step: watchdog, metrics row, frames, fields; the state is then the last
  // good one.
  void output();
  // A checkpoint by simulated time or by wall time is due (each trigger moves on).
  bool checkpoint_due();
  // Watchdog, then checkpoint.bin.
  void checkpoint_now();
  // The run stopped on `sig` after its checkpoint: says so on stderr.
  RunResult stopped_by(int sig);
  // The run stopped on `sig` inside a step: the last good state (of the last output or
  // checkpoint) goes back in and is the checkpoint, then as stopped_by.
  RunResult stopped_inside_step(int sig);
  // With a terminal, the progress line on stderr; without one (a batch job, a log file), a
  // thermo row every kLogSeconds of wall time between outputs.
  void progress();
  // The thermo row of an output (t, step, Y_t, p_max, kinetic energy, grain-steps/s, ETA): on
  // stdout with --progress=thermo, in RUN/log.txt always, so that a terminal and a scheduler's
  // log both show a live run.
  void log_output();
  static constexpr double kLogSeconds = 60.0;
  std::string thermo_header() const;
  std::string thermo_row(const std::string& output, double now) const;
  void append_metrics_row();
  // The end: the final checkpoint and output, summary.json, the movies.
  // stop_rule: stop_rule_at_output()'s, empty when the run reached run.end_time.
  RunResult finish(const std::string& stop_rule, const SignalGuard& signals);

 private:
  void resume_from_checkpoint();
  void start_new_folder();
  void prepare_writers();
  void print_intro();
  void say(const std::string& line, bool on_console = true);
  void warn(const std::string& line);
  void thermo(const std::string& output, double now);
  double wall_now() const;
  void write_output();      // metrics row, frames, fields; the next output planned
  void write_output_now();  // the same with the grid's rho_s brought up to date first
  void write_outputs();
  void write_checkpoint_file(bool finished);
  void check_health(bool remember = true);
  // The run is unstable (`problem`): the last good state becomes the checkpoint (unless a newer
  // good one is there) and WatchdogError says where it is.
  [[noreturn]] void fail_unstable(const std::string& problem);
  void keep_good_state_as_checkpoint();
  void remember_good();
  RunSummary summary(const RunResult& res, double run_wall) const;
  template <class F>
  void guarded(F&& write);
  IoError stopped_error(const std::string& what) const;

  const SceneDef& scene_;
  const RunOptions& opt_;
  RunClaim& claim_;
  const double wall0_;
  Simulation sim_;
  const SimulationInfo& info_;
  const EndTrigger end_;
  const OutputTrigger outputs_;
  LoopState ls_ = initial_loop_state();
  RunResult res_;
  bool dump_ = false;
  // The run's writers (io/run_files.hpp's list names their files): the log, the metrics table,
  // the checkpoint, and those of every output time (run/output_writers.hpp), in order; the
  // summary and the movies are written by finish().
  RunLog log_;
  MetricsWriter metrics_;
  CheckpointWriter checkpoint_;
  std::vector<std::shared_ptr<OutputWriter>> writers_;
  double last_progress_ = 0.0;
  double last_log_ = 0.0;     // wall time of the last log line (no terminal)
  double wall_before_ = 0.0;  // earlier sessions
  // Watchdog (issue E): at every output time and before every checkpoint. The last state that
  // passed is kept in memory; on a failure it is written as the checkpoint (unless a newer good
  // checkpoint exists) and the run stops with the problem.
  std::optional<Watchdog> watchdog_;
  Simulation::State good_state_;
  LoopState good_loop_;
  long good_step_ = -1;
  double run_wall0_ = 0.0;
  long first_step_ = 0;
  // The velocities before the step that ends at an output, for the grain dump's total force:
  // taken at those steps only, so the loop's other steps pay nothing.
  VelocitySnapshot v_before_;
};

}  // namespace af::run
