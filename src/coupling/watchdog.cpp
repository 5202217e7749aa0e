#include "coupling/watchdog.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace af {
namespace {

std::string num(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

Watchdog::Watchdog(const Simulation& sim, WatchdogLimits limits) : lim_(limits) {
  const GrainSystem& gs = sim.grains();
  e0_ = gs.kinetic_energy() + gs.elastic_energy();
  mass_in0_ = sim.gas() ? sim.gas()->mass_in() : 0.0;
  if (const PressureField* gas = sim.gas())
    mass0_ = gas->gas_mass() - gas->mass_in() + gas->mass_out();
  solves0_ = sim.gas_solves();
  const SceneDef& s = sim.scene();
  const double dr = s.grains.diameter / sim.info().kernel_width;
  rho_s_hi_ = 2.0 / 3.0 * (1.0 + lim_.rho_s_noise * dr * dr);
  floor_ = 1e-9 * s.gas.p0 * s.cell.width * s.cell.length * s.cell.gap;
}

double Watchdog::energy_bound(const Simulation& sim) const {
  const SceneDef& s = sim.scene();
  double work = 0.0;
  if (sim.gas() && s.gas.injection_pressure > 0.0) {
    const double in = std::max(0.0, sim.gas()->mass_in() - mass_in0_);
    // The isothermal work of the gas that came in, expanding to the outlet pressure, plus the
    // work the pressure gradient can do before the gas flows at all: the total fluid force,
    // at most about P_I W h, over the length of the cell (slow gas, mu ~ 1 Pa s, does this).
    work = in * std::log1p(s.gas.injection_pressure / s.gas.p0) +
           s.gas.injection_pressure * s.cell.width * s.cell.length * s.cell.gap;
  }
  return lim_.energy_factor * (e0_ + work) + floor_;
}

// Each check returns the problem it finds, or "" (inspect runs them in this order).
// Every grain's state finite and inside the cell.
std::string Watchdog::grain_problem(const Simulation& sim) const {
  std::string problem;
  const GrainStore& g = sim.grains().store();
  const SceneDef& s = sim.scene();
  const double W = s.cell.width, L = s.cell.length;
  const Walls& walls = sim.setup().domain.walls;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double v[6] = {g.x[i], g.y[i], g.vx[i], g.vy[i], g.fx[i], g.fy[i]};
    for (double e : v)
      if (!std::isfinite(e)) {
        problem = "grain " + std::to_string(g.id[i]) + " has a NaN or Inf in its state (x " +
                  num(g.x[i]) + ", y " + num(g.y[i]) + ", vx " + num(g.vx[i]) + ", vy " +
                  num(g.vy[i]) + ", fx " + num(g.fx[i]) + ", fy " + num(g.fy[i]) + ")";
        return problem;
      }
    if (g.x[i] < 0.0 || g.x[i] > W || g.y[i] < 0.0 || g.y[i] > L) {
      problem = "grain " + std::to_string(g.id[i]) + " left the cell (x = " + num(g.x[i]) +
                " m, y = " + num(g.y[i]) + " m; the cell is " + num(W) + " x " + num(L) + " m)";
      return problem;
    }
    // A domain that is not the box (the radial cell): its walls must hold the grain's centre.
    if (!walls.box && !walls.holds(g.x[i], g.y[i], 0.0)) {
      const Domain& dom = sim.setup().domain;
      problem = "grain " + std::to_string(g.id[i]) +
                " left the cell (r = " + num(std::hypot(g.x[i] - dom.cx, g.y[i] - dom.cy)) +
                " m from the centre; the grains' annulus is " + num(dom.hole_radius) + " to " +
                num(dom.outer_radius) + " m)";
      return problem;
    }
  }
  return "";
}

// The gas pressure finite, positive and within what the boundaries and the packing allow; the
// gas mass finite and balanced against the boundary fluxes.
std::string Watchdog::gas_problem(const Simulation& sim) const {
  std::string problem;
  const SceneDef& s = sim.scene();
  if (const PressureField* gas = sim.gas()) {
    const Field2D& p = gas->pressure();
    for (int j = 0; j < p.ny; ++j)
      for (int i = 0; i < p.nx; ++i) {
        const double v = p.data[static_cast<std::size_t>(j) * p.nx + i];
        if (!std::isfinite(v) || v <= 0.0) {
          problem = "the gas pressure is " +
                    (std::isfinite(v) ? num(v) + " Pa (not positive)" : std::string("NaN or Inf")) +
                    " in grid cell (" + std::to_string(i) + ", " + std::to_string(j) + ")";
          return problem;
        }
      }
    if (!std::isfinite(gas->gas_mass())) {
      problem = "the gas mass is NaN or Inf";
      return problem;
    }
    // Bounds of the pressure: the inlet's range over the ramp (P0 to P0 + P_I) and the outlet,
    // widened by the pores' compression where grains move (WatchdogLimits).
    const double p0 = s.gas.p0, p_top = p0 + s.gas.injection_pressure;
    double lo = std::min(p0, gas->boundary().inlet_pressure(sim.time())), hi = p_top;
    if (sim.grains_move()) {
      const double phi_min = std::max(0.05, 1.0 - rho_s_hi_);
      lo *= phi_min, hi /= phi_min;
    } else {
      lo -= lim_.pressure_slack * p_top, hi += lim_.pressure_slack * p_top;
    }
    for (int j = 0; j < p.ny; ++j)
      for (int i = 0; i < p.nx; ++i) {
        const double v = p.data[static_cast<std::size_t>(j) * p.nx + i];
        if (v < lo || v > hi) {
          problem = "the gas pressure is " + num(v) + " Pa in grid cell (" + std::to_string(i) +
                    ", " + std::to_string(j) + "), outside the range the boundaries and the " +
                    "packing allow (" + num(lo) + " to " + num(hi) +
                    " Pa): the gas step overshoots; lower gas.update_interval, or use "
                    "gas.theta = 1";
          return problem;
        }
      }
    const double mass = gas->gas_mass(), in = gas->mass_in(), out = gas->mass_out();
    const double err = std::abs(mass - (mass0_ + in - out));
    const double scale = std::abs(mass) + std::abs(in) + std::abs(out);
    double rel = lim_.mass_balance_floor;
    // A solve to a relative residual r loses or makes about r of the gas it moves: measured,
    // 8.9e-9 of the gas after 1,500 solves at 1e-10 and 6e-7 at 1e-6 on the tiny scene, 3e-8
    // after 245 at 1e-10 in a 3e6 Pa run; the bound is ten times tolerance x solves. (It once
    // carried sqrt(cells) as well, ~150 times the gas handled: it could never fire.)
    if (sim.setup().gas.implicit())
      rel +=
          10.0 * s.gas.tolerance * static_cast<double>(std::max(1L, sim.gas_solves() - solves0_));
    if (!(err <= rel * scale)) {
      problem = "the gas mass balance is off by " + num(err / scale) +
                " of the gas handled (mass + in + out; the limit is " + num(rel) +
                "): the gas solve lost or made gas; lower gas.tolerance";
      return problem;
    }
  }
  return "";
}

// The solid fraction within [0, rho_s_max] and the deposit's noise.
std::string Watchdog::solid_fraction_problem(const Simulation& sim) const {
  std::string problem;
  {
    const Field2D& rs = sim.medium().rho_s;
    const double hi = rho_s_hi_;
    for (std::size_t c = 0; c < rs.data.size(); ++c) {
      const double v = rs.data[c];
      if (!(v >= 0.0 && v <= hi)) {
        problem = "the solid fraction is " + num(v) + " in grid cell (" +
                  std::to_string(c % rs.nx) + ", " + std::to_string(c / rs.nx) + "), outside [0, " +
                  num(hi) +
                  "] (more solid than the cell holds, beyond the deposit's noise): grains are "
                  "piling through each other; raise grains.stiffness";
        return problem;
      }
    }
  }
  return "";
}

// The overlaps within the contact model's range, and no energy the sources could not give.
std::string Watchdog::grain_energy_problem(const Simulation& sim) const {
  std::string problem;
  const GrainSystem& gs = sim.grains();
  if (sim.grains_move()) {
    const double ov = gs.max_overlap_rel();
    if (ov > lim_.max_overlap_rel) {
      problem = "a contact overlaps by " + num(100.0 * ov) +
                "% of the grain diameter (the limit is " + num(100.0 * lim_.max_overlap_rel) +
                "%): the contacts are too soft for the load; raise grains.stiffness (0 = auto, "
                "300 h max(P_I, 1e5 Pa))";
      return problem;
    }
    const double e = gs.kinetic_energy() + gs.elastic_energy();
    const double bound = energy_bound(sim);
    if (!(e <= bound)) {
      problem =
          "the grains' kinetic + elastic energy (" + num(e) +
          " J) grew beyond what could feed it (" + num(bound) + " J = " + num(lim_.energy_factor) +
          " x (initial energy + the work the injected gas can do)): the grain step is unstable; "
          "raise grains.steps_per_contact";
      return problem;
    }
  }
  return "";
}

HealthReport Watchdog::inspect(const Simulation& sim) const {
  HealthReport r;
  for (const auto check : {&Watchdog::grain_problem, &Watchdog::gas_problem,
                           &Watchdog::solid_fraction_problem, &Watchdog::grain_energy_problem})
    if (!(r.problem = (this->*check)(sim)).empty()) break;
  return r;
}

void Watchdog::check(const Simulation& sim) const {
  const HealthReport r = inspect(sim);
  if (r.ok()) return;
  char b[96];
  std::snprintf(b, sizeof b, "unstable at t = %.6g s (step %ld): ", sim.time(), sim.steps());
  throw WatchdogError(std::string(b) + r.problem);
}

}  // namespace af
