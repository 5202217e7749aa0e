#pragma once
// scene/ may include core/ only. It defines what a scene is, parses and validates it; it knows
// nothing of how the physics is computed.
#include <cstdint>
#include <string>

namespace af {

// Every field is a scene key `section.name` with its default, in SI units. What each key means,
// its bounds and its choices are written once, in the key table (scene_keys.cpp), which the
// parser, the resolved scene.toml, `aerofrac keys` and docs/guide/keys.md all read; here, only
// each default's unit, and (choice) where the default is ours, not the paper's (docs/model.md
// marks the same ones). The parser only overrides these values; resolve_scene (setup/) turns
// them into what the physics runs with.
struct CellDef {
  double width = 0.02;   // m (choice: 2 cm for a 2 min run; the paper's cell is ~7 cm)
  double length = 0.02;  // m (choice)
  double gap = 1.0e-3;   // m
  std::string shape = "channel";
  double radius = 0.01;         // m (choice)
  double hole_radius = 1.0e-3;  // m (choice)
  std::string rim = "open";
  std::string curved_boundary = "staircase";
};

struct GrainsDef {
  std::string mode = "moving";
  double diameter = 140e-6;  // m
  double polydispersity = 0.10;
  double density = 2500.0;  // kg/m^3 (choice: glass)
  double rho_s0 = 0.42;
  double stiffness = 0.0;    // N/m, 0 = auto (choice)
  double restitution = 0.5;  // (choice)
  std::string contact_law = "linear";
  double steps_per_contact = 20.0;  // (choice)
  double skin = 0.2;                // (choice)
  double packing_tolerance = 2e-3;  // (choice)
  double initial_speed = 0.0;       // m/s
  bool sleeping = true;
  // grains.from: a path, empty = generate. The run fills in from_kind (auto = by content) and
  // from_hash, so that scene.toml and the checkpoint's scene hash say which file it was.
  std::string from;
  std::string from_kind = "auto";
  std::string from_hash;
};

struct PlatesDef {
  bool friction = true;
  double gamma = 0.5;  // (choice: the paper gives gamma lambda only)
  double gamma_lambda = 4.0;
  double gravity = 9.81;          // m/s^2
  std::string stress = "column";  // (choice)
};

struct GasDef {
  std::string mode = "full";
  double p0 = 1.0e5;                  // Pa
  double injection_pressure = 2.0e5;  // Pa
  double ramp_time = 1.0e-4;          // s (choice)
  double viscosity = 18.0e-3;         // Pa s (the paper's; air is 1.8e-5)
  double dx = 0.0;                    // m, 0 = auto (choice)
  double kernel_width = 0.0;          // m, 0 = auto (choice)
  double kappa_cap = 0.0;             // m^2, 0 = auto (choice)
  double rho_s_floor = 0.1;           // (choice)
  std::string solver = "explicit";
  double theta = 1.0;
  double tolerance = 1e-10;
  double safety = 0.8;  // (choice)
  int update_interval = 1;
  bool inlet_open = true;
  bool outlet_open = true;
};

// How the physics is computed where several ways give the same physics but not the same bits.
struct NumericsDef {
  // "reference": the exact arithmetic of every golden result (bitwise reproducible forever);
  // "fast": the validated faster path (docs/guide: numerics; bench/RESULTS.md: its seed study).
  std::string path = "reference";
};

struct RunDef {
  double end_time = 0.003;          // s (choice)
  double output_interval = 1.5e-4;  // s
  double metrics_interval = 0.0;    // s, 0 = at outputs only
  std::uint64_t seed = 1;
  bool dump_fields = false;
  bool dump_grains = false;
  bool figures = false;                   // the run's own figures into RUN/figures at the end
  double checkpoint_interval = 0.0;       // s, 0 = none
  double checkpoint_wall_minutes = 10.0;  // min
  double stop_after_tip_stall = 0.0;      // s, 0 = off
  double tip_stall_fraction = 0.0;        // 0 = off (choice)
};

struct RenderSceneDef {
  bool enabled = true;
  int long_side_px = 1024;  // px
  std::string density_source = "grains";
  bool movie = true;
  double movie_fps = 20.0;  // 1/s
};

struct SceneDef {
  CellDef cell;
  GrainsDef grains;
  PlatesDef plates;
  GasDef gas;
  NumericsDef numerics;
  RunDef run;
  RenderSceneDef render;
};

// The built-in default scene: the paper's aerofracture at P_I = 2e5 Pa, scaled down to a
// 2 cm x 2 cm cell (about 16,000 grains) so it runs in minutes on 2 cores.
inline SceneDef default_scene_def() {
  return SceneDef{};
}

// The automatic rules of the keys whose 0 means auto, written once: the parser validates with
// them (a kernel narrower than a grain, a grid coarser than the kernel) and resolve_scene
// resolves with them. Nothing else calls them: the rest of the program reads the SceneSetup.
double effective_stiffness(const SceneDef& s);  // N/m, k: 300 h max(P_I, 1e5 Pa)
double kernel_width(const SceneDef& s);         // m, W: 3 mean diameters
double grid_spacing(const SceneDef& s);         // m, gas dx: W
double kappa_cap(const SceneDef& s);            // m^2: h^2 / 12
constexpr double kRhoSMax = 0.60;               // hexagonal packing 0.907 x 2/3
constexpr double kRhoSPackMax = 0.55;           // densest initial random packing we build

}  // namespace af
