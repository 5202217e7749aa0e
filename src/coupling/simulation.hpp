#pragma once
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "coupling/deposit.hpp"
#include "gas/gas_grid.hpp"
#include "gas/pressure_solver.hpp"
#include "grains/grain_system.hpp"
#include "grains/packing.hpp"
#include "scene/scene_def.hpp"
#include "setup/setup.hpp"

namespace af {

// Numbers derived from the scene when the simulation is built, reported in summary.json.
struct SimulationInfo {
  std::size_t grains = 0;
  double stiffness = 0.0;     // N/m
  double zeta = 0.0;          // damping ratio from the restitution
  double contact_time = 0.0;  // s, lightest pair
  double dt = 0.0;            // s, grain step
  PackingReport packing;
  double rho_s_mean = 0.0;                  // deposited on the gas-scale grid, the domain's cells
  double rho_s_fluctuation = 0.0;           // std / mean over the domain's cells (dx = 3 d)
  double rho_s_fluctuation_interior = 0.0;  // same, cells not beside a boundary face
  int nx = 0, ny = 0;                       // gas grid
  double dx = 0.0, dy = 0.0;                // m
  double grain_a = 0.0;                     // m, <r^3>/<r^2>
  double kernel_width = 0.0;                // m, half-width W of the coupling's averaging
};

// Wall-clock seconds spent in each part of the coupled step since the start.
struct StepTimers {
  double neighbors = 0, contacts = 0, deposit = 0, gas = 0, interpolation = 0, integration = 0;
};

// Grains to start from instead of the generated packing (`run --from`): positions, radii and
// velocities in `grains` (masses follow from grains.density and the gap, as for a packing), and
// the report of that packing.
struct StartGrains {
  GrainStore grains;
  PackingReport report;
};

// The coupled grain-gas step of docs/model.md section 5. Only the physics the scene asks for is
// built: with gas off there is no grid, with grains frozen there is no grain step.
class Simulation {
 public:
  // `perturb` (m, default 0) moves every grain of the packing by up to that much in x and y
  // before anything else: `aerofrac tradeoff` measures the chaos floor with a rounding-size one.
  // `start` (default none) replaces the generated packing; grains.initial_speed applies to a
  // generated packing only.
  explicit Simulation(SceneSetup setup, double perturb = 0.0, const StartGrains* start = nullptr);
  // The same from the scene as written (resolve_scene of it): tests and tools.
  explicit Simulation(const SceneDef& scene, double perturb = 0.0,
                      const StartGrains* start = nullptr);

  // One grain step (or, with grains frozen, one gas step of the same dt).
  void step();
  // The gas is advanced in windows of gas.update_interval grain steps, each at its first step;
  // no window may reach past `step` (the run loop's next output), so that at an output the gas
  // is at the grains' time, never ahead of it. Default: no limit.
  void set_gas_sync_step(long step) { gas_sync_ = step; }

  double time() const { return t_; }
  long steps() const { return steps_; }
  double dt() const { return info_.dt; }
  const SceneDef& scene() const { return setup_.def; }
  const SceneSetup& setup() const { return setup_; }
  const SimulationInfo& info() const { return info_; }
  const StepTimers& timers() const { return timers_; }
  bool grains_move() const { return grains_move_; }
  bool has_gas() const { return gas_ != nullptr; }

  GrainSystem& grains() { return grains_; }
  const GrainSystem& grains() const { return grains_; }
  const PressureField* gas() const { return gas_.get(); }
  PressureField* gas() { return gas_.get(); }
  const MediumFields& medium() const { return medium_; }
  const std::vector<double>& fluid_fx() const { return ffx_; }
  const std::vector<double>& fluid_fy() const { return ffy_; }
  const std::vector<double>& solid_volume() const { return volume_; }
  const Field2D& grad_px() const { return gx_; }
  const Field2D& grad_py() const { return gy_; }
  // Fluid forces of the current state (tests: computed on demand, also with grains frozen).
  void compute_fluid_forces() {
    ffx_.resize(grains_.store().size());
    ffy_.resize(grains_.store().size());
    if (gas_) gas_->gradient(gx_, gy_, t_), update_acceleration(), fluid_forces(false);
  }

