#pragma once
// The run loop's schedule as small triggers, each with its rounding rule in one place. Times are
// whole steps: a time t sits at step lround(t / dt), so an output or checkpoint asked for at a
// time that is k * interval within floating rounding lands on the same step whatever the
// rounding of k * interval / dt.
#include <cstdint>

namespace af::run {

// The last step of a run to `end_time`: lround(end_time / dt), at least 1.
long end_step(double end_time, double dt);

// The run's end (run.end_time): the loop runs while it is not reached.
class EndTrigger {
 public:
  EndTrigger(double end_time, double dt) : step_(end_step(end_time, dt)) {}
  long step() const { return step_; }
  bool reached(long step) const { return step >= step_; }

 private:
  long step_;
};

// The step the current gas window must end at: the next output's, never cut at the end. An end
// off the output grid with gas.update_interval > 1 leaves the gas up to that many steps ahead
// in its last row, so that extending run.end_time continues bit for bit as a longer run would.
inline long gas_sync_step(long next_output_step) {
  return next_output_step;
}

// Output times (metrics row, frames, fields): output k at step lround(k * interval / dt),
// k = 0, 1, ...
class OutputTrigger {
 public:
  OutputTrigger(double interval, double dt) : interval_steps_(interval / dt) {}
  long step_of(std::int64_t index) const;
  // Whether the output planned at `next_step` is due once `step` has been made.
  static bool due(long step, long next_step) { return step >= next_step; }

 private:
  double interval_steps_;
};

// Checkpoints every `interval` simulated seconds (0: none), at steps lround(k interval / dt),
// k = 1, 2, ...; a resumed run in the middle of an interval waits for the next one.
class SimTimeCheckpointTrigger {
 public:
  SimTimeCheckpointTrigger(double interval, double dt, long step);
  // True when `step` has reached the planned checkpoint; it then plans the next one after it.
  bool due(long step);
  long next_step() const { return next_; }  // -1: none

 private:
  long first_after(long step) const;
  double interval_steps_;
  long next_;
};

// Metrics rows between outputs (run.metrics_interval): the rule of the simulated-time
// checkpoints, rows at steps lround(k interval / dt), the next one the first after the step the
// trigger was made or last fired at (next_step() -1 when the interval is 0).
using MetricsTrigger = SimTimeCheckpointTrigger;

// Checkpoints every `minutes` wall minutes (0: none), counted from the last checkpoint.
class WallClockCheckpointTrigger {
 public:
  WallClockCheckpointTrigger(double minutes, double now_s)
      : interval_s_(60.0 * minutes), last_s_(now_s) {}
  bool due(double now_s) const { return interval_s_ > 0.0 && now_s - last_s_ >= interval_s_; }
  void reset(double now_s) { last_s_ = now_s; }

 private:
  double interval_s_, last_s_;
};

}  // namespace af::run
