#include "run/schedule.hpp"

#include <algorithm>
#include <cmath>

namespace af::run {

long end_step(double end_time, double dt) {
  return std::max(1L, std::lround(end_time / dt));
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
  // floor(step / interval) can be one off either way where step is a rounded multiple.
  double k = std::floor(step / interval_steps_);
  while (k > 0 && std::lround(k * interval_steps_) > step) k -= 1;
  while (std::lround((k + 1) * interval_steps_) <= step) k += 1;
  return std::lround((k + 1) * interval_steps_);
}

}  // namespace af::run
