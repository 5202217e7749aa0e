#include "run/run_session.hpp"

#include "io/grain_dump.hpp"
#include "io/run_files.hpp"
#include "run/grain_output.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "core/hash.hpp"
#include "core/json_text.hpp"
#include "core/parallel.hpp"
#include "core/signal_guard.hpp"
#include "io/atomic_file.hpp"
#include "run/figures_writer.hpp"
#include "run/preflight.hpp"
#include "run/run_claim.hpp"
#include "run/run_limits.hpp"
#include "run/start_grains.hpp"
#include "scene/scene_parser.hpp"

namespace af::run {
namespace fs = std::filesystem;
namespace {

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// --resume: every check that can refuse the checkpoint comes before anything is written.
void claim_for_resume(const SceneDef& scene, const RunOptions& opt, RunClaim& c) {
  if (!fs::is_directory(opt.out_dir))
    throw CheckpointError(opt.out_dir.string() + ": no such run folder to resume");
  c.lock.emplace(opt.out_dir);
  clear_stale_temporaries(opt.out_dir);
  if (!fs::exists(c.checkpoint_path))
    throw CheckpointError(opt.out_dir.string() +
                          ": no checkpoint.bin to resume from (the run "
                          "stopped before its first checkpoint, or this is not a run folder)");
  c.checkpoint = read_checkpoint(c.checkpoint_path);
  if (c.checkpoint.header.scene_hash != c.scene_hash)
    throw CheckpointError(c.checkpoint_path.string() +
                          ": the checkpoint is of another scene than " +
                          (opt.out_dir / run_file::kScene).string() + " (scene hash " +
                          Hasher::to_hex(c.checkpoint.header.scene_hash) + ", the folder's scene " +
                          Hasher::to_hex(c.scene_hash) + ")");
  // The simulation is built from the checkpoint's own grains (in id order, as the start had
  // them), not from a new packing that restore() would overwrite; a version-3 checkpoint, which
  // does not record the start's packing report, builds the packing as before (unless the run
  // started from a file).
  Simulation::State st;
  LoopState loop;
  decode_run_state(c.checkpoint.payload(), c.checkpoint_path.string(), st, loop,
                   c.checkpoint.header.version);
  if (loop.start_known || !scene.grains.from.empty())
    c.start = start_from_state(st, scene, c.checkpoint_path.string());
}

}  // namespace

void claim_run(const SceneDef& scene, const RunOptions& opt, RunClaim& c) {
  c.setup = resolve_scene(scene);
  preflight(c.setup);  // memory and frame layout, before anything is written
  check_output_count(scene);
  c.scene_text = resolved_scene_toml(scene, SceneText::readable);
  c.checkpoint_path = opt.out_dir / run_file::kCheckpoint;
  c.scene_hash = checkpoint_scene_hash(scene);
  if (opt.resume) {
    claim_for_resume(scene, opt, c);
  } else {
    // The start file is read and checked before the folder is touched: a bad one writes nothing.
    if (!scene.grains.from.empty()) c.start = load_start_grains(scene, opt.start_file);
    check_run_dir(opt.out_dir, c.scene_text);
  }
}

RunSession::RunSession(const SceneDef& scene, const RunOptions& opt, RunClaim& claim)
    : scene_(scene),
      opt_(opt),
      claim_(claim),
      wall0_(omp_get_wtime()),
      sim_(claim.setup, opt.resume ? 0.0 : opt.perturb, claim.start ? &*claim.start : nullptr),
      info_(sim_.info()),
      end_(scene.run.end_time, info_.dt),
      outputs_(scene.run.output_interval, info_.dt),
      log_(opt.out_dir / run_file::kLog, opt),
      metrics_(scene, info_),
      checkpoint_(claim.checkpoint_path, claim.scene_hash, scene, info_.dt) {
  check_run_limits(scene_, sim_);  // before the folder is touched
  ls_ = initial_loop_state(metrics_table_for(scene.cell.shape));
  if (!opt.resume) claim_run_dir(opt.out_dir, claim_.scene_text, opt.restart, claim_.lock);
  if (opt.resume)
    resume_from_checkpoint();
  else
    start_new_folder();
  prepare_writers();
  print_intro();
  wall_before_ = ls_.wall_s;
  if (opt.resume)
    checkpoint_.resumed_from(claim.checkpoint.header.time, claim.checkpoint.header.step);
  checkpoint_.clock_from(omp_get_wtime());
  watchdog_.emplace(sim_);  // its reference energy is that of the state now
}

void RunSession::resume_from_checkpoint() {
  const CheckpointHeader& head = claim_.checkpoint.header;
  const std::string name = claim_.checkpoint_path.string();
  if (head.step > end_.step())
    throw SceneError("run.end_time = " + fmt_t(scene_.run.end_time) +
                     " ends before the checkpoint (t = " + fmt_t(head.time) + ", step " +
                     std::to_string(head.step) + "): on --resume run.end_time may only grow");
  Simulation::State st;
  decode_run_state(claim_.checkpoint.payload(), name, st, ls_, head.version);
  try {
    sim_.restore(st);
  } catch (const std::invalid_argument& e) {
    throw CheckpointError(name + ": the checkpoint does not fit its scene: " + e.what());
  }
  if (sim_.steps() != head.step || sim_.state_hash() != head.state_hash)
    throw CheckpointError(name +
                          ": the restored state does not match the header "
                          "(step or state hash differs)");
  res_.resumed_from_step = sim_.steps();
  if (ls_.start_known) sim_.set_start_info(ls_.start);
  // Take over the folder: the scene (run.end_time may have grown) and the metrics rows up to
  // the checkpoint; later rows are dropped and computed again.
  if (read_text(opt_.out_dir / run_file::kScene) != claim_.scene_text)
    write_file_atomic(opt_.out_dir / run_file::kScene, claim_.scene_text);
  metrics_.start(opt_.out_dir, ls_, sim_.steps());
  try {
    metrics_.take_rows(ls_);
  } catch (const std::runtime_error& e) {
    throw CheckpointError(name + ": " + e.what());
  }
}

void RunSession::start_new_folder() {
  write_file_atomic(opt_.out_dir / run_file::kScene, claim_.scene_text);
  log_.start_new();  // a rerun's log starts anew; a resume's goes on
  metrics_.start(opt_.out_dir, ls_, sim_.steps());
  ls_.mass0 = sim_.gas() ? sim_.gas()->gas_mass() : 0.0;
  ls_.start_known = true;
  ls_.start = sim_.start_info();
}

void RunSession::prepare_writers() {
  // A resume keeps the fields of a run started with --dump-fields; --dump-fields on a resume
  // turns them on from there.
  dump_ = opt_.dump_fields || scene_.run.dump_fields || ls_.dump_fields;
  ls_.dump_fields = dump_;
  // The writers of every output, in the order they write: frames, grain dumps, fields, then
  // those the caller added.
  if (scene_.render.enabled)
    writers_.push_back(
        make_frame_writer(sim_.setup(), opt_.threads > 0 ? opt_.threads : max_threads()));
  if (scene_.run.dump_grains) writers_.push_back(make_grain_dump_writer());
  if (dump_) writers_.push_back(make_field_writer());
  for (const auto& w : opt_.extra_writers) writers_.push_back(w);
  for (const auto& w : writers_) w->prepare(opt_.out_dir);
}

void RunSession::print_intro() {
  say(
      fmt::format("aerofrac: {} grains, dt = {:.3g} s (t_c = {:.3g} s, k = {:.3g} N/m), {} x {} "
                  "gas grid",
                  info_.grains, info_.dt, info_.contact_time, info_.stiffness, info_.nx, info_.ny));
  say(
      fmt::format("aerofrac: packing: area fraction {:.4f} (rho_s {:.4f}), worst overlap {:.2e} "
                  "d, rho_s fluctuation {:.3f} (interior {:.3f}) on {:.3g} m cells",
                  info_.packing.area_fraction, info_.rho_s_mean, info_.packing.worst_overlap_rel,
                  info_.rho_s_fluctuation, info_.rho_s_fluctuation_interior, info_.dx));
  for (const std::string& w : scene_warnings(scene_)) warn("aerofrac: warning: " + w);
  if (claim_.start && !opt_.resume) {
    // The kernel width and the skin follow grains.diameter, not the file's grains.
    double d = 0.0;
    for (double r : claim_.start->grains.radius) d += 2.0 * r;
    d /= static_cast<double>(claim_.start->grains.size());
    if (std::abs(d / scene_.grains.diameter - 1.0) > 0.1)
      warn(
          fmt::format("aerofrac: warning: the grains of {} have a mean diameter of {:.4g} m, "
                      "grains.diameter is {:.4g} m: the kernel width (3 d by default) and the "
                      "skin follow grains.diameter; give the file's",
                      scene_.grains.from, d, scene_.grains.diameter));
  }
  if (opt_.resume)
    say(fmt::format("aerofrac: resuming {} from t = {:.6g} s (step {} of {}, output {}; {})",
                    opt_.out_dir.string(), sim_.time(), sim_.steps(), end_.step(), ls_.output_index,
                    claim_.start ? "built from the checkpoint's grains"
                                 : "a version-3 checkpoint: the packing was built again"));
}

// The run's console and RUN/log.txt (run/run_log.hpp); a line that cannot be appended stops
// the run as any failed write does.
void RunSession::say(const std::string& line, bool on_console) {
  guarded([&] { log_.say(line, on_console); });
}

void RunSession::warn(const std::string& line) {
  guarded([&] { log_.warn(line); });
}

double RunSession::wall_now() const {
  return ls_.wall_s + (omp_get_wtime() - wall0_);
}

// A failed write stops the run; the message says which checkpoint is left to resume from.
IoError RunSession::stopped_error(const std::string& what) const {
  std::string m = what + "\naerofrac: the run stopped at t = " + fmt_t(sim_.time()) + " (step " +
                  std::to_string(sim_.steps()) + "); ";
  if (checkpoint_.have())
    m += "its last checkpoint (t = " + fmt_t(checkpoint_.time()) + ", step " +
         std::to_string(checkpoint_.step()) + ") is intact in " + checkpoint_.path().string() +
         ": make room and continue with `aerofrac run --resume " + opt_.out_dir.string() + "`";
  else
    m += "no checkpoint had been written yet";
  return IoError(m);
}

template <class F>
void RunSession::guarded(F&& write) {
  try {
    write();
  } catch (const IoError& e) {
    throw stopped_error(e.what());
  } catch (const fs::filesystem_error& e) {
    throw stopped_error(e.what());
  } catch (const std::runtime_error& e) {  // frames: file errors
    throw stopped_error(e.what());
  }
}

void RunSession::start() {
  check_health();
  if (!opt_.resume) guarded([&] { write_output(); });
  run_wall0_ = omp_get_wtime();
  first_step_ = sim_.steps();
  checkpoint_.start(sim_.steps());
}

std::string RunSession::stop_rule_at_output() const {
  // run.stop_after_tip_stall: the run ends at the output where Y_t has not grown by more than a
  // mean grain diameter for that long (the fingers have stopped); run.end_time stays a ceiling.
  // Only at an output: a checkpoint between outputs (a signal) must go on to the next one, as
  // the uninterrupted run does. Half a step of slack: output times sit on whole steps, within
  // dt / 2 of the asked time.
  const double stall = scene_.run.stop_after_tip_stall;
  if (ls_.last_output_step != sim_.steps() || stall <= 0.0) return "";
  if (sim_.time() - ls_.stall_since >= stall - 0.5 * info_.dt) return "tip_stall";
  // run.tip_stall_fraction: the tips still grow, but only creep against their fastest window.
  const double f = scene_.run.tip_stall_fraction;
  if (f > 0.0 && metrics_.growth().slowed(f)) return "tip_slowed";
  return "";
}

bool RunSession::step() {
  sim_.set_gas_sync_step(gas_sync_step(ls_.next_output));
  if (scene_.run.dump_grains && sim_.steps() + 1 == ls_.next_output) v_before_.take(sim_);
  try {
    sim_.step();
  } catch (const StepInterrupted&) {
    return false;
  } catch (const GasStepError& e) {
    fail_unstable(e.what());
  }
  if (opt_.on_step) opt_.on_step(sim_);
  return true;
}

void RunSession::output() {
  check_health(false);
  write_output_now();
  remember_good();
}

void RunSession::write_output_now() {
  // Keep the grid's rho_s current for the analysis when grains move but the gas is off.
  if (sim_.grains_move() && !sim_.has_gas()) sim_.refresh_medium();
  guarded([&] { write_output(); });
}

void RunSession::metrics_only() {
  if (sim_.grains_move() && !sim_.has_gas()) sim_.refresh_medium();
  guarded([&] { append_metrics_row(); });
}

void RunSession::append_metrics_row() {
  metrics_.write(opt_.out_dir, sim_, ls_, wall_now());
}

void RunSession::write_output() {
  // One metrics row, the frames and the fields of this output time.
  append_metrics_row();
  write_outputs();
  ++ls_.output_index;
  ls_.next_output = outputs_.step_of(ls_.output_index);
  ls_.last_output_step = sim_.steps();
  last_log_ = omp_get_wtime();  // the between-outputs row counts from here
  log_output();
}

// The thermo table (LAMMPS's thermo style): a header at the first row of each session, then a
// row per output (and, between outputs without a terminal, one every kLogSeconds of wall time,
// its output column "-"): t, step, what the last metrics row measured, the speed of this
// session and its ETA.
std::string RunSession::thermo_header() const {
  return fmt::format("{:>7} {:>13} {:>9} {:>11} {:>12} {:>10} {:>13} {:>8}", "output", "t (s)",
                     "step",
                     sim_.setup().domain.shape == DomainShape::radial ? "R_t (m)" : "Y_t (m)",
                     "p_max (Pa)", "KE (J)", "grain-steps/s", "ETA (s)");
}

std::string RunSession::thermo_row(const std::string& output, double now) const {
  std::string speed = "-", eta = "-";
  if (sim_.steps() > first_step_ && run_wall0_ > 0.0) {
    const double frac =
        static_cast<double>(sim_.steps() - first_step_) / std::max(1L, end_.step() - first_step_);
    if (sim_.grains_move())
      speed = fmt::format("{:.3g}", static_cast<double>(info_.grains) *
                                        static_cast<double>(sim_.steps() - first_step_) /
                                        std::max(now - run_wall0_, 1e-9));
    eta = fmt::format("{:.0f}", (now - run_wall0_) * (1.0 - frac) / std::max(frac, 1e-9));
  }
  return fmt::format("{:>7} {:>13.6g} {:>9} {:>11.4g} {:>12.6g} {:>10.3g} {:>13} {:>8}", output,
                     sim_.time(), sim_.steps(), ls_.tip, metrics_.last().p_max,
                     metrics_.last().kinetic_energy, speed, eta);
}

void RunSession::thermo(const std::string& output, double now) {
  guarded([&] { log_.thermo(thermo_header(), thermo_row(output, now)); });
}

void RunSession::log_output() {
  thermo(std::to_string(ls_.output_index - 1), omp_get_wtime());
}

void RunSession::write_outputs() {
  const OutputContext c{sim_, opt_.out_dir, ls_.output_index, &v_before_};
  for (const auto& w : writers_) w->write(c);
}

bool RunSession::checkpoint_due() {
  return checkpoint_.due(sim_.steps(), omp_get_wtime());
}

void RunSession::checkpoint_now() {
  check_health();
  guarded([&] { write_checkpoint_file(false); });
}

void RunSession::write_checkpoint_file(bool finished) {
  checkpoint_.write(sim_, ls_, wall_now(), finished, omp_get_wtime());
}

void RunSession::remember_good() {
  good_state_ = sim_.snapshot(), good_loop_ = ls_, good_step_ = sim_.steps();
}

// `remember = false` at an output time: the good state is taken after the output, so that its
// loop state says the output was made (a resume from it must not make it again).
void RunSession::check_health(bool remember) {
  const HealthReport h = watchdog_->inspect(sim_);
  if (h.ok()) {
    if (remember) remember_good();
    return;
  }
  fail_unstable(h.problem);
}

void RunSession::keep_good_state_as_checkpoint() {
  if (good_step_ >= 0 && (!checkpoint_.have() || good_step_ > checkpoint_.step())) {
    sim_.restore(good_state_);
    ls_ = good_loop_;
    guarded([&] { write_checkpoint_file(false); });
  }
}

void RunSession::fail_unstable(const std::string& problem) {
  log_.end_progress(true);
  std::string m = fmt::format("unstable at t = {} (step {}): {}\naerofrac: the run stopped; ",
                              fmt_t(sim_.time()), sim_.steps(), problem);
  keep_good_state_as_checkpoint();
  if (checkpoint_.have())
    m += "the last good state (t = " + fmt_t(checkpoint_.time()) + ", step " +
         std::to_string(checkpoint_.step()) + ") is kept in " + checkpoint_.path().string();
  else
    m += "no good state was recorded before the failure";
  // The command prints it; the log keeps it too (a failure to append must not hide it).
  log_.append_quietly("aerofrac: " + m);
  throw WatchdogError(m);
}

RunResult RunSession::stopped_inside_step(int sig) {
  const double t_sig = sim_.time();
  const long step_sig = sim_.steps();
  keep_good_state_as_checkpoint();
  if (checkpoint_.have())
    warn(
        fmt::format("aerofrac: {}: arrived inside a long gas update at t = {:.6g} s (step {}), "
                    "which was given up; the last good state (t = {:.6g} s, step {}) is the "
                    "checkpoint in {}; continue with `aerofrac run --resume {}`",
                    signal_name(sig), t_sig, step_sig, checkpoint_.time(), checkpoint_.step(),
                    checkpoint_.path().string(), opt_.out_dir.string()));
  else
    warn(
        fmt::format("aerofrac: {}: arrived inside a long gas update at t = {:.6g} s (step {}), "
                    "which was given up; no good state had been recorded, so no checkpoint is "
                    "left",
                    signal_name(sig), t_sig, step_sig));
  RunResult res = res_;
  res.stop_signal = sig;
  res.steps = checkpoint_.step();
  res.sim_time = checkpoint_.time();
  res.wall_s = wall_now();
  res.final_tip_y = ls_.tip;
  return res;
}

RunResult RunSession::stopped_by(int sig) {
  warn(
      fmt::format("aerofrac: {}: stopped at t = {:.6g} s (step {} of {}); checkpoint written to "
                  "{}; continue with `aerofrac run --resume {}`",
                  signal_name(sig), sim_.time(), sim_.steps(), end_.step(),
                  claim_.checkpoint_path.string(), opt_.out_dir.string()));
  RunResult res = res_;
  res.stop_signal = sig;
  res.steps = sim_.steps();
  res.sim_time = sim_.time();
  res.state_hash = sim_.state_hash();
  res.wall_s = wall_now();
  res.final_tip_y = ls_.tip;
  return res;
}

void RunSession::progress() {
  const double now = omp_get_wtime();
  if (!log_.on_terminal()) {
    // A batch job's log shows a live run: a row every kLogSeconds between outputs.
    if (last_log_ == 0.0) last_log_ = now;
    if (now - last_log_ < kLogSeconds) return;
    last_log_ = now;
    thermo("-", now);
    return;
  }
  if (!log_.draws_progress() || now - last_progress_ <= 0.5) return;
  last_progress_ = now;
  const double frac =
      static_cast<double>(sim_.steps() - first_step_) / std::max(1L, end_.step() - first_step_);
  const double eta = (now - run_wall0_) * (1.0 - frac) / std::max(frac, 1e-9);
  log_.progress_line(fmt::format("  t = {:.4g} s  step {}/{}  {:5.1f}%  ETA {:.0f} s   ",
                                 sim_.time(), sim_.steps(), end_.step(),
                                 100.0 * static_cast<double>(sim_.steps()) / end_.step(), eta));
}

RunSummary RunSession::summary(const RunResult& res, double run_wall) const {
  RunSummary s;
  s.steps = res.steps, s.sim_time = res.sim_time, s.wall_s = res.wall_s;
  s.step_wall_s = run_wall;
  const long session_steps = res.steps - first_step_;
  s.grain_steps_per_s = sim_.grains_move() && run_wall > 0.0
                            ? info_.grains * static_cast<double>(session_steps) / run_wall
                            : 0.0;
  s.threads = max_threads();
  s.state_hash = res.state_hash, s.gas_hash = sim_.gas_hash();
  s.final_tip_y = ls_.tip;
  s.radial = sim_.setup().domain.shape == DomainShape::radial;
  s.resumed_from_step = res.resumed_from_step;
  s.wall_s_earlier_sessions = wall_before_;
  s.stop_reason = res.stop_reason;
  s.tip_last_grew_at_s = ls_.stall_since;
  s.info = info_;
  s.timers = sim_.timers();
  s.warnings = scene_warnings(scene_);
  s.from_path = scene_.grains.from, s.from_kind = scene_.grains.from_kind;
  s.from_hash = scene_.grains.from_hash;
  // Of this session's grain-steps, the share whose contact force sleeping kept.
  const GrainSystem& gs = sim_.grains();
  s.sleeping_skipped_fraction =
      gs.evaluated() > 0 ? static_cast<double>(gs.skipped()) / gs.evaluated() : 0.0;
  return s;
}

RunResult RunSession::finish(const std::string& stop_rule, const SignalGuard& signals) {
  log_.end_progress();
  // The end: a checkpoint of the state an uninterrupted longer run would also have here (so that
  // `--resume RUN --set run.end_time=...` can extend the run), then the end's own output when
  // the end is not an output time.
  check_health();
  guarded([&] { write_checkpoint_file(true); });
  if (ls_.last_output_step != sim_.steps()) write_output_now();
  RunResult res = res_;
  res.wall_s = wall_now();
  const double run_wall = omp_get_wtime() - run_wall0_;
  res.steps = sim_.steps();
  res.sim_time = sim_.time();
  res.state_hash = sim_.state_hash();
  res.final_tip_y = ls_.tip;
  res.stop_reason = stop_rule.empty() ? "end_time" : stop_rule;
  const RunSummary s = summary(res, run_wall);
  guarded([&] { write_summary(opt_.out_dir, s); });
  if (signals.signal()) {
    // Stopped during the end's output: the run is complete; only the movies are left out.
    res.stop_signal = signals.signal();
    warn(fmt::format("aerofrac: {}: the run is complete (t = {:.6g} s); movies not encoded",
                     signal_name(res.stop_signal), sim_.time()));
    return res;
  }
  // A movie that fails (bad frames, a target that is not a regular file, ffmpeg) is said by
  // encode_movies_checked; the run is complete, and its command reports the movie's failure.
  if (scene_.render.enabled && scene_.render.movie) {
    const render::MovieOutcome m =
        render::encode_movies_checked(opt_.out_dir, scene_.render.movie_fps, std::cerr);
    res.movie_failed = !m.stop_signal && m.exit_code() != 0;
  }
  // The run's own figures, from the folder as it now is (its metrics, fields and frames).
  if (scene_.run.figures && FiguresWriter::write(opt_.out_dir, std::cerr) != 0)
    warn("aerofrac: the run is complete; its figures (run.figures) were not all drawn");
  say(
      fmt::format("aerofrac: {} steps to t = {:.4g} s in {:.1f} s ({:.3g} grain-steps/s), "
                  "state_hash {}, tip {:.3g} m -> {}",
                  res.steps, res.sim_time, res.wall_s, s.grain_steps_per_s,
                  Hasher::to_hex(res.state_hash), ls_.tip, opt_.out_dir.string()));
  return res;
}

}  // namespace af::run
