#include "sweep/sweep_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/json_text.hpp"

namespace af::sweep {
namespace {

// Late phase, 1 thread: 13.1-14.0 ms a step at 199,869 grains; the serial fraction is
// 2 / S(2) - 1 with the 2-thread speed-up S(2) = 1.78 (bench/RESULTS.md, ninth session).
constexpr double kSecondsPerGrainStep = 68e-9;
constexpr double kSerialFraction = 0.12;

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q;
  q.reserve(s.size() + 2);
  q.push_back('"');
  for (char c : s) {
    if (c == '"') q.push_back('"');
    q.push_back(c);
  }
  q.push_back('"');
  return q;
}

// An estimate that is a count (grains, steps, megabytes) as a JSON integer; null when it is not
// finite.
nlohmann::ordered_json whole(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(std::llround(v))
                          : nlohmann::ordered_json(nullptr);
}

// The varied keys of the runs' points, in the order they first appear.
std::vector<std::string> varied_keys(const std::vector<PlannedRun>& runs) {
  std::vector<std::string> keys;
  for (const PlannedRun& r : runs)
    for (const auto& [k, v] : r.point)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  return keys;
}

// A run's value of a varied key, as the sweep file gave it; empty when its point has none.
std::string point_value(const PlannedRun& r, const std::string& key) {
  for (const auto& [k, v] : r.point)
    if (k == key) return v;
  return "";
}

nlohmann::ordered_json scene_file_json(const PlannedRun& r) {
  if (r.scene_file.empty()) return nullptr;
  return std::filesystem::absolute(r.scene_file).lexically_normal().string();
}

}  // namespace

RunResources estimate_resources(const SceneSetup& setup, int threads, double resident_bytes) {
  RunResources r;
  r.threads = std::max(1, threads);
  r.grains = setup.grains.expected_count;
  r.steps = std::ceil(setup.def.run.end_time / setup.grains.dt_bound);
  const double speedup = 1.0 / (kSerialFraction + (1.0 - kSerialFraction) / r.threads);
  r.minutes = r.steps * r.grains * kSecondsPerGrainStep / speedup / 60.0;
  // 30% and 100 MB above the preflight's estimate: a scheduler kills a job at its limit.
  r.mem_mb = std::ceil(1.3 * resident_bytes / (1024.0 * 1024.0) + 100.0);
  return r;
}

std::string plan_json(const SweepDef& def, const std::filesystem::path& out,
                      const std::vector<PlannedRun>& runs, const std::vector<RunState>& states,
                      const std::vector<RunResources>& res) {
  using nlohmann::ordered_json;
  const std::filesystem::path abs_out = std::filesystem::absolute(out).lexically_normal();
  ordered_json j;
  j["sweep"] = std::filesystem::absolute(def.file).lexically_normal().string();
  j["out"] = abs_out.string();
  j["runs"] = ordered_json::array();
  ordered_json names = ordered_json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PlannedRun& r = runs[i];
    ordered_json run = {{"name", r.name},
                        {"dir", (abs_out / r.dir.filename()).string()},
                        {"scene_file", scene_file_json(r)},
                        {"seed", r.scene.run.seed},
                        {"injection_pressure", r.scene.gas.injection_pressure}};
    // A sweep without varied keys keeps the plan it had before [grid] and [[points]].
    if (!r.point.empty()) {
      ordered_json point = ordered_json::object();
      for (const auto& [k, v] : r.point) point[k] = v;
      run["point"] = std::move(point);
    }
    run["state"] = state_text(states[i]);
    run["threads"] = res[i].threads;
    run["grains"] = whole(res[i].grains);
    run["steps"] = whole(res[i].steps);
    run["mem_mb"] = whole(res[i].mem_mb);
    // An estimate: to a tenth of a minute.
    run["minutes"] = std::round(res[i].minutes * 10.0) / 10.0;
    j["runs"].push_back(std::move(run));
    names.push_back(r.name);
  }
  // One figure group: every run, figures into OUT/figures.
  const ordered_json all = {
      {"name", "all"}, {"dir", (abs_out / "figures").string()}, {"runs", names}};
  j["groups"] = ordered_json::array();
  j["groups"].push_back(all);
  return json_file_text(j);
}

std::string sweep_csv(const std::vector<PlannedRun>& runs,
                      const std::vector<std::optional<analysis::RunSummary>>& summaries) {
  const std::vector<std::string> varied = varied_keys(runs);
  std::string c = "run,scene,seed,";
  for (const std::string& k : varied) c += csv_cell(k) + ",";
  // A sweep with radial runs has their R_t beside the channel runs' Y_t.
  const bool radial = std::any_of(
      runs.begin(), runs.end(), [](const PlannedRun& r) { return r.scene.cell.shape == "radial"; });
  c += "injection_pressure_pa,cell_width_m,cell_length_m,end_time_s,steps,"
       "sim_time_s,stop_reason,final_tip_y_m,";
  c += radial ? "final_tip_radius_m,wall_s,state_hash\n" : "wall_s,state_hash\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PlannedRun& r = runs[i];
    c += fmt::format("{},{},{},", csv_cell(r.name),
                     csv_cell(r.scene_file.empty() ? "(built-in)" : r.scene_file.string()),
                     r.scene.run.seed);
    for (const std::string& k : varied) c += csv_cell(point_value(r, k)) + ",";
    c += fmt::format("{},{},{},{}", r.scene.gas.injection_pressure, r.scene.cell.width,
                     r.scene.cell.length, r.scene.run.end_time);
    const auto& s = summaries[i];
    auto number = [&](const char* key) {
      const auto v = s ? s->number(key) : std::nullopt;
      return v ? fmt::format("{}", *v) : std::string();
    };
    auto text = [&](const char* key) {
      const auto v = s ? s->text(key) : std::nullopt;
      return v ? csv_cell(*v) : std::string();
    };
    c += fmt::format(",{},{},{},{},", number("steps"), number("sim_time_s"), text("stop.reason"),
                     number("final_tip_y"));
    if (radial) c += number("final_tip_radius") + ",";
    c += fmt::format("{},{}\n", number("wall_s"), text("state_hash"));
  }
  return c;
}

}  // namespace af::sweep
