#pragma once
// The run layer (src/run/) as the commands call it, and the test hooks only the command line
// installs (the library reads no environment).
#include <functional>

#include "run/checkpoint_state.hpp"
#include "run/run_scene.hpp"

namespace af::app {

using run::check_output_count;
using run::kMaxOutputs;
using run::resume_may_change;
using run::run_scene;
using run::RunOptions;
using run::RunResult;

// Test hooks (tests/reliability): AEROFRAC_TEST_NAN_AT_STEP=N puts a NaN into one grain's
// velocity after step N, a run gone unstable on demand; AEROFRAC_TEST_STOP_AT_STEP=N sends the
// process SIGINT after step N, a stop at a known step (the walk over the keys' bounds caps its
// runs with it). Empty when neither variable is set.
std::function<void(Simulation&)> test_hook_from_environment();

}  // namespace af::app
