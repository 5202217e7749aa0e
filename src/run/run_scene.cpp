#include "run/run_scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "core/parallel.hpp"
#include "core/signal_guard.hpp"
#include "run/run_session.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {

void check_output_count(const SceneDef& scene) {
  const double outputs = std::floor(scene.run.end_time / scene.run.output_interval) + 1.0;
  if (outputs > kMaxOutputs)
    throw SceneError(fmt::format(
        "run.output_interval = {} s makes {:.0f} outputs to run.end_time = {} s, more than the "
        "limit of {:.0f} (each writes a metrics row and frames): set run.output_interval to at "
        "least {:.6g} s",
        scene.run.output_interval, outputs, scene.run.end_time, kMaxOutputs,
        scene.run.end_time / (kMaxOutputs - 1.0)));
  const double rows = scene.run.metrics_interval > 0.0
                          ? std::floor(scene.run.end_time / scene.run.metrics_interval) + outputs
                          : 0.0;
  if (rows > kMaxOutputs)
    throw SceneError(fmt::format(
        "run.metrics_interval = {} s makes {:.0f} metrics rows to run.end_time = {} s, more than "
        "the limit of {:.0f}: set run.metrics_interval to at least {:.6g} s (or 0)",
        scene.run.metrics_interval, rows, scene.run.end_time, kMaxOutputs,
        scene.run.end_time / (kMaxOutputs - outputs - 1.0)));
}

RunResult run_scene(const SceneDef& scene, const RunOptions& opt) {
  RunClaim claim;
  claim_run(scene, opt, claim);  // nothing is written before every check has passed
  // SIGINT/SIGTERM: the handler only records it; the loop checkpoints at the end of the step.
  // A second signal (a second after the first or later: one delivered to the process and its
  // group is one) stops at once, but never inside a checkpoint's write; the previous checkpoint
  // stays intact. A signal inside a long gas update gives the step up (RunSession::step).
  const SignalGuard signals;
  set_threads(opt.threads);
  // A signal while the simulation is built (a large packing relaxes for minutes) stops the run
  // before its folder is touched.
  std::optional<RunSession> session;
  try {
    session.emplace(scene, opt, claim);
  } catch (const StepInterrupted&) {
    std::fprintf(stderr, "aerofrac: %s: stopped while the packing was made; nothing was written\n",
                 signal_name(signals.signal()));
    RunResult res;
    res.stop_signal = signals.signal();
    return res;
  }
  RunSession& run = *session;
  run.start();
  std::string stop = run.stop_rule_at_output();
  while (stop.empty() && !run.at_end()) {
    if (!run.step()) return run.stopped_inside_step(signals.signal());
    if (run.output_due()) {
      run.output();
      if (!(stop = run.stop_rule_at_output()).empty()) break;
    } else if (run.metrics_due()) {
      run.metrics_only();
    }
    const bool due = run.checkpoint_due();
    const int sig = signals.signal();
    // The last step's checkpoint is written after the loop, before the forced end output.
    if ((due || sig) && !run.at_end()) run.checkpoint_now();
    if (sig && !run.at_end()) return run.stopped_by(sig);
    run.progress();
  }
  return run.finish(stop, signals);
}

}  // namespace af::run
