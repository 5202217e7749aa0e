#include "run/run_limits.hpp"

#include <fmt/format.h>

#include <cmath>

#include "coupling/watchdog.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
namespace {

[[noreturn]] void refuse(const std::string& what) {
  throw SceneError(what);
}

// An interval key (s) against the time step: 0 is off where `zero_off`; a positive interval
// shorter than a step would put several outputs (or rows, or checkpoints) on one step.
void check_interval(const char* key, double interval, double dt, bool zero_off) {
  if (zero_off && interval == 0.0) return;
  if (!(interval >= dt))
    refuse(
        fmt::format("key '{}' = {:g} s is shorter than the time step dt = {:.4g} s: give at "
                    "least dt{}",
                    key, interval, dt, zero_off ? " (or 0: none)" : ""));
}

}  // namespace

void check_run_limits(const SceneDef& s, const Simulation& sim) {
  const SimulationInfo& info = sim.info();
  const double dt = info.dt;
  const std::string dt_keys =
      "grains.density, grains.stiffness, grains.restitution, grains.steps_per_contact and the "
      "grains' radii";
  // The time step: t_c of the lightest pair over grains.steps_per_contact.
  if (!(std::isfinite(dt) && dt > 0.0))
    refuse(
        fmt::format("the time step dt = {:g} s is not a positive finite number (dt = t_c / "
                    "grains.steps_per_contact, t_c of the lightest pair from {})",
                    dt, dt_keys));
  // Central differences on a damped spring are stable for dt w0 <= 2 (sqrt(1 + zeta^2) - zeta)
  // (w0 = sqrt(k / m_eff)); with dt = t_c / n and t_c = pi / (w0 sqrt(1 - zeta^2)), a heavily
  // damped contact (restitution near 0: zeta near 1) makes t_c, and dt, grow without bound.
  const double z = info.zeta;
  const double dt_w0 = M_PI / (s.grains.steps_per_contact * std::sqrt(std::max(0.0, 1.0 - z * z)));
  const double stable = 2.0 * (std::sqrt(1.0 + z * z) - z);
  if (!(dt_w0 <= stable))
    refuse(
        fmt::format("key 'grains.restitution' = {:g} (damping ratio {:.6g}) with "
                    "grains.steps_per_contact = {:g}: the time step is {:.3g} / w0, above the "
                    "stability limit {:.3g} / w0 of the damped contact; raise "
                    "grains.restitution or grains.steps_per_contact (at least {:.3g})",
                    s.grains.restitution, z, s.grains.steps_per_contact, dt_w0, stable,
                    std::ceil(s.grains.steps_per_contact * dt_w0 / stable)));
  const double steps = s.run.end_time / dt;
  if (!(steps <= kMaxSteps))
    refuse(
        fmt::format("key 'run.end_time' = {:g} s is {:.3g} steps of dt = {:.4g} s, more than "
                    "the limit of {:.0e}: shorten run.end_time, or check {} (they set dt)",
                    s.run.end_time, steps, dt, kMaxSteps, dt_keys));
  check_interval("run.output_interval", s.run.output_interval, dt, false);
  check_interval("run.metrics_interval", s.run.metrics_interval, dt, true);
  check_interval("run.checkpoint_interval", s.run.checkpoint_interval, dt, true);
  if (s.run.checkpoint_interval > 0.0 &&
      !(s.run.end_time / s.run.checkpoint_interval <= kMaxCheckpoints))
    refuse(
        fmt::format("key 'run.checkpoint_interval' = {:g} s makes {:.3g} checkpoints to "
                    "run.end_time = {:g} s, more than the limit of {:.0e} (each writes the "
                    "whole state): give at least {:.4g} s",
                    s.run.checkpoint_interval, s.run.end_time / s.run.checkpoint_interval,
                    s.run.end_time, kMaxCheckpoints, s.run.end_time / kMaxCheckpoints));
  // The start: its energy finite (a start file's velocity of 1e300 m/s is not), and the
  // watchdog's bounds finite, or it could never fire.
  const double ke = sim.grains().kinetic_energy();
  if (!std::isfinite(ke))
    refuse(
        fmt::format("the grains' kinetic energy at the start is {:g} J: a start velocity "
                    "(grains.from, grains.initial_speed) is too large to compute with",
                    ke));
  if (const PressureField* gas = sim.gas()) {
    const double mass = gas->gas_mass();
    if (!(std::isfinite(mass) && mass > 0.0 && std::isnormal(mass)))
      refuse(
          fmt::format("key 'gas.p0' = {:g} Pa: the cell's gas content is {:g} Pa m^3, which "
                      "the gas balance cannot divide by; give a larger gas.p0",
                      s.gas.p0, mass));
    const Watchdog w(sim);
    if (!std::isfinite(w.energy_bound(sim)))
      refuse(
          fmt::format("keys 'gas.p0' = {:g} Pa and 'gas.injection_pressure' = {:g} Pa: the "
                      "work the injected gas can do (P_I log(1 + P_I / P0)) is not finite; "
                      "give a larger gas.p0",
                      s.gas.p0, s.gas.injection_pressure));
    if (!sim.setup().gas.implicit()) {
      // The first update's sub-steps (the advective bound includes the grains' start velocities).
      const double h = s.gas.safety * gas->explicit_limit(sim.medium());
      const double n = dt * s.gas.update_interval / h;
      if (!(n <= kMaxExplicitSubsteps))
        refuse(fmt::format(
            "the explicit gas update would take {:.3g} sub-steps (stability limit {:.3g} s x "
            "gas.safety = {:g}, for a gas update of {:.3g} s: dt x gas.update_interval = {}), "
            "more than the limit of {:.0e}: raise gas.viscosity (now {:g} Pa s) or gas.safety, "
            "lower gas.update_interval, use gas.solver = \"implicit\", or check the start "
            "velocities",
            n, gas->explicit_limit(sim.medium()), s.gas.safety, dt * s.gas.update_interval,
            s.gas.update_interval, kMaxExplicitSubsteps, s.gas.viscosity));
    }
  }
}

}  // namespace af::run
