#pragma once
// The derived quantities of a scene, checked where they are made (issue R): every value a key
// accepts either gives a run that can go on sanely or is refused here, before the run folder is
// touched, with the keys that made it named. Each limit is stated once, below.
#include "coupling/simulation.hpp"
#include "scene/scene_def.hpp"

namespace af::run {

// The most steps a run may have (run.end_time / dt): at the fastest measured pace, 25 ns a
// grain-step, ten billion steps of a hundred grains take seven hours; more is a time step made
// tiny by a key (grains.density, grains.stiffness), not a run anyone waits for.
inline constexpr double kMaxSteps = 1e10;

// The most simulated-time checkpoints a run may have (each writes the whole state).
inline constexpr double kMaxCheckpoints = 1e5;

// Throws af::SceneError, naming the keys, when the built simulation cannot run sanely: a time
// step that is not positive and finite or above the damped contact's stability limit, more
// than kMaxSteps steps, an output, metrics or checkpoint interval shorter than a step or more
// than kMaxCheckpoints checkpoints, a first gas update of more than kMaxExplicitSubsteps
// sub-steps (gas/pressure_solver.hpp), a start whose energy or gas content is not finite and
// positive.
void check_run_limits(const SceneDef& scene, const Simulation& sim);

}  // namespace af::run
