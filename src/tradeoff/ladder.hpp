#pragma once
// tradeoff/ may include core/, scene/, setup/, io/, analysis/, run/ and its own headers; never
// app/. The tradeoff study (`aerofrac tradeoff`): its ladder of settings, the study that runs
// them against a reference, and its report. This header: the ladder.
#include <string>
#include <vector>

#include "scene/scene_def.hpp"

namespace af::tradeoff {

// One setting of the ladder: scene keys, and at most one change that depends on the base scene
// (its grain diameter d or kernel width W) or is not a scene key at all.
struct Rung {
  enum class Change {
    none,
    perturb,       // every grain moved by factor x d at t = 0 (RunOptions::perturb)
    preset,        // a speed/accuracy preset, applied before the tradeoff's own keys
    diameter,      // grains.diameter = factor x d
    dx_of_kernel,  // gas.dx = W / factor
    kernel_width,  // gas.kernel_width = factor x d
  };
  std::string name, what;
  std::vector<std::string> keys = {};  // as for --set
  Change change = Change::none;
  double factor = 0.0;
  std::string preset = {};
};

// What one run of a rung is: the scene keys in the order they apply, and the perturbation.
struct RungSettings {
  std::vector<std::string> sets;
  double perturb = 0.0;  // m
};

// The rung's run: `base` (the user's keys), the rung's own keys and its change resolved on the
// base scene s0 (its grain diameter d, its kernel width W).
RungSettings resolve_rung(const Rung& rung, const std::vector<std::string>& base,
                          const SceneDef& s0);

// The settings, in the order they run: the reference first.
std::vector<Rung> ladder();
std::vector<std::string> rung_names();

}  // namespace af::tradeoff
