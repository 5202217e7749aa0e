#include "scene/scene_keys.hpp"

#include <algorithm>
#include <cmath>

namespace af {

double effective_stiffness(const SceneDef& s) {
  if (s.grains.stiffness > 0.0) return s.grains.stiffness;
  // (choice) k follows the injection pressure so that overlaps stay near 2% of d (docs/model.md
  // section 2).
  return 300.0 * s.cell.gap * std::max(s.gas.injection_pressure, 1.0e5);
}

double kernel_width(const SceneDef& s) {
  return s.gas.kernel_width > 0.0 ? s.gas.kernel_width : 3.0 * s.grains.diameter;
}

double grid_spacing(const SceneDef& s) {
  return s.gas.dx > 0.0 ? s.gas.dx : kernel_width(s);
}

double kappa_cap(const SceneDef& s) {
  return s.gas.kappa_cap > 0.0 ? s.gas.kappa_cap : s.cell.gap * s.cell.gap / 12.0;
}

// One table, a key a line (over 80 lines): the one documentation of every key, in the order
// `aerofrac keys` and the resolved scene.toml list them.
std::vector<SceneKey> scene_keys(SceneDef& d) {
  auto num = [](std::string name, double* p, double lo, double hi, std::string unit,
                std::string doc, bool lo_excl = false) {
    return SceneKey{std::move(name), p, lo, hi, lo_excl, {}, std::move(unit), std::move(doc)};
  };
  auto in = [](std::string name, int* p, double lo, double hi, std::string unit, std::string doc) {
    return SceneKey{std::move(name), p, lo, hi, false, {}, std::move(unit), std::move(doc)};
  };
  auto flag = [](std::string name, bool* p, std::string doc) {
    return SceneKey{std::move(name), p, 0, 0, false, {}, "", std::move(doc)};
  };
  auto pick = [](std::string name, std::string* p, std::vector<std::string> c, std::string doc) {
    return SceneKey{std::move(name), p, 0, 0, false, std::move(c), "", std::move(doc)};
  };
  return {
      num("cell.width", &d.cell.width, 0, 10, "m", "W, width across the cell (x)", true),
      num("cell.length", &d.cell.length, 0, 10, "m", "L, inlet (y = 0) to outlet (y = L)", true),
      num("cell.gap", &d.cell.gap, 0, 0.1, "m", "h, gap between the plates", true),
      pick("cell.shape", &d.cell.shape, {"channel", "radial"},
           "channel: the paper's cell, inlet along y = 0, outlet net at y = L; radial: a disk "
           "of cell.radius with the gas injected through a hole of cell.hole_radius at its "
           "centre (cell.width and cell.length are then its box, 2 cell.radius)"),
      num("cell.radius", &d.cell.radius, 0, 5, "m", "R, the radial cell's rim radius", true),
      num("cell.hole_radius", &d.cell.hole_radius, 0, 5, "m",
          "r_h, the radial cell's injection hole radius (its net keeps the grains out)", true),
      pick("cell.rim", &d.cell.rim, {"open", "closed"},
           "the radial cell's rim: an open net (grains held, gas out at P0) or a closed wall"),
      pick("cell.curved_boundary", &d.cell.curved_boundary, {"staircase", "distance"},
           "the gas at the radial cell's hole and open rim: staircase (the boundary value half a "
           "cell beyond the last cell, first order) or distance (at the circle's own distance "
           "along the face, at least a quarter cell; docs/model.md section 9)"),

      pick("grains.mode", &d.grains.mode, {"moving", "frozen"}, "frozen grains never move"),
      num("grains.diameter", &d.grains.diameter, 0, 0.01, "m", "mean grain diameter", true),
      num("grains.polydispersity", &d.grains.polydispersity, 0, 0.5, "",
          "half-width of the uniform diameter distribution, relative"),
      num("grains.density", &d.grains.density, 0, 1e5, "kg/m^3", "rho_m, grain material", true),
      num("grains.rho_s0", &d.grains.rho_s0, 0, kRhoSPackMax, "",
          "initial 3D solid fraction (2/3 of the area fraction); the random packing reaches 0.55 "
          "(area fraction 0.825), below rho_s_max = 0.60",
          true),
      num("grains.stiffness", &d.grains.stiffness, 0, 1e9, "N/m",
          "contact stiffness k; 0 = 300 h max(P_I, 1e5 Pa)"),
      num("grains.restitution", &d.grains.restitution, 0, 1, "", "normal restitution e", true),
      pick("grains.contact_law", &d.grains.contact_law, {"linear", "hertz"},
           "linear: spring k delta and the dashpot of e; hertz: Hertz's force (delta^(3/2)) "
           "with Tsuji's dashpot of e, matched to k at an overlap of 2% of the mean diameter"),
      num("grains.steps_per_contact", &d.grains.steps_per_contact, 5, 1e6, "",
          "n in dt = t_c / n (t_c of the lightest pair)"),
      num("grains.skin", &d.grains.skin, 0, 2, "", "Verlet skin / mean diameter", true),
      num("grains.packing_tolerance", &d.grains.packing_tolerance, 0, 0.1, "",
          "worst initial overlap / mean diameter", true),
      flag("grains.sleeping", &d.grains.sleeping,
           "skip the contact loop of grains at rest among grains at rest (exact: same results)"),
      num("grains.initial_speed", &d.grains.initial_speed, 0, 100, "m/s",
          "amplitude of random initial velocities"),
      pick("grains.from", &d.grains.from, {},
           "start from the grains of this file instead of the generated packing (`run --from`): "
           "a LAMMPS data file, a CSV of x, y, radius, a grain dump (.afg), a checkpoint.bin or "
           "run folder; empty = generate"),
      pick("grains.from_kind", &d.grains.from_kind,
           {"auto", "lammps-data", "csv", "grain-dump", "checkpoint"},
           "the kind of grains.from; auto = by its content (the run writes the kind it read)"),
      pick("grains.from_hash", &d.grains.from_hash, {},
           "FNV-1a 64 of grains.from (16 hex digits); empty = the run writes the file's; given, "
           "a file with another hash is refused"),

      flag("plates.friction", &d.plates.friction, "Janssen + Coulomb plate friction"),
      num("plates.gamma", &d.plates.gamma, 0, 10, "", "Coulomb coefficient with the plates"),
      num("plates.gamma_lambda", &d.plates.gamma_lambda, 0, 100, "", "gamma x lambda (Janssen)"),
      num("plates.gravity", &d.plates.gravity, 0, 1000, "m/s^2", "gravity into the bottom plate"),
      pick("plates.stress", &d.plates.stress, {"column", "sphere"},
           "P_par normalisation: column sum|F_I|/(2 pi a h), sphere sum|F_I|/(4 pi a^2)"),

      pick("gas.mode", &d.gas.mode, {"off", "linear", "full"},
           "off: no gas; linear: D0 = kappa P0/(phi mu); full: the paper's Eq. 1"),
      num("gas.p0", &d.gas.p0, 0, 1e9, "Pa", "P0, initial and outlet pressure", true),
      num("gas.injection_pressure", &d.gas.injection_pressure, 0, 1e9, "Pa",
          "P_I, inlet overpressure above P0"),
      num("gas.ramp_time", &d.gas.ramp_time, 0, 1e3, "s", "linear ramp of the inlet overpressure"),
      num("gas.viscosity", &d.gas.viscosity, 0, 1e3, "Pa s", "mu", true),
      num("gas.dx", &d.gas.dx, 0, 1, "m",
          "grid spacing; 0 = gas.kernel_width (at most that; W/2, W/3 refine the mesh alone)"),
      num("gas.kernel_width", &d.gas.kernel_width, 0, 1, "m",
          "half-width W of the grain-grid averaging kernel (rho_s, u, fluid force); "
          "0 = 3 mean diameters"),
      num("gas.kappa_cap", &d.gas.kappa_cap, 0, 1, "m^2", "permeability cap; 0 = h^2/12"),
      num("gas.rho_s_floor", &d.gas.rho_s_floor, 0, 1, "", "rho_s clamp in F_f = -V grad P / rho_s",
          true),
      pick("gas.solver", &d.gas.solver, {"explicit", "implicit"}, "pressure time stepping"),
      num("gas.theta", &d.gas.theta, 0.5, 1, "", "implicit theta (1 backward Euler, 0.5 CN)"),
      // At most 1e-6: a looser solve loses gas (by 0.1 ms on the 3 mm test scene: 0.4% at 1e-4,
      // 13% at 1e-3, 56% at 1e-2; 6e-7 at 1e-6). A doc text is part of the checkpoints' scene
      // hash: never edit one.
      num("gas.tolerance", &d.gas.tolerance, 0, 1e-6, "", "implicit relative residual", true),
      num("gas.safety", &d.gas.safety, 0, 1, "", "explicit sub-step / stability limit", true),
      in("gas.update_interval", &d.gas.update_interval, 1, 1e6, "", "grain steps per gas update"),
      flag("gas.inlet_open", &d.gas.inlet_open, "false seals the inlet"),
      flag("gas.outlet_open", &d.gas.outlet_open, "false seals the outlet"),

      pick("numerics.path", &d.numerics.path, {"reference", "fast"},
           "reference: the exact arithmetic of every golden result; fast: each contact pair "
           "added to both grains (the same physics in another order, other bits; its seed study: "
           "docs/numerics.md)"),

      num("run.end_time", &d.run.end_time, 0, 1e3, "s", "simulated time", true),
      num("run.output_interval", &d.run.output_interval, 0, 1e3, "s",
          "simulated time between outputs", true),
      num("run.metrics_interval", &d.run.metrics_interval, 0, 1e3, "s",
          "simulated time between metrics rows, when they should be denser than the outputs "
          "(rows at its multiples and at every output; frames, fields and grain dumps stay at "
          "the outputs); 0 = a row at each output only"),
      SceneKey{"run.seed", &d.run.seed, 0, 0, false, {}, "", "random seed (packing, velocities)"},
      flag("run.dump_fields", &d.run.dump_fields, "write fields/*.npy at every output"),
      flag("run.dump_grains", &d.run.dump_grains,
           "write grains/grains_NNNNN.afg at every output: every grain's position, radius, "
           "velocity, forces, contacts and P_par (`aerofrac export` turns them into VTK or LAMMPS "
           "files)"),
      flag("run.figures", &d.run.figures,
           "at the end, draw the run's own figures into figures/ as `aerofrac figures RUN` does "
           "(for a radial run R_t(t), the fingers against the radius and the dimensions; needs "
           "gnuplot to draw, else the CSVs and scripts)"),
      num("run.checkpoint_interval", &d.run.checkpoint_interval, 0, 1e3, "s",
          "simulated time between checkpoints (RUN/checkpoint.bin); 0 = none (one is still "
          "written every run.checkpoint_wall_minutes, on SIGINT/SIGTERM and at the end)"),
      num("run.checkpoint_wall_minutes", &d.run.checkpoint_wall_minutes, 0, 1e6, "min",
          "wall-clock minutes between checkpoints; 0 = none"),
      num("run.stop_after_tip_stall", &d.run.stop_after_tip_stall, 0, 1e3, "s",
          "end the run once Y_t has not grown by more than a mean grain diameter for this long "
          "(checked at outputs; run.end_time stays the ceiling); 0 = off"),
      num("run.tip_stall_fraction", &d.run.tip_stall_fraction, 0, 1, "",
          "with run.stop_after_tip_stall = W: also end the run at the output where Y_t grew over "
          "the last W by less than this fraction of the most it grew over any W before (the "
          "tips only creep on); 0 = off"),

      flag("render.enabled", &d.render.enabled, "write density and pressure frames"),
      in("render.long_side_px", &d.render.long_side_px, 256, 8192, "px", "frame long side"),
      pick("render.density_source", &d.render.density_source, {"grains", "grid"},
           "density frames from the grains or the grid's rho_s"),
      flag("render.movie", &d.render.movie, "encode movies with ffmpeg at the end of run"),
      num("render.movie_fps", &d.render.movie_fps, 0, 240, "1/s", "movie frame rate", true),
  };
}

std::map<std::string, std::string> scene_key_units() {
  SceneDef def;
  std::map<std::string, std::string> units;
  for (const SceneKey& k : scene_keys(def)) units[k.name] = k.unit;
  return units;
}

}  // namespace af
