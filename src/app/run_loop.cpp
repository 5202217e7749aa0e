#include "app/run_loop.hpp"

#include <cmath>
#include <cstdlib>

namespace af::app {

std::function<void(Simulation&)> test_hook_from_environment() {
  const char* nan_env = std::getenv("AEROFRAC_TEST_NAN_AT_STEP");
  if (!nan_env) return {};
  const long nan_step = std::atol(nan_env);
  return [nan_step](Simulation& sim) {
    if (sim.steps() == nan_step && sim.grains().store().size() > 0)
      sim.grains().store().vx[0] = NAN;
  };
}

}  // namespace af::app
