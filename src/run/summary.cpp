#include "run/summary.hpp"

#include <fmt/format.h>

#include "core/hash.hpp"
#include "core/json_text.hpp"
#include "core/version.hpp"

namespace af::run {

std::string summary_json(const RunSummary& s) {
  const SimulationInfo& info = s.info;
  const StepTimers& tm = s.timers;
  // What made the numbers: results of the implicit gas depend on the build flags (-march).
  std::string warnings = "[";
  for (std::size_t i = 0; i < s.warnings.size(); ++i)
    warnings += (i ? ", " : "") + json_string(s.warnings[i]);
  warnings += "]";
  // Where the grains came from: null for a generated packing.
  const std::string from =
      s.from_path.empty()
          ? std::string("null")
          : fmt::format("{{\"path\": {}, \"kind\": {}, \"fnv1a64\": {}}}", json_string(s.from_path),
                        json_string(s.from_kind), json_string(s.from_hash));
  return fmt::format(
      "{{\n  \"aerofrac\": {},\n"
      "  \"warnings\": {},\n  \"from\": {},\n  \"steps\": {},\n  \"sim_time_s\": {:.9g},\n  "
      "\"wall_s\": {:.3f},\n"
      "  \"step_wall_s\": {:.3f},\n  \"grain_steps_per_s\": {:.4g},\n  \"threads\": {},\n"
      "  \"state_hash\": \"{}\",\n  \"gas_hash\": \"{}\",\n  \"grains\": {},\n  \"dt\": {:.6g},\n"
      "  \"contact_time\": {:.6g},\n  \"stiffness\": {:.6g},\n  \"final_tip_y\": {:.6g},\n"
      "  \"resumed_from_step\": {},\n  \"wall_s_earlier_sessions\": {:.3f},\n"
      "  \"stop\": {{\"reason\": \"{}\", \"time_s\": {:.9g}, \"tip_last_grew_at_s\": {:.9g}}},\n"
      "  \"kernel_width\": {:.9g},\n"
      "  \"packing\": {{\"area_fraction\": {:.6f}, \"rho_s_mean\": {:.6f}, "
      "\"worst_overlap_rel\": {:.4g}, \"rho_s_fluctuation\": {:.4g}, "
      "\"rho_s_fluctuation_interior\": {:.4g}, \"iterations\": {}}},\n"
      "  \"grid\": {{\"nx\": {}, \"ny\": {}, \"dx\": {:.9g}, \"dy\": {:.9g}, \"origin\": [0.0, "
      "0.0]}},\n"
      "  \"timers_s\": {{\"neighbors\": {:.3f}, \"contacts\": {:.3f}, \"deposit\": {:.3f}, "
      "\"gas\": {:.3f}, \"interpolation\": {:.3f}, \"integration_and_plate_friction\": {:.3f}}},\n"
      "  \"sleeping_skipped_fraction\": {:.4g}\n}}\n",
      provenance_json(), warnings, from, s.steps, s.sim_time, s.wall_s, s.step_wall_s,
      s.grain_steps_per_s, s.threads, Hasher::to_hex(s.state_hash), Hasher::to_hex(s.gas_hash),
      info.grains, info.dt, info.contact_time, info.stiffness, s.final_tip_y, s.resumed_from_step,
      s.wall_s_earlier_sessions, s.stop_reason, s.sim_time, s.tip_last_grew_at_s, info.kernel_width,
      info.packing.area_fraction, info.rho_s_mean, info.packing.worst_overlap_rel,
      info.rho_s_fluctuation, info.rho_s_fluctuation_interior, info.packing.iterations, info.nx,
      info.ny, info.dx, info.dy, tm.neighbors, tm.contacts, tm.deposit, tm.gas, tm.interpolation,
      tm.integration, s.sleeping_skipped_fraction);
}

}  // namespace af::run
