#pragma once
// Named sets of the speed/accuracy keys (issue E item 3): preview and standard are points of the
// Pareto front `aerofrac tradeoff` measured (gallery/tradeoff/, docs/guide/tradeoff.md), paper is
// its reference. A preset's keys are applied after the scene file and before --set: defaults <
// scene file < preset < --set.
#include <string>
#include <vector>

namespace af {

// The preset names, in order of cost: preview, standard, paper.
const std::vector<std::string>& preset_names();
// The `key=value` overrides of a preset; throws af::SceneError naming the preset and the
// choices when the name is unknown.
std::vector<std::string> preset_overrides(const std::string& name);
// One line per preset: name and what it sets (for --help).
std::string preset_help();

}  // namespace af
