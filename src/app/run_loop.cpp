#include "app/run_loop.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>

namespace af::app {

std::function<void(Simulation&)> test_hook_from_environment() {
  const char* nan_env = std::getenv("AEROFRAC_TEST_NAN_AT_STEP");
  const char* stop_env = std::getenv("AEROFRAC_TEST_STOP_AT_STEP");
  if (!nan_env && !stop_env) return {};
  const long nan_step = nan_env ? std::atol(nan_env) : -1;
  const long stop_step = stop_env ? std::atol(stop_env) : -1;
  return [nan_step, stop_step](Simulation& sim) {
    if (sim.steps() == nan_step && sim.grains().store().size() > 0)
      sim.grains().store().vx[0] = NAN;
    if (sim.steps() == stop_step) ::raise(SIGINT);
  };
}

}  // namespace af::app
