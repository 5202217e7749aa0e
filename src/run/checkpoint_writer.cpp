#include "run/checkpoint_writer.hpp"

#include "core/signal_guard.hpp"
#include "io/checkpoint.hpp"

namespace af::run {

CheckpointWriter::CheckpointWriter(std::filesystem::path path, std::uint64_t scene_hash,
                                   const SceneDef& scene, double dt)
    : path_(std::move(path)),
      scene_hash_(scene_hash),
      interval_(scene.run.checkpoint_interval),
      dt_(dt),
      sim_time_(0.0, dt, 0),
      wall_(scene.run.checkpoint_wall_minutes, 0.0) {}

void CheckpointWriter::start(long step) {
  sim_time_ = SimTimeCheckpointTrigger(interval_, dt_, step);
}

bool CheckpointWriter::due(long step, double now_s) {
  bool due = sim_time_.due(step);
  if (wall_.due(now_s)) due = true;
  return due;
}

void CheckpointWriter::write(const Simulation& sim, const LoopState& ls, double wall_s,
                             bool finished, double now_s) {
  CheckpointHeader h;
  h.scene_hash = scene_hash_;
  h.step = sim.steps();
  h.time = sim.time();
  h.state_hash = sim.state_hash();
  h.finished = finished;
  LoopState l = ls;
  l.wall_s = wall_s;
  // A second signal (one that would stop at once) waits for the write's end: the checkpoint is
  // never cut half way, and the previous one stays until the new one is renamed over it.
  const SignalCriticalSection writing;
  write_checkpoint(path_, h, encode_run_state(sim.snapshot(), l));
  have_ = true;
  time_ = sim.time(), step_ = sim.steps();
  wall_.reset(now_s);
}

}  // namespace af::run
