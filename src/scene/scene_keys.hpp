#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "scene/scene_def.hpp"

namespace af {

// One scene key: where its value lives in SceneDef, what it may hold, and its documentation.
// The parser, the resolved-scene writer and `aerofrac keys` all walk this one table.
struct SceneKey {
  std::string name;  // "section.key"
  std::variant<double*, int*, bool*, std::string*, std::uint64_t*> target;
  double min = 0.0;  // inclusive bounds for numbers
  double max = 0.0;
  bool min_exclusive = false;
  std::vector<std::string> choices;  // allowed strings; empty: any text (a path)
  std::string unit;
  std::string doc;
};

std::vector<SceneKey> scene_keys(SceneDef& def);

// Each key's SI unit by its name ("gas.viscosity" -> "Pa s"); "" for a pure number.
std::map<std::string, std::string> scene_key_units();

}  // namespace af
