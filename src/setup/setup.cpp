#include "setup/setup.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace af {
namespace {

template <class E>
E pick(const std::string& text, std::initializer_list<std::pair<const char*, E>> choices,
       const char* key) {
  for (const auto& [name, value] : choices)
    if (text == name) return value;
  throw std::invalid_argument(std::string("resolve_scene: ") + key + " = \"" + text +
                              "\" is none of its choices (the parser should have refused it)");
}

// Grains: the law from k and e, the plate friction's constants, the packing to generate, and
// the estimates made before any packing exists.
// The geometry of the cell keys: the channel of cell.width x cell.length with its ends, or the
// radial cell (its box 2 cell.radius, derived by the parser).
Domain domain_of(const SceneDef& def) {
  const DomainShape shape = pick<DomainShape>(
      def.cell.shape, {{"channel", DomainShape::channel}, {"radial", DomainShape::radial}},
      "cell.shape");
  if (shape == DomainShape::channel)
    return channel_domain(def.cell.width, def.cell.length, def.gas.inlet_open, def.gas.outlet_open);
  const bool open = pick<bool>(def.cell.rim, {{"open", true}, {"closed", false}}, "cell.rim");
  Domain d = radial_domain(def.cell.radius, def.cell.hole_radius, open);
  d.boundary_at_distance = pick<bool>(
      def.cell.curved_boundary, {{"staircase", false}, {"distance", true}}, "cell.curved_boundary");
  return d;
}

GrainSetup resolve_grains(const SceneDef& def, const Domain& dom) {
  const GrainsDef& g = def.grains;
  const double h = def.cell.gap;
  GrainSetup gs;
  gs.mode = pick<GrainMode>(g.mode, {{"moving", GrainMode::moving}, {"frozen", GrainMode::frozen}},
                            "grains.mode");
  gs.stiffness = effective_stiffness(def);
  gs.law = make_contact_law(g.contact_law, gs.stiffness, g.restitution, g.diameter);
  gs.zeta = SpringDashpot::zeta_from_restitution(g.restitution);
  gs.skin = g.skin * g.diameter;
  gs.friction = def.plates.friction;
  gs.stress = pick<PlateStress>(def.plates.stress,
                                {{"column", PlateStress::column}, {"sphere", PlateStress::sphere}},
                                "plates.stress");
  gs.plate = PlateFriction::make(gs.stress == PlateStress::column, def.plates.gamma,
                                 def.plates.gamma_lambda, g.density, def.plates.gravity, h);
  gs.steps_per_contact = g.steps_per_contact;
  gs.sums = pick<ContactSums>(
      def.numerics.path,
      {{"reference", ContactSums::list_order}, {"fast", ContactSums::pair_scatter}},
      "numerics.path");
  PackingDef& pd = gs.packing;
  pd.width = def.cell.width;
  pd.length = def.cell.length;
  pd.diameter = g.diameter;
  pd.polydispersity = g.polydispersity;
  pd.area_fraction = 1.5 * g.rho_s0;
  pd.tolerance = g.packing_tolerance;
  pd.seed = def.run.seed;
  const double d = g.diameter, p = g.polydispersity;
  const double disk = M_PI / 4.0 * d * d * (1.0 + p * p / 3.0);
  if (dom.shape == DomainShape::radial) {
    pd.walls = dom.walls;
    pd.area = dom.area();
    gs.expected_count = 1.5 * g.rho_s0 * pd.area / disk;
  } else {
    gs.expected_count = 1.5 * g.rho_s0 * def.cell.width * def.cell.length / disk;
  }
  const double a_min = 0.5 * d * (1.0 - p);
  const double m_min = g.density * 2.0 / 3.0 * M_PI * a_min * a_min * h;
  gs.dt_bound = gs.time_step(m_min, a_min);
  return gs;
}

// Gas: its mode and solver, the boundary and the solver's parameters.
GasSetup resolve_gas(const SceneDef& def) {
  GasSetup ga;
  ga.mode = pick<GasMode>(
      def.gas.mode, {{"off", GasMode::off}, {"linear", GasMode::linear}, {"full", GasMode::full}},
      "gas.mode");
  ga.solver = pick<GasSolverKind>(
      def.gas.solver,
      {{"explicit", GasSolverKind::explicit_euler}, {"implicit", GasSolverKind::implicit_theta}},
      "gas.solver");
  ga.params.viscosity = def.gas.viscosity;
  ga.params.kappa_cap = kappa_cap(def);
  ga.params.gap = def.cell.gap;
  ga.params.linear = ga.mode == GasMode::linear;
  ga.boundary.p0 = def.gas.p0;
  ga.boundary.p_injection = def.gas.injection_pressure;
  ga.boundary.ramp_time = def.gas.ramp_time;
  ga.boundary.inlet_open = def.gas.inlet_open;
  ga.boundary.outlet_open = def.gas.outlet_open;
  ga.kernel_width = kernel_width(def);
  ga.theta = def.gas.theta;
  ga.tolerance = def.gas.tolerance;
  ga.safety = def.gas.safety;
  ga.rho_s_floor = def.gas.rho_s_floor;
  ga.update_interval = def.gas.update_interval;
  return ga;
}

// The grid: square-ish cells of side gas.dx fitted to the cell (the analysis uses it with gas
// off too).
GridSetup resolve_grid(const SceneDef& def) {
  GridSetup gr;
  gr.spacing = grid_spacing(def);
  const double fx = std::max(2.0, std::round(def.cell.width / gr.spacing));
  const double fy = std::max(2.0, std::round(def.cell.length / gr.spacing));
  gr.cell_count = fx * fy;
  constexpr double kMaxSide = 1 << 30;  // far beyond any grid the preflight lets through
  gr.nx = static_cast<int>(std::min(fx, kMaxSide));
  gr.ny = static_cast<int>(std::min(fy, kMaxSide));
  gr.dx = def.cell.width / gr.nx;
  gr.dy = def.cell.length / gr.ny;
  return gr;
}

}  // namespace

SceneSetup resolve_scene(const SceneDef& def) {
  SceneSetup s;
  s.def = def;
  s.domain = domain_of(def);
  s.grains = resolve_grains(def, s.domain);
  s.gas = resolve_gas(def);
  s.grid = resolve_grid(def);
  s.density_source = pick<DensitySource>(
      def.render.density_source, {{"grains", DensitySource::grains}, {"grid", DensitySource::grid}},
      "render.density_source");
  return s;
}

}  // namespace af
