#include "sweep/sweep_plan.hpp"

#include <map>
#include <optional>

#include "scene/presets.hpp"
#include "scene/scene_parser.hpp"

namespace af::sweep {

namespace fs = std::filesystem;

std::vector<PlannedRun> plan_runs(const SweepDef& def, const fs::path& out,
                                  const std::string& preset, const SceneCheck& check) {
  std::vector<PlannedRun> runs;
  std::map<std::string, fs::path> names;
  std::vector<std::optional<std::uint64_t>> seeds;
  if (def.seeds.empty()) seeds.push_back(std::nullopt);
  for (auto s : def.seeds) seeds.push_back(s);
  for (const auto& ref : def.scenes) {
    for (const auto& seed : seeds) {
      // As on `run`: the preset after the scene file, the sweep's own keys after the preset.
      std::vector<std::string> ov =
          preset.empty() ? std::vector<std::string>{} : preset_overrides(preset);
      for (const Override& o : def.overrides) ov.push_back(o.assignment);
      if (seed) ov.push_back("run.seed=" + std::to_string(*seed));
      PlannedRun r;
      r.scene_file = ref.path;
      try {
        r.scene = load_scene(ref.path, ov);
        if (check) check(r.scene);
      } catch (const SceneError& e) {
        throw SweepError(ref.at + ": key 'scenes': scene " + ref.path.string() +
                         " with the sweep's overrides: " + e.what());
      }
      r.scene_text = resolved_scene_toml(r.scene);
      r.name = ref.path.stem().string() + "-s" + std::to_string(r.scene.run.seed);
      if (r.name == "figures" || r.name == "logs")
        throw SweepError(ref.at + ": key 'scenes': the run name '" + r.name + "' is reserved");
      auto [it, fresh] = names.emplace(r.name, ref.path);
      if (!fresh)
        throw SweepError(ref.at + ": key 'scenes': two runs would share the folder " + r.name +
                         " (" + it->second.string() + " and " + ref.path.string() +
                         "): give the scene files different names");
      r.dir = out / r.name;
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

}  // namespace af::sweep
