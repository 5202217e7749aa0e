#pragma once
// A health check on a running Simulation (issue E): the run loop calls it at every output time
// and stops a run that went unstable anyway, with a message saying what broke and where.
#include <stdexcept>
#include <string>

#include "coupling/simulation.hpp"

namespace af {

class WatchdogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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

  // Checks NaN/Inf in grain positions, velocities and forces and in the gas pressure, pressure
  // not positive, grain centres outside the cell, the overlap limit and the energy bound.
  HealthReport inspect(const Simulation& sim) const;
  // inspect(), throwing WatchdogError with the message "unstable at t = ..., step ...: <problem>".
  void check(const Simulation& sim) const;

  double energy_bound(const Simulation& sim) const;
  double energy0() const { return e0_; }
  double mass_in0() const { return mass_in0_; }

 private:
  WatchdogLimits lim_;
  double e0_ = 0.0;        // J, kinetic + elastic at construction
  double mass_in0_ = 0.0;  // Pa m^3, gas mass in at construction
  double floor_ = 0.0;     // J, absolute slack: 1e-9 P0 W L h
};

}  // namespace af
