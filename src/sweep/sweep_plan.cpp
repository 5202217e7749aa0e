#include "sweep/sweep_plan.hpp"

#include <map>
#include <optional>

#include "scene/presets.hpp"
#include "scene/scene_parser.hpp"

namespace af::sweep {

namespace fs = std::filesystem;

namespace {

// A value as a folder name may hold it: letters, digits and . _ - (a path: its file name's
// stem); anything else becomes _, and the + of an exponent goes (2e+20 -> 2e20).
std::string name_part(const std::string& value) {
  std::string v = value.find('/') != std::string::npos ? fs::path(value).stem().string() : value;
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const char c = v[i];
    if (c == '+' && i > 0 && (v[i - 1] == 'e' || v[i - 1] == 'E')) continue;
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    out += ok ? c : '_';
  }
  return out;
}

// name=value,name=value of a point: each key by its name after the section, unless two varied
// keys share that name (grains.mode and gas.mode): then the whole key.
std::string point_name(const std::vector<std::string>& varied,
                       const std::vector<std::pair<std::string, std::string>>& point) {
  auto short_name = [&](const std::string& key) {
    const std::string s = key.substr(key.find('.') + 1);
    int same = 0;
    for (const std::string& k : varied) same += k.substr(k.find('.') + 1) == s;
    return same > 1 ? key : s;
  };
  std::string name;
  for (const auto& [key, value] : point) {
    if (!name.empty()) name += ',';
    name += short_name(key);
    name += '=';
    name += name_part(value);
  }
  return name;
}

}  // namespace

std::vector<PlannedRun> plan_runs(const SweepDef& def, const fs::path& out,
                                  const std::string& preset, const SceneCheck& check) {
  std::vector<PlannedRun> runs;
  std::map<std::string, std::string> names;  // name -> what made it
  std::vector<std::optional<std::uint64_t>> seeds;
  if (def.seeds.empty()) seeds.push_back(std::nullopt);
  for (auto s : def.seeds) seeds.push_back(s);
  const std::vector<Point> points = def.points.empty() ? std::vector<Point>{Point{}} : def.points;
  const double count = static_cast<double>(def.scenes.size()) * static_cast<double>(points.size()) *
                       static_cast<double>(seeds.size());
  if (count > kMaxSweepRuns)
    throw SweepError(
        "the sweep makes " + std::to_string(static_cast<long long>(count)) + " runs (" +
        std::to_string(def.scenes.size()) + " scenes x " + std::to_string(points.size()) +
        " points x " + std::to_string(seeds.size()) + " seeds), more than a sweep may have (" +
        std::to_string(static_cast<long>(kMaxSweepRuns)) + "): split it into several sweeps");
  for (const auto& ref : def.scenes) {
    for (const Point& point : points) {
      for (const auto& seed : seeds) {
        // As on `run`: the preset after the scene file, the sweep's own keys after the preset.
        std::vector<std::string> ov =
            preset.empty() ? std::vector<std::string>{} : preset_overrides(preset);
        for (const Override& o : def.overrides) ov.push_back(o.assignment);
        PlannedRun r;
        for (const Override& v : point.values) {
          ov.push_back(v.assignment);
          const auto eq = v.assignment.find('=');
          r.point.emplace_back(v.assignment.substr(0, eq), v.assignment.substr(eq + 1));
        }
        if (seed) ov.push_back("run.seed=" + std::to_string(*seed));
        r.scene_file = ref.path;
        const std::string at = point.values.empty() ? ref.at : point.values.front().at;
        const std::string what =
            ref.path.empty() ? std::string("the built-in scene") : "scene " + ref.path.string();
        try {
          r.scene =
              load_scene(ref.path.empty() ? std::nullopt : std::optional<fs::path>(ref.path), ov);
          if (check) check(r.scene);
        } catch (const SceneError& e) {
          throw SweepError(at + ": key '" + (point.values.empty() ? "scenes" : "points") +
                           "': " + what + " with the sweep's overrides: " + e.what());
        }
        r.scene_text = resolved_scene_toml(r.scene);
        const std::string stem = ref.path.empty() ? std::string() : ref.path.stem().string();
        const std::string pn = point_name(def.varied, r.point);
        // (Appended piece by piece: GCC 12 warns, wrongly, of overlap in one long + chain.)
        r.name = stem;
        if (!stem.empty() && !pn.empty()) r.name += '-';
        r.name += pn;
        if (!r.name.empty()) r.name += '-';
        r.name += 's';
        r.name += std::to_string(r.scene.run.seed);
        if (r.name == "figures" || r.name == "logs")
          throw SweepError(ref.at + ": key 'scenes': the run name '" + r.name + "' is reserved");
        if (r.name.size() > 200)
          throw SweepError(
              at + ": key 'points': the run name '" + r.name.substr(0, 60) +
              "...' is longer than 200 characters: vary fewer keys, or shorter values");
        const std::string source = ref.path.empty() ? what : ref.path.string();
        auto [it, fresh] = names.emplace(r.name, source);
        if (!fresh)
          throw SweepError(at + ": key '" + (point.values.empty() ? "scenes" : "points") +
                           "': two runs would share the folder " + r.name + " (" + it->second +
                           " and " + source + "): give the " +
                           (point.values.empty() ? "scene files" : "values") + " different names");
        r.dir = out / r.name;
        runs.push_back(std::move(r));
      }
    }
  }
  return runs;
}

}  // namespace af::sweep