  // Gas statistics since the last call (for one metrics row).
  struct GasCounters {
    long updates = 0, substeps = 0, iterations = 0;
    double max_residual = 0.0;
  };
  GasCounters take_gas_counters();
  // Gas solver (sub-)steps since this object was built: not state, a diagnostic for the
  // watchdog's mass-balance bound (each implicit solve leaves its tolerance's residual).
  long gas_solves() const { return gas_solves_; }
  // Gas updates that ran beside the contact loop (step()), since construction.
  long gas_beside_updates() const { return gas_beside_updates_; }

  std::uint64_t state_hash() const { return grains_.state_hash(); }
  std::uint64_t gas_hash() const;
  // (P - P0) / P_I on the grid, for frames.
  Field2D pressure_norm() const;
  // Re-deposits rho_s and u from the current grains (after restoring a state).
  void refresh_medium();
  void set_time(double t, long steps) { t_ = t, steps_ = steps; }

  // Checkpoints: everything the rest of the run depends on, so that restore() of a snapshot
  // taken after step k, on a Simulation built from the same scene, continues bit for bit as the
  // uninterrupted run would: the grain store in its current (cell-sorted) order with x_ref/y_ref
  // (the neighbour list is rebuilt from them, identically), the solid volumes and fluid forces,
  // the medium fields, grad P and grad P / rho_s (kept between gas updates), the gas content
  // (P, and phi of the last medium: q = phi P), kappa, the boundary mass counters, the gas
  // statistics not yet taken, the step timers, the time and the step counter.
  struct State {
    GrainStore grains;
    long rebuilds = 0;
    std::vector<double> volume, ffx, ffy, ax, ay;
    Field2D gx, gy;
    MediumFields medium;
    bool has_gas = false;
    Field2D p, phi, kappa;
    double mass_in = 0.0, mass_out = 0.0;
    GasCounters counters;
    StepTimers timers;
    double t = 0.0;
    long steps = 0;
    long gas_until = 0;  // the step the current gas window ends at
  };
  State snapshot() const;
  // What the run's start was: its packing report and the rho_s statistics of its first deposit
  // (summary.json). A checkpoint keeps it, so that a resume, which builds the simulation from
  // the checkpoint's grains and no packing, reports the start and not the restored state.
  struct StartInfo {
    PackingReport packing;
    double rho_s_mean = 0.0, rho_s_fluctuation = 0.0, rho_s_fluctuation_interior = 0.0;
  };
  StartInfo start_info() const {
    return {info_.packing, info_.rho_s_mean, info_.rho_s_fluctuation,
            info_.rho_s_fluctuation_interior};
  }
  void set_start_info(const StartInfo& s) {
    info_.packing = s.packing, info_.rho_s_mean = s.rho_s_mean;
    info_.rho_s_fluctuation = s.rho_s_fluctuation;
    info_.rho_s_fluctuation_interior = s.rho_s_fluctuation_interior;
  }
  // Throws std::invalid_argument when the state does not fit this simulation (another grain
  // count or grid, gas on in one and off in the other).
  void restore(const State& s);

 private:
  // The constructor's three parts, in order.
  void build_grains(double perturb, const StartGrains* start);
  void build_medium();
  void build_gas();
  // The solid volumes in the store's current order, from the radii.
  void update_volumes();
  void deposit_medium();
  void update_acceleration();
  void fluid_forces(bool deposited_here);

  SceneSetup setup_;
  SimulationInfo info_;
  StepTimers timers_;
  GrainSystem grains_;
  bool grains_move_ = true;
  // The gas may run on one thread beside the contact loop (step()): an explicit solver on a grid
  // small enough to run its loops on one thread anyway (kParallelCells).
  bool gas_beside_ = false;
  std::unique_ptr<PressureField> gas_;
  MediumFields medium_;
  Depositor depositor_;
  CicPoints points_;  // the grains' stencils on steps without a deposit (fluid_forces)
  Field2D gx_, gy_;
  std::vector<double> ax_, ay_;  // grad P / rho_s per cell
  std::vector<double> volume_, ffx_, ffy_;
  GasCounters counters_;
  long gas_solves_ = 0;
  long gas_beside_updates_ = 0;
  double t_ = 0.0;
  long steps_ = 0;
  long gas_until_ = 0;                                // the current gas window ends at this step
  long gas_sync_ = std::numeric_limits<long>::max();  // no window reaches past this step
};

}  // namespace af
