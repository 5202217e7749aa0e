#pragma once
// RUN/summary.json: what a finished run reports (the keys are listed in docs/guide/run-folder.md;
// scripts and `aerofrac tradeoff` read them by name).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "coupling/simulation.hpp"

namespace af::run {

struct RunSummary {
  long steps = 0;
  double sim_time = 0.0;
  double wall_s = 0.0;       // all sessions
  double step_wall_s = 0.0;  // this session's loop
  double grain_steps_per_s = 0.0;
  int threads = 0;
  std::uint64_t state_hash = 0, gas_hash = 0;
  double final_tip_y = 0.0;  // the tip in the domain's coordinate: Y_t, or a radial run's R_t
  bool radial = false;       // which: the key final_tip_y, or final_tip_radius
  long resumed_from_step = -1;
  double wall_s_earlier_sessions = 0.0;
  std::string stop_reason;          // "end_time", "tip_stall" or "tip_slowed"
  double tip_last_grew_at_s = 0.0;  // run.stop_after_tip_stall's reference time
  SimulationInfo info;
  StepTimers timers;
  double sleeping_skipped_fraction = 0.0;  // this session's grain-steps whose force sleeping kept
  std::vector<std::string> warnings;       // scene_warnings of the scene
  // grains.from: the file the grains started from (empty: a generated packing), its kind, hash.
  std::string from_path, from_kind, from_hash;
};

// The JSON text (nlohmann-json, indented by 2; a number that is not finite is null),
// "\n"-terminated.
std::string summary_json(const RunSummary& s);

// The summary writer (io/run_files.hpp's "summary"): RUN/summary.json at the run's end, the
// last file a run writes before its movies; a folder with it holds a finished run.
inline constexpr const char* kSummaryFiles = "summary";
void write_summary(const std::filesystem::path& dir, const RunSummary& s);

}  // namespace af::run
