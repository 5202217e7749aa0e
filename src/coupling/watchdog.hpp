#pragma once
// A health check on a running Simulation (issue E): the run loop calls it at every output time
// and stops a run that went unstable anyway, with a message saying what broke and where.
#include <stdexcept>
#include <string>
#include "core/error.hpp"

#include "coupling/simulation.hpp"

namespace af {

class WatchdogError : public Error {
 public:
  explicit WatchdogError(const std::string& what) : Error(what, ExitCode::failure) {}
};

struct WatchdogLimits {
  // Worst grain-grain or grain-wall overlap, relative to the pair's mean diameter. Far above the
  // ~2% the default stiffness gives: at this point grains are passing through each other.
  double max_overlap_rel = 0.25;
  // Mechanical energy (kinetic + elastic) may not exceed this factor times everything that could
  // have fed it: the initial energy plus the isothermal work the injected gas can do expanding to
  // the outlet pressure, mass_in ln((P0 + P_I) / P0), plus P_I W L h (the pressure gradient's
  // force on the packing, at most about P_I W h, over the cell's length).
  double energy_factor = 2.0;
  // Gas pressure. With the grains frozen, diffusion alone moves the gas and keeps P between its
  // boundary values (a maximum principle both solvers keep): P within
  // [min(P0, inlet), P0 + P_I] +- this fraction of P0 + P_I, rounding and solver tolerance
  // only. A scheme that overshoots leaves it by far (Crank-Nicolson at 30x its limit: +67%).
  double pressure_slack = 1e-6;
  // With moving grains the pores also compress and expand the gas (P = q / phi with the gas
  // content q held while phi changes): a slow gas (mu = 1 Pa s) was measured at 0.85 P0 where
  // grains opened the packing. The bound is then the widest such change, phi between phi_min
  // and 1: P within [min(P0, inlet) phi_min, (P0 + P_I) / phi_min], phi_min = 1 - the solid
  // fraction bound below (at least 0.05, the gas solver's own floor).
  // Solid fraction on the gas grid: at most 2/3 (an area fraction of one: the cell all solid)
  // times 1 + f (d / W)^2, the averaging's sampling noise: a kernel of half-width W averages
  // about (W / d)^2 grains (measured with W = dx: 0.661 at rho_s0 = 0.42 for W = d, 0.47 for
  // W = 3 d; a finer grid at the same W sees the same noise).
  double rho_s_noise = 0.5;
  // Gas mass balance, |mass - (mass0 + in - out)| relative to mass + in + out: conservative
  // fluxes keep it at rounding level with the explicit solver (1e-14 measured), below this
  // floor; the implicit solver leaves each update's residual (gas.tolerance, relative), so its
  // bound adds 10 gas.tolerance per solve (a 3e6 Pa run reached 3e-8 in 245 at 1e-10).
  double mass_balance_floor = 1e-9;
};

// What the check found; ok() when nothing is wrong.
struct HealthReport {
  std::string problem;  // empty = healthy
  bool ok() const { return problem.empty(); }
};

class Watchdog {
 public:
  // Takes the reference energy from the simulation's state now (call it before the first step,
  // or after restoring a checkpoint).
  explicit Watchdog(const Simulation& sim, WatchdogLimits limits = {});

  // Checks NaN/Inf in grain positions, velocities and forces and in the gas pressure, the
  // pressure bounds, the solid fraction bounds, the gas mass balance, grain centres outside the
  // cell, the overlap limit and the energy bound.
  HealthReport inspect(const Simulation& sim) const;
  // inspect(), throwing WatchdogError with the message "unstable at t = ..., step ...: <problem>".
  void check(const Simulation& sim) const;

  double energy_bound(const Simulation& sim) const;
  double energy0() const { return e0_; }
  double mass_in0() const { return mass_in0_; }

 private:
  // inspect()'s checks in its order, each the problem it finds or "".
  std::string grain_problem(const Simulation& sim) const;
  std::string gas_problem(const Simulation& sim) const;
  std::string solid_fraction_problem(const Simulation& sim) const;
  std::string grain_energy_problem(const Simulation& sim) const;

  WatchdogLimits lim_;
  double e0_ = 0.0;        // J, kinetic + elastic at construction
  double mass_in0_ = 0.0;  // Pa m^3, gas mass in at construction
  double mass0_ = 0.0;     // Pa m^3, gas mass balance at construction: mass - in + out
  long solves0_ = 0;       // the simulation's gas solves at construction
  double rho_s_hi_ = 1.0;  // the solid fraction bound (see WatchdogLimits)
  double floor_ = 0.0;     // J, absolute slack: 1e-9 P0 W L h
};

}  // namespace af
