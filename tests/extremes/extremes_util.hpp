#pragma once
// Runs one small scene for a few hundred steps and measures what issue E item 4 asks of it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "coupling/simulation.hpp"
#include "coupling/watchdog.hpp"
#include "scene/scene_parser.hpp"

namespace af::extremes {

struct Case {
  double p_i = 2e5;   // Pa
  double mu = 0.018;  // Pa s
  double rho_s0 = 0.42;
  double k = 0.0;     // N/m, 0 = auto
  double d = 140e-6;  // m
  std::string solver = "explicit";
  double ramp = 0.0;    // s, gas.ramp_time; 0 = the full P_I at once, the harshest start
  bool radial = false;  // the radial cell: a disk of the same size, gas in through its hole
};

// The radial cell of a case: a disk of radius 1.5 mm or 10 d, its hole the larger of 0.6 mm and
// 3.2 d (it must hold a gas cell, 3 d, and stay under half the radius).
inline double radial_hole(const Case& c) {
  return std::max(6e-4, 3.2 * c.d);
}

struct Outcome {
  bool refused = false;
  std::string refusal;  // the SceneError message
  long steps = 0;
  std::size_t grains = 0;
  double dt = 0.0;
  bool finite = true;
  bool inside = true;
  double max_overlap = 0.0;  // worst over the run, / d
  double balance = 0.0;      // worst |gas_mass - (m0 + in - out)| / m0
  std::string watchdog;      // first watchdog problem, empty if none
  double wall_s = 0.0;
};

inline std::vector<std::string> overrides(const Case& c) {
  // A cell of at least 3 mm and 10 grain diameters: a few dozen to ~3000 grains.
  const double cell = std::max(3e-3, 10.0 * c.d);
  auto s = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return std::string(b);
  };
  std::vector<std::string> o = {"grains.diameter=" + s(c.d),  "grains.rho_s0=" + s(c.rho_s0),
                                "grains.stiffness=" + s(c.k), "gas.injection_pressure=" + s(c.p_i),
                                "gas.viscosity=" + s(c.mu),   "gas.solver=\"" + c.solver + "\"",
                                "gas.ramp_time=" + s(c.ramp), "render.enabled=false",
                                "render.movie=false"};
  if (c.radial) {
    o.push_back("cell.shape=\"radial\"");
    o.push_back("cell.radius=" + s(std::max(1.5e-3, 10.0 * c.d)));
    o.push_back("cell.hole_radius=" + s(radial_hole(c)));
  } else {
    o.push_back("cell.width=" + s(cell));
    o.push_back("cell.length=" + s(cell));
  }
  return o;
}

inline Outcome run_case(const Case& c, long steps = 400) {
  Outcome o;
  SceneDef scene;
  try {
    scene = load_scene_text("", "extreme.toml", overrides(c));
  } catch (const SceneError& e) {
    o.refused = true;
    o.refusal = e.what();
    return o;
  }
  std::unique_ptr<Simulation> sim_p;
  try {
    sim_p = std::make_unique<Simulation>(scene);
  } catch (const std::exception& e) {  // the packing cannot be built: a refusal at the start
    o.refused = true;
    o.refusal = e.what();
    return o;
  }
  Simulation& sim = *sim_p;
  Watchdog dog(sim);
  o.grains = sim.info().grains;
  o.dt = sim.info().dt;
  const double m0 = sim.gas() ? sim.gas()->gas_mass() : 1.0;
  const GrainStore& g = sim.grains().store();
  const double W = scene.cell.width, L = scene.cell.length;
  auto measure = [&] {
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (!std::isfinite(g.x[i]) || !std::isfinite(g.y[i]) || !std::isfinite(g.vx[i]) ||
          !std::isfinite(g.vy[i]))
        o.finite = false;
      if (!(g.x[i] >= 0 && g.x[i] <= W && g.y[i] >= 0 && g.y[i] <= L)) o.inside = false;
      // A radial cell's grains stay in its annulus.
      const double r = std::hypot(g.x[i] - 0.5 * W, g.y[i] - 0.5 * L);
      if (c.radial && !(r > scene.cell.hole_radius && r < scene.cell.radius)) o.inside = false;
    }
    if (const PressureField* gas = sim.gas()) {
      for (double p : gas->pressure().data)
        if (!std::isfinite(p)) o.finite = false;
      const double expect = m0 + gas->mass_in() - gas->mass_out();
      o.balance = std::max(o.balance, std::abs(gas->gas_mass() - expect) / m0);
    }
    o.max_overlap = std::max(o.max_overlap, sim.grains().max_overlap_rel());
    if (o.watchdog.empty()) o.watchdog = dog.inspect(sim).problem;
  };
  const auto t0 = std::chrono::steady_clock::now();
  // Measured after every step, and stopped at the first problem the watchdog sees: a broken
  // state must not reach the next step's deposit (which indexes the grid by grain position).
  for (long s = 1; s <= steps && o.finite && o.inside && o.watchdog.empty(); ++s) {
    sim.step();
    measure();
  }
  o.steps = sim.steps();
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

inline std::string describe(const Case& c) {
  char b[200];
  std::snprintf(b, sizeof b, "P_I=%.3g mu=%.3g rho_s0=%.3g k=%.3g d=%.3g %s%s", c.p_i, c.mu,
                c.rho_s0, c.k, c.d, c.solver.c_str(), c.radial ? " radial" : "");
  return b;
}

inline std::string describe(const Outcome& o) {
  char b[400];
  if (o.refused) return "refused: " + o.refusal;
  std::snprintf(b, sizeof b,
                "ran %ld steps, %zu grains, dt %.3g s, finite %d, inside %d, max overlap %.3g%% d, "
                "balance %.2e, %.2f s%s%s",
                o.steps, o.grains, o.dt, o.finite, o.inside, 100 * o.max_overlap, o.balance,
                o.wall_s, o.watchdog.empty() ? "" : ", watchdog: ", o.watchdog.c_str());
  return b;
}

}  // namespace af::extremes
