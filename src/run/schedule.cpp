#include "run/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace af::run {

long end_step(double end_time, double dt) {
  // A step count past what a long holds (a dt made tiny by a key) is refused before the run
  // (run/run_limits.hpp); here it only must not overflow on the way there.
  const double steps = end_time / dt;
  if (!(steps < 9e18)) return std::numeric_limits<long>::max();
  return std::max(1L, std::lround(steps));
}

long OutputTrigger::step_of(std::int64_t index) const {
  return std::lround(index * interval_steps_);
}

SimTimeCheckpointTrigger::SimTimeCheckpointTrigger(double interval, double dt, long step)
    : interval_steps_(interval > 0.0 ? interval / dt : 0.0), next_(first_after(step)) {}

bool SimTimeCheckpointTrigger::due(long step) {
  if (next_ < 0 || step < next_) return false;
  next_ = first_after(step);
  return true;
}

long SimTimeCheckpointTrigger::first_after(long step) const {
  if (interval_steps_ <= 0.0) return -1;
  // floor(step / interval) can be one off either way where step is a rounded multiple. The
  // corrections are bounded: an interval under a step (refused before a run, run/run_limits.hpp)
  // would need one per multiple, a billion for a tiny interval; a step past a long's range is
  // refused there too.
  double k = std::floor(step / interval_steps_);
  if (!((k + 2) * interval_steps_ < 9e18)) return std::numeric_limits<long>::max();
  for (int i = 0; i < 4 && k > 0 && std::lround(k * interval_steps_) > step; ++i) k -= 1;
  for (int i = 0; i < 4 && std::lround((k + 1) * interval_steps_) <= step; ++i) k += 1;
  return std::lround((k + 1) * interval_steps_);
}

}  // namespace af::run
