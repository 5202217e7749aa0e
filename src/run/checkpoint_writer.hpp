#pragma once
// RUN/checkpoint.bin (io/run_files.hpp's "checkpoint"): the state a run resumes from, written
// every run.checkpoint_interval of simulated time, every run.checkpoint_wall_minutes of wall
// time, on a stop signal and at the end (marked finished, so that a longer end time extends the
// run from it). It remembers where the last one is, for the messages of a run that stops.
#include <cstdint>
#include <filesystem>

#include "coupling/simulation.hpp"
#include "run/checkpoint_state.hpp"
#include "run/schedule.hpp"

namespace af::run {

class CheckpointWriter {
 public:
  static constexpr const char* kFiles = "checkpoint";  // its entry in io/run_files.hpp
  // The simulated-time trigger starts with start(), the wall clock with clock_from().
  CheckpointWriter(std::filesystem::path path, std::uint64_t scene_hash, const SceneDef& scene,
                   double dt);
  void clock_from(double now_s) { wall_.reset(now_s); }

  // A resumed run has the checkpoint it was read from.
  void resumed_from(double time, long step) { have_ = true, time_ = time, step_ = step; }
  // The loop starts at `step`: the next checkpoint by simulated time is the first after it.
  void start(long step);
  // A checkpoint by simulated time or by wall time is due (each trigger moves on).
  bool due(long step, double now_s);
  // Writes it (to a temporary, renamed over the last one; a second signal waits for the end of
  // the write); the wall clock's interval counts from here.
  void write(const Simulation& sim, const LoopState& ls, double wall_s, bool finished,
             double now_s);

  bool have() const { return have_; }
  double time() const { return time_; }
  long step() const { return step_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::uint64_t scene_hash_;
  double interval_, dt_;
  SimTimeCheckpointTrigger sim_time_;
  WallClockCheckpointTrigger wall_;
  bool have_ = false;
  double time_ = 0.0;
  long step_ = 0;
};

}  // namespace af::run
