#include "scene/presets.hpp"

#include <utility>

#include "scene/scene_parser.hpp"

namespace af {
namespace {

const std::vector<std::pair<std::string, std::vector<std::string>>>& table() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> t = {
      {"preview",
       {"grains.steps_per_contact=10", "gas.solver=\"implicit\"", "gas.update_interval=10",
        "grains.skin=0.4", "render.long_side_px=256"}},
      {"standard", {"grains.steps_per_contact=20", "gas.update_interval=5"}},
      {"paper",
       {"grains.steps_per_contact=40", "gas.solver=\"explicit\"", "gas.update_interval=1"}},
  };
  return t;
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const auto& p : table()) v.push_back(p.first);
    return v;
  }();
  return n;
}

std::vector<std::string> preset_overrides(const std::string& name) {
  for (const auto& p : table())
    if (p.first == name) return p.second;
  throw SceneError("--preset " + name + ": no such preset; choose one of preview, standard, paper");
}

std::string preset_help() {
  std::string s;
  for (const auto& p : table()) {
    s += p.first + ":";
    for (const auto& kv : p.second) s += " " + kv;
    s += "\n";
  }
  return s;
}

}  // namespace af
