#pragma once
// setup/ may include core/, scene/, domain/, grains/ and gas/ (their parameter types only). It is
// the one place that turns what the user wrote (a SceneDef: strings, 0 = auto) into what the
// physics runs with: typed modes, the resolved lengths and stiffness, the contact law, the gas grid
// and the gas's parameters. The Simulation, the preflight, the run limits, the watchdog, the
// summary, the sweep's estimates and the tradeoff read a SceneSetup; none of them derives a
// physical parameter of its own.
#include <cstddef>

#include "domain/domain.hpp"
#include "gas/gas_grid.hpp"
#include "grains/contact_law.hpp"
#include "grains/contact_sums.hpp"
#include "grains/packing.hpp"
#include "grains/plate_friction.hpp"
#include "scene/scene_def.hpp"

namespace af {

// Every mode of the scene keys, typed: the strings are compared once, in resolve_scene.
enum class GrainMode { moving, frozen };                      // grains.mode
enum class PlateStress { column, sphere };                    // plates.stress
enum class GasMode { off, linear, full };                     // gas.mode
enum class GasSolverKind { explicit_euler, implicit_theta };  // gas.solver
enum class DensitySource { grains, grid };                    // render.density_source

// The gas grid: cells of dx x dy fitted to the cell (nx = round(W / gas.dx), at least 2). It
// exists with gas off too: the analysis and the density frames deposit rho_s on it.
struct GridSetup {
  int nx = 0, ny = 0;
  double dx = 0.0, dy = 0.0;  // m
  double spacing = 0.0;       // m, gas.dx resolved (auto: the kernel width), before the fit
  // nx ny in floating point: what the preflight weighs before a grid too large to allocate (or
  // to count in int) is refused; nx and ny are only meaningful when the preflight passed.
  double cell_count = 0.0;
};

struct GrainSetup {
  GrainMode mode = GrainMode::moving;
  double stiffness = 0.0;  // N/m, k (auto: 300 h max(P_I, 1e5 Pa))
  ContactLaw law;          // k and e as the law's own parameters
  // Damping ratio of e for the linear law (reported in summary.json; for the Hertz law, the
  // linear law's of the same e, as before the law was a choice).
  double zeta = 0.0;
  double skin = 0.0;  // m, Verlet skin (grains.skin x d)
  bool friction = true;
  PlateStress stress = PlateStress::column;  // how P_par is normalised (plate friction, exports)
  PlateFriction plate;
  PackingDef packing;  // the generated packing (area fraction 3/2 rho_s0)
  // Grains the packing makes: area fraction x cell area / the mean disk area (<d^2> of the
  // uniform diameter distribution). An estimate for memory and time; the packing counts.
  double expected_count = 0.0;
  // s, dt of the smallest grain the diameter distribution allows, d (1 - p) / 2: the estimate
  // the sweep plans with before any packing exists. The run's dt is time_step() of its grains.
  double dt_bound = 0.0;
  double steps_per_contact = 20.0;
  ContactSums sums = ContactSums::list_order;  // numerics.path

  bool moves() const { return mode == GrainMode::moving; }
  // The contact time of the lightest pair, two grains of mass m_min and radius r_min
  // (m_eff = m_min / 2, r_eff = r_min / 2), and the grain step t_c / n.
  double contact_time(double m_min, double r_min) const {
    return law_contact_time(law, 0.5 * m_min, 0.5 * r_min);
  }
  double time_step(double m_min, double r_min) const {
    return contact_time(m_min, r_min) / steps_per_contact;
  }
};

struct GasSetup {
  GasMode mode = GasMode::full;
  GasSolverKind solver = GasSolverKind::explicit_euler;
  // grain_a (<r^3>/<r^2>) is the grains' own and is filled in by the Simulation from them.
  GasParams params;
  GasBoundary boundary;
  double kernel_width = 0.0;  // m, W (auto: 3 mean diameters)
  double theta = 1.0, tolerance = 1e-10, safety = 0.8;
  double rho_s_floor = 0.1;
  int update_interval = 1;

  bool on() const { return mode != GasMode::off; }
  bool implicit() const { return solver == GasSolverKind::implicit_theta; }
};

struct SceneSetup {
  SceneDef def;  // what the user wrote, for scene.toml, the scene hash and the run's own keys
  // The geometry (domain/domain.hpp): the grains' walls from it, the gas grid's face table
  // (face_table) over its bounding box: the channel of cell.width x cell.length, or the radial
  // cell (cell.shape).
  Domain domain;
  GrainSetup grains;
  GasSetup gas;
  GridSetup grid;
  DensitySource density_source = DensitySource::grains;
};

// The setup of a valid scene (load_scene validated it). Pure: reads no file.
SceneSetup resolve_scene(const SceneDef& def);

// The volume of a grain of radius a: a disk stands for a column of grains spanning the gap h,
// V = (2/3) pi a^2 h (docs/model.md section 2). Masses are rho_m V.
inline double grain_volume(double a, double h) {
  return 2.0 / 3.0 * M_PI * a * a * h;
}

}  // namespace af
