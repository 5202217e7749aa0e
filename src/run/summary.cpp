#include "run/summary.hpp"

#include "core/hash.hpp"
#include "core/json_text.hpp"
#include "core/version.hpp"
#include "io/atomic_file.hpp"
#include "io/run_files.hpp"

namespace af::run {

std::string summary_json(const RunSummary& s) {
  const SimulationInfo& info = s.info;
  const StepTimers& tm = s.timers;
  using nlohmann::ordered_json;
  ordered_json j;
  // What made the numbers: results of the implicit gas depend on the build flags (-march).
  j["aerofrac"] = provenance_object();
  j["warnings"] = s.warnings;
  // Where the grains came from: null for a generated packing.
  j["from"] =
      s.from_path.empty()
          ? ordered_json(nullptr)
          : ordered_json{{"path", s.from_path}, {"kind", s.from_kind}, {"fnv1a64", s.from_hash}};
  j["steps"] = s.steps;
  j["sim_time_s"] = s.sim_time;
  j["wall_s"] = s.wall_s;
  j["step_wall_s"] = s.step_wall_s;
  j["grain_steps_per_s"] = s.grain_steps_per_s;
  j["threads"] = s.threads;
  j["state_hash"] = Hasher::to_hex(s.state_hash);
  j["gas_hash"] = Hasher::to_hex(s.gas_hash);
  j["grains"] = info.grains;
  j["dt"] = info.dt;
  j["contact_time"] = info.contact_time;
  j["stiffness"] = info.stiffness;
  j[s.radial ? "final_tip_radius" : "final_tip_y"] = s.final_tip_y;
  j["resumed_from_step"] = s.resumed_from_step;
  j["wall_s_earlier_sessions"] = s.wall_s_earlier_sessions;
  j["stop"] = {{"reason", s.stop_reason},
               {"time_s", s.sim_time},
               {"tip_last_grew_at_s", s.tip_last_grew_at_s}};
  j["kernel_width"] = info.kernel_width;
  j["packing"] = {{"area_fraction", info.packing.area_fraction},
                  {"rho_s_mean", info.rho_s_mean},
                  {"worst_overlap_rel", info.packing.worst_overlap_rel},
                  {"rho_s_fluctuation", info.rho_s_fluctuation},
                  {"rho_s_fluctuation_interior", info.rho_s_fluctuation_interior},
                  {"iterations", info.packing.iterations}};
  j["grid"] = {{"nx", info.nx},
               {"ny", info.ny},
               {"dx", info.dx},
               {"dy", info.dy},
               {"origin", ordered_json::array({0.0, 0.0})}};
  j["timers_s"] = {{"neighbors", tm.neighbors},
                   {"contacts", tm.contacts},
                   {"deposit", tm.deposit},
                   {"gas", tm.gas},
                   {"interpolation", tm.interpolation},
                   {"integration_and_plate_friction", tm.integration}};
  j["sleeping_skipped_fraction"] = s.sleeping_skipped_fraction;
  return json_file_text(j);
}

void write_summary(const std::filesystem::path& dir, const RunSummary& s) {
  write_file_atomic(dir / run_file::kSummary, summary_json(s));
}

}  // namespace af::run
