#include "io/run_files.hpp"

#include <cstdio>

namespace af {

RunFileSet::RunFileSet(std::vector<RunFileKind> kinds) : kinds_(std::move(kinds)) {
  std::string alt;
  for (const RunFileKind& k : kinds_) {
    if (!alt.empty()) alt += '|';
    alt.append("(?:").append(k.pattern).append(")");
    const auto slash = k.pattern.find('/');
    if (slash != std::string::npos) {
      const std::string folder = k.pattern.substr(0, slash);
      bool known = false;
      for (const std::string& f : folders_) known = known || f == folder;
      if (!known) folders_.push_back(folder);
    }
  }
  any_ = std::regex("(?:" + alt + R"()(?:\.tmp(?:\.[0-9]+)?|\.progress)?)");
  temporary_ = std::regex(R"(.*\.tmp(?:\.[0-9]+)?)");
}

bool RunFileSet::contains(const std::string& rel) const {
  return std::regex_match(rel, any_);
}

bool RunFileSet::is_temporary(const std::string& rel) const {
  return contains(rel) && std::regex_match(rel, temporary_);
}

RunFileSet RunFileSet::with(RunFileKind kind) const {
  std::vector<RunFileKind> k = kinds_;
  k.push_back(std::move(kind));
  return RunFileSet(std::move(k));
}

const RunFileSet& run_files() {
  static const RunFileSet set({
      {"scene", R"(scene\.toml)", "the resolved scene: every key with the value the run used",
       "the start (a resume: when run.end_time grew)"},
      {"metrics", R"(metrics\.csv)", "one row per output (and per run.metrics_interval)",
       "every output and every run.metrics_interval"},
      {"summary", R"(summary\.json)", "what the run was and how it ended", "the end"},
      {"checkpoint", R"(checkpoint\.bin)", "the state to resume from",
       "run.checkpoint_interval, run.checkpoint_wall_minutes, a stop signal, the end"},
      {"log", R"(log\.txt)", "what the run said", "every line the run says"},
      {"lock", R"(\.lock)", "the writer's lock", "held from the claim to the end"},
      {"movies", R"((density|pressure)\.mp4)", "the frames as movies", "after the end"},
      {"figures", R"(figures/[A-Za-z0-9_]+\.(png|pdf|csv|gp|json))", "the run's own figures",
       "after the end (run.figures)"},
      {"frames", R"(frames/(density|pressure)_[0-9]+\.png)", "density and pressure frames",
       "every output (render.enabled)"},
      {"fields", R"(fields/(pressure|solid_fraction)_[0-9]+\.npy)", "P and rho_s on the grid",
       "every output (run.dump_fields, --dump-fields)"},
      {"fields", R"(fields/fields_[0-9]+\.json)", "the fields' time and grid",
       "every output (run.dump_fields, --dump-fields)"},
      {"grains", R"(grains/grains_[0-9]+\.afg)", "every grain at an output (run.dump_grains)",
       "every output (run.dump_grains)"},
  });
  return set;
}

namespace run_file {

std::string index_text(int index) {
  char b[16];
  std::snprintf(b, sizeof b, "%05d", index);
  return b;
}

std::string field(std::string_view name, int index) {
  return std::string(kFields) + "/" + std::string(name) + "_" + index_text(index) + ".npy";
}

std::string field_side(int index) {
  return std::string(kFields) + "/fields_" + index_text(index) + ".json";
}

std::string grain_dump(int index) {
  return std::string(kGrains) + "/grains_" + index_text(index) + ".afg";
}

}  // namespace run_file
}  // namespace af
