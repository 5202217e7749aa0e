#pragma once
// The payload of RUN/checkpoint.bin (io/checkpoint.hpp is the container around it): the
// simulation's state, then what the run loop carries from step to step. Sections, in order:
// GRNS (grain arrays, ids, rebuilds, per-grain coupling arrays), GRID (gradient and medium
// fields), GAS_ (gas on/off, P, phi, kappa, mass in/out, gas counters), TIME (timers, t, step,
// the gas window's end), LOOP (the LoopState below), STRT (the run's start, from version 4), END.
// The bytes are those of checkpoint format version 4: a change here needs a new
// kCheckpointVersion.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "coupling/simulation.hpp"
#include "io/checkpoint.hpp"
#include "run/metrics_row.hpp"
#include "scene/scene_def.hpp"

namespace af::run {

// What the run loop itself carries from step to step (besides the simulation).
struct LoopState {
  std::int32_t output_index = 0;  // the next output's number
  std::int64_t next_output = 0;   // its step
  std::int64_t last_output_step = -1;
  double tip = 0.0;     // Y_t at the last output
  double mass0 = 0.0;   // gas mass at the start, for the mass balance
  double wall_s = 0.0;  // wall seconds of the run up to this state, all sessions
  // --dump-fields of any session so far: a resume keeps writing the fields (format version 2).
  bool dump_fields = false;
  // run.stop_after_tip_stall: Y_t when it last grew by more than a grain diameter, and when.
  double stall_tip = 0.0, stall_since = 0.0;
  std::string metrics;  // metrics.csv up to this state, header included
  // The run's start (format version 4): a resume reports it and needs no packing built first.
  // Not known in a version-3 checkpoint.
  bool start_known = false;
  Simulation::StartInfo start;
};

// A new run's loop state: the metrics table holds its header only.
LoopState initial_loop_state(MetricsTable table = MetricsTable::channel);

std::string encode_run_state(const Simulation::State& sim, const LoopState& loop);

// Reads what encode_run_state wrote into `sim` and `loop`. Throws af::CheckpointError naming
// `name` (the file) for a truncated or inconsistent payload, trailing bytes, a metrics table of
// another header, or output counters out of range.
// `version` is the checkpoint's format version (its header's): 3 has no STRT section.
void decode_run_state(std::string_view payload, const std::string& name, Simulation::State& sim,
                      LoopState& loop, std::uint32_t version = kCheckpointVersion);

// The hash a checkpoint carries of its scene: the resolved scene with the keys a resume may
// change (resume_may_change) set to fixed values.
std::uint64_t checkpoint_scene_hash(const SceneDef& scene);

// The scene keys `run --resume` lets --set change: they do not change the physics or the
// outputs up to the checkpoint.
bool resume_may_change(const std::string& key);
const std::vector<std::string>& resume_changeable_keys();
// "run.end_time, ... and run.tip_stall_fraction", for the help and the refusals.
std::string resume_changeable_text();

}  // namespace af::run
