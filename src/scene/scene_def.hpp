#pragma once
// scene/ may include core/ only. It defines what a scene is, parses and validates it; it knows
// nothing of how the physics is computed.
#include <cstdint>
#include <string>

namespace af {

// Every field is a scene key `section.name`, SI units. A default marked (choice) is ours, not
// the paper's (docs/model.md marks the same ones). The parser only overrides these values.
struct CellDef {
  double width = 0.02;   // m, W, across the cell (x). Paper: ~0.07 (choice: 0.02 for a 2 min run)
  double length = 0.02;  // m, L, inlet (y = 0) to outlet (y = L). Paper: ~0.07 (choice)
  double gap = 1.0e-3;   // m, h, plate separation (paper)
};

struct GrainsDef {
  std::string mode = "moving";   // moving | frozen (frozen grains never move: gas-only scenes)
  double diameter = 140e-6;      // m, mean diameter (paper)
  double polydispersity = 0.10;  // relative half-width of the uniform diameter distribution (paper)
  double density = 2500.0;       // kg/m^3, rho_m, glass (choice)
  double rho_s0 = 0.42;          // initial 3D solid fraction = 2/3 x area fraction (paper)
  double stiffness = 0.0;        // N/m, k; 0 = auto: 300 h max(P_I, 1e5 Pa) (choice)
  double restitution = 0.5;      // normal restitution e, sets the dashpot eta (choice)
  // linear | hertz: the normal contact law. linear: k delta and the dashpot of e (the model's);
  // hertz: Hertz's delta^(3/2) force with Tsuji's dashpot of e, matched to k at 2% of d (opt-in)
  std::string contact_law = "linear";
  double steps_per_contact = 20.0;  // n in dt = t_c / n (choice)
  double skin = 0.2;                // Verlet skin as a fraction of the mean diameter (choice)
  double packing_tolerance = 2e-3;  // worst overlap of the initial packing / mean diameter (choice)
  double initial_speed = 0.0;  // m/s, amplitude of random initial velocities (tests; default rest)
  bool sleeping = true;  // reuse the contact force of grains at rest among grains at rest (exact)
  // Grains to start from instead of the generated packing (`run --from FILE`): a path; empty =
  // generate. The run fills in from_kind (auto = by content) and from_hash (the file's FNV-1a
  // 64, hex), so that scene.toml and the checkpoint's scene hash say which file it was.
  std::string from;
  std::string from_kind = "auto";  // auto | lammps-data | csv | grain-dump | checkpoint
  std::string from_hash;           // empty: not checked; else the file must have this hash
};

struct PlatesDef {
  bool friction = true;  // Janssen + Coulomb plate friction on grains
  double gamma = 0.5;    // Coulomb coefficient with the plates (choice; paper gives gamma*lambda)
  double gamma_lambda = 4.0;  // gamma * lambda, Janssen (paper)
  double gravity = 9.81;      // m/s^2, into the bottom plate
  std::string stress =
      "column";  // column: P_par = sum|F_I|/(2 pi a h); sphere: /(4 pi a^2) (choice)
};

struct GasDef {
  std::string mode = "full";  // off | linear (D0 = kappa P0 / (phi mu)) | full (paper's Eq. 1)
  double p0 = 1.0e5;          // Pa, atmospheric pressure, initial and outlet (paper)
  double injection_pressure = 2.0e5;  // Pa, P_I above P0 at the inlet (paper runs 0.5..3.0e5)
  double ramp_time = 1.0e-4;          // s, linear ramp of the inlet overpressure (choice)
  double viscosity = 18.0e-3;         // Pa s, mu (paper; air is 1.8e-5)
  double dx = 0.0;                    // m, grid spacing; 0 = auto: the kernel width (choice)
  // m, half-width W of the kernel that averages grains into rho_s and u and carries the fluid
  // force back; 0 = auto: 3 mean diameters (choice). A physical averaging length, apart from
  // the mesh: dx may go below it, and the fields converge as dx does.
  double kernel_width = 0.0;
  double kappa_cap = 0.0;    // m^2, permeability cap; 0 = auto: open gap h^2/12 (choice)
  double rho_s_floor = 0.1;  // rho_s clamp in the denominator of F_f = -V grad P / rho_s (choice)
  std::string solver = "explicit";  // explicit (forward Euler, sub-stepped) | implicit (theta)
  double theta = 1.0;               // implicit theta (1 = backward Euler, 0.5 = Crank-Nicolson)
  double tolerance = 1e-10;         // implicit solver relative residual tolerance
  double safety = 0.8;              // explicit sub-step / its limit dx^2 phi / (4 D) (choice)
  int update_interval = 1;          // grain steps per gas update (n_gas)
  bool inlet_open = true;           // false seals the inlet (closed box)
  bool outlet_open = true;          // false seals the outlet (closed box)
};

struct RunDef {
  double end_time = 0.003;          // s, simulated time (choice: the default scene stops by then)
  double output_interval = 1.5e-4;  // s, simulated time between outputs (metrics row, frames)
  // s, simulated time between metrics rows when they should be denser than the outputs (rows at
  // its multiples and at every output); 0 = a row at each output only
  double metrics_interval = 0.0;
  std::uint64_t seed = 1;            // packing and initial-velocity seed
  bool dump_fields = false;          // write fields/*.npy at each output time
  bool dump_grains = false;          // write grains/grains_NNNNN.afg (every grain) at each output
  double checkpoint_interval = 0.0;  // s, simulated time between checkpoints; 0 = none
  double checkpoint_wall_minutes = 10.0;  // min, wall-clock time between checkpoints; 0 = none
  // s, end the run once the finger tip Y_t has not grown by more than a mean grain diameter for
  // this long (checked at outputs); run.end_time stays the ceiling; 0 = off
  double stop_after_tip_stall = 0.0;
  // 1, with run.stop_after_tip_stall = W: also end the run at the output where Y_t grew over
  // the last W by less than this fraction of the most it grew over any W before (the tips only
  // creep); 0 = off (choice: ours, not the paper's)
  double tip_stall_fraction = 0.0;
};

struct RenderSceneDef {
  bool enabled = true;                    // write density and pressure frames at every output
  int long_side_px = 1024;                // px on the frame's long side
  std::string density_source = "grains";  // grains | grid
  bool movie = true;                      // encode movies with ffmpeg at the end of `run`
  double movie_fps = 20.0;                // frames per second of the movies
};

struct SceneDef {
  CellDef cell;
  GrainsDef grains;
  PlatesDef plates;
  GasDef gas;
  RunDef run;
  RenderSceneDef render;
};

// The built-in default scene: the paper's aerofracture at P_I = 2e5 Pa, scaled down to a
// 2 cm x 2 cm cell (about 16,000 grains) so it runs in minutes on 2 cores.
inline SceneDef default_scene_def() {
  return SceneDef{};
}

// Derived numbers every component agrees on.
double mean_radius(const GrainsDef& g);
double effective_stiffness(const SceneDef& s);  // k, resolving the auto default
double kernel_width(const SceneDef& s);         // W, resolving the auto default
double grid_spacing(const SceneDef& s);         // gas dx, resolving the auto default (= W)
double kappa_cap(const SceneDef& s);            // m^2, resolving the auto default
constexpr double kRhoSMax = 0.60;               // hexagonal packing 0.907 x 2/3
constexpr double kRhoSPackMax = 0.55;           // densest initial random packing we build

}  // namespace af
