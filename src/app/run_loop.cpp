#include "app/run_loop.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "analysis/finger_analysis.hpp"
#include "app/preflight.hpp"
#include "app/run_claim.hpp"
#include "core/hash.hpp"
#include "core/parallel.hpp"
#include "coupling/simulation.hpp"
#include "coupling/watchdog.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "render/frame_series.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {
namespace fs = std::filesystem;
namespace {

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// ---- signals: the handler only sets a flag; the loop checkpoints at the end of the step ----

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

// Installs the SIGINT/SIGTERM handler for the life of the run. SA_RESETHAND: a second signal
// takes the default action (stops at once); the previous checkpoint stays intact.
class SignalGuard {
 public:
  SignalGuard() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

const char* signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "signal";
}

const char* kMetricsHeader =
    "t,step,kinetic_energy,max_overlap_rel,contacts_per_grain,gas_mass,gas_mass_in,"
    "gas_mass_out,mass_balance_rel,p_max,p_mean,gas_substeps,solver_iterations,solver_residual,"
    "tip_y,k_mean,finger_count,finger_width,rebuilds,wall_s\n";

// What the run loop itself carries from step to step (besides the simulation).
struct LoopState {
  std::int32_t output_index = 0;
  std::int64_t next_output = 0;
  std::int64_t last_output_step = -1;
  double tip = 0.0;
  double mass0 = 0.0;
  double wall_s = 0.0;  // wall seconds of the run up to this state, all sessions
  // --dump-fields of any session so far: a resume keeps writing the fields (format version 2).
  bool dump_fields = false;
  // run.stop_after_tip_stall: Y_t when it last grew by more than a grain diameter, and when.
  double stall_tip = 0.0, stall_since = 0.0;
  std::string metrics = kMetricsHeader;
};

// The hash a checkpoint carries of its scene: the resolved scene with the keys a resume may
// change set to fixed values.
std::uint64_t scene_hash(const SceneDef& s) {
  SceneDef d = s;
  d.run.end_time = 1.0;
  d.run.checkpoint_interval = 0.0;
  d.run.checkpoint_wall_minutes = 0.0;
  d.run.stop_after_tip_stall = 0.0;
  const std::string text = resolved_scene_toml(d);
  Hasher h;
  h.add_bytes(text.data(), text.size());
  return h.value();
}

// ---- payload: Simulation::State then LoopState ----

void put_field(ByteWriter& w, const Field2D& f) {
  w.put<std::int32_t>(f.nx), w.put<std::int32_t>(f.ny), w.put(f.dx), w.put(f.dy);
  w.put_vector(f.data);
}
Field2D get_field(ByteReader& r) {
  Field2D f;
  f.nx = r.get<std::int32_t>(), f.ny = r.get<std::int32_t>();
  f.dx = r.get<double>(), f.dy = r.get<double>();
  f.data = r.get_vector<double>();
  if (f.nx < 0 || f.ny < 0 || f.data.size() != static_cast<std::size_t>(f.nx) * f.ny)
    r.fail("a field's size does not match its grid");
  return f;
}

std::string encode(const Simulation::State& s, const LoopState& l) {
  ByteWriter w;
  w.tag("GRNS");
  const GrainStore& g = s.grains;
  for (const auto* v :
       {&g.x, &g.y, &g.vx, &g.vy, &g.fx, &g.fy, &g.f_el, &g.radius, &g.mass, &g.x_ref, &g.y_ref})
    w.put_vector(*v);
  w.put_vector(g.id);
  w.put<std::int64_t>(s.rebuilds);
  for (const auto* v : {&s.volume, &s.ffx, &s.ffy, &s.ax, &s.ay}) w.put_vector(*v);
  w.tag("GRID");
  for (const auto* f : {&s.gx, &s.gy, &s.medium.rho_s, &s.medium.ux, &s.medium.uy})
    put_field(w, *f);
  w.tag("GAS_");
  w.put<std::uint8_t>(s.has_gas ? 1 : 0);
  for (const auto* f : {&s.p, &s.phi, &s.kappa}) put_field(w, *f);
  w.put(s.mass_in), w.put(s.mass_out);
  w.put<std::int64_t>(s.counters.updates), w.put<std::int64_t>(s.counters.substeps);
  w.put<std::int64_t>(s.counters.iterations), w.put(s.counters.max_residual);
  w.tag("TIME");
  const StepTimers& tm = s.timers;
  for (double v : {tm.neighbors, tm.contacts, tm.deposit, tm.gas, tm.interpolation, tm.integration})
    w.put(v);
  w.put(s.t), w.put<std::int64_t>(s.steps), w.put<std::int64_t>(s.gas_until);
  w.tag("LOOP");
  w.put(l.output_index), w.put(l.next_output), w.put(l.last_output_step);
  w.put(l.tip), w.put(l.mass0), w.put(l.wall_s);
  w.put<std::uint8_t>(l.dump_fields ? 1 : 0);
  w.put(l.stall_tip), w.put(l.stall_since);
  w.put_string(l.metrics);
  w.tag("END.");
  return std::move(w.bytes());
}

void decode(std::string_view payload, const std::string& name, Simulation::State& s, LoopState& l) {
  ByteReader r(payload, name);
  r.expect_tag("GRNS");
  GrainStore& g = s.grains;
  for (auto* v :
       {&g.x, &g.y, &g.vx, &g.vy, &g.fx, &g.fy, &g.f_el, &g.radius, &g.mass, &g.x_ref, &g.y_ref})
    *v = r.get_vector<double>();
  g.id = r.get_vector<std::uint32_t>();
  s.rebuilds = r.get<std::int64_t>();
  for (auto* v : {&s.volume, &s.ffx, &s.ffy, &s.ax, &s.ay}) *v = r.get_vector<double>();
  r.expect_tag("GRID");
  for (auto* f : {&s.gx, &s.gy, &s.medium.rho_s, &s.medium.ux, &s.medium.uy}) *f = get_field(r);
  r.expect_tag("GAS_");
  s.has_gas = r.get<std::uint8_t>() != 0;
  for (auto* f : {&s.p, &s.phi, &s.kappa}) *f = get_field(r);
  s.mass_in = r.get<double>(), s.mass_out = r.get<double>();
  s.counters.updates = r.get<std::int64_t>(), s.counters.substeps = r.get<std::int64_t>();
  s.counters.iterations = r.get<std::int64_t>(), s.counters.max_residual = r.get<double>();
  r.expect_tag("TIME");
  StepTimers& tm = s.timers;
  for (double* v :
       {&tm.neighbors, &tm.contacts, &tm.deposit, &tm.gas, &tm.interpolation, &tm.integration})
    *v = r.get<double>();
  s.t = r.get<double>(), s.steps = r.get<std::int64_t>();
  s.gas_until = r.get<std::int64_t>();
  r.expect_tag("LOOP");
  l.output_index = r.get<std::int32_t>(), l.next_output = r.get<std::int64_t>();
  l.last_output_step = r.get<std::int64_t>();
  l.tip = r.get<double>(), l.mass0 = r.get<double>(), l.wall_s = r.get<double>();
  l.dump_fields = r.get<std::uint8_t>() != 0;
  l.stall_tip = r.get<double>(), l.stall_since = r.get<double>();
  l.metrics = r.get_string();
  r.expect_tag("END.");
  if (!r.at_end()) r.fail("bytes after the end marker");
  if (l.metrics.rfind(kMetricsHeader, 0) != 0) r.fail("the metrics table has another header");
  if (l.output_index < 0 || l.last_output_step > s.steps) r.fail("output counters out of range");
}

}  // namespace

bool resume_may_change(const std::string& key) {
  return key == "run.end_time" || key == "run.checkpoint_interval" ||
         key == "run.checkpoint_wall_minutes" || key == "run.stop_after_tip_stall";
}

void check_output_count(const SceneDef& scene) {
  const double outputs = std::floor(scene.run.end_time / scene.run.output_interval) + 1.0;
  if (outputs > kMaxOutputs)
    throw SceneError(fmt::format(
        "run.output_interval = {} s makes {:.0f} outputs to run.end_time = {} s, more than the "
        "limit of {:.0f} (each writes a metrics row and frames): set run.output_interval to at "
        "least {:.6g} s",
        scene.run.output_interval, outputs, scene.run.end_time, kMaxOutputs,
        scene.run.end_time / (kMaxOutputs - 1.0)));
}

RunResult run_scene(const SceneDef& scene, const RunOptions& opt) {
  preflight(scene);  // memory and frame layout, before anything is written
  check_output_count(scene);
  const std::string scene_text = resolved_scene_toml(scene);
  const fs::path ck_path = opt.out_dir / "checkpoint.bin";
  const std::uint64_t shash = scene_hash(scene);

  // --resume: every check that can refuse the checkpoint comes before anything is written.
  LoadedCheckpoint ck;
  std::optional<RunFolderLock> lock;  // held to the end of the run
  if (opt.resume) {
    if (!fs::is_directory(opt.out_dir))
      throw CheckpointError(opt.out_dir.string() + ": no such run folder to resume");
    lock.emplace(opt.out_dir);
    clear_stale_temporaries(opt.out_dir);
    if (!fs::exists(ck_path))
      throw CheckpointError(opt.out_dir.string() +
                            ": no checkpoint.bin to resume from (the run "
                            "stopped before its first checkpoint, or this is not a run folder)");
    ck = read_checkpoint(ck_path);
    if (ck.header.scene_hash != shash)
      throw CheckpointError(ck_path.string() + ": the checkpoint is of another scene than " +
                            (opt.out_dir / "scene.toml").string() + " (scene hash " +
                            Hasher::to_hex(ck.header.scene_hash) + ", the folder's scene " +
                            Hasher::to_hex(shash) + ")");
  } else {
    claim_run_dir(opt.out_dir, scene_text, opt.restart, lock);
  }

  SignalGuard signals;
  set_threads(opt.threads);
  const double wall0 = omp_get_wtime();
  Simulation sim(scene, opt.resume ? 0.0 : opt.perturb);
  const SimulationInfo& info = sim.info();
  const long total_steps = std::max(1L, std::lround(scene.run.end_time / info.dt));
  const double interval_steps = scene.run.output_interval / info.dt;
  LoopState ls;
  RunResult res;

  if (opt.resume) {
    if (ck.header.step > total_steps)
      throw SceneError("run.end_time = " + fmt_t(scene.run.end_time) +
                       " ends before the checkpoint (t = " + fmt_t(ck.header.time) + ", step " +
                       std::to_string(ck.header.step) +
                       "): on --resume run.end_time may only grow");
    Simulation::State st;
    decode(ck.payload(), ck_path.string(), st, ls);
    try {
      sim.restore(st);
    } catch (const std::invalid_argument& e) {
      throw CheckpointError(ck_path.string() +
                            ": the checkpoint does not fit its scene: " + e.what());
    }
    if (sim.steps() != ck.header.step || sim.state_hash() != ck.header.state_hash)
      throw CheckpointError(ck_path.string() +
                            ": the restored state does not match the header "
                            "(step or state hash differs)");
    res.resumed_from_step = sim.steps();
    // Take over the folder: the scene (run.end_time may have grown) and the metrics rows up to
    // the checkpoint; later rows are dropped and computed again.
    if (read_text(opt.out_dir / "scene.toml") != scene_text)
      write_file_atomic(opt.out_dir / "scene.toml", scene_text);
    write_file_atomic(opt.out_dir / "metrics.csv", ls.metrics);
  } else {
    write_file_atomic(opt.out_dir / "scene.toml", scene_text);
    write_file_atomic(opt.out_dir / "metrics.csv", ls.metrics);
    ls.mass0 = sim.gas() ? sim.gas()->gas_mass() : 0.0;
  }

  // A resume keeps the fields of a run started with --dump-fields; --dump-fields on a resume
  // turns them on from there.
  const bool dump = opt.dump_fields || scene.run.dump_fields || ls.dump_fields;
  ls.dump_fields = dump;
  if (dump) ensure_directory(opt.out_dir / "fields");
  std::unique_ptr<render::FrameSeries> frames;
  if (scene.render.enabled) {
    render::RenderDef rd;
    rd.long_side_px = scene.render.long_side_px;
    rd.density_from_grid = scene.render.density_source == "grid";
    rd.threads = opt.threads > 0 ? opt.threads : max_threads();
    ensure_directory(opt.out_dir / "frames");
    frames = std::make_unique<render::FrameSeries>(rd, opt.out_dir / "frames");
  }
  analysis::FingerSpectrum spectrum(info.nx);
  const double tip_threshold = 0.5 * scene.grains.rho_s0;

  if (!opt.quiet) {
    std::printf(
        "aerofrac: %zu grains, dt = %.3g s (t_c = %.3g s, k = %.3g N/m), %d x %d gas grid\n",
        info.grains, info.dt, info.contact_time, info.stiffness, info.nx, info.ny);
    std::printf(
        "aerofrac: packing: area fraction %.4f (rho_s %.4f), worst overlap %.2e d, "
        "rho_s fluctuation %.3f (interior %.3f) on %.3g m cells\n",
        info.packing.area_fraction, info.rho_s_mean, info.packing.worst_overlap_rel,
        info.rho_s_fluctuation, info.rho_s_fluctuation_interior, info.dx);
    if (opt.resume)
      std::printf("aerofrac: resuming %s from t = %.6g s (step %ld of %ld, output %d)\n",
                  opt.out_dir.c_str(), sim.time(), sim.steps(), total_steps, ls.output_index);
    std::fflush(stdout);
  }

  const bool tty = opt.progress && ::isatty(2);
  double last_progress = 0.0;
  auto wall_now = [&] { return ls.wall_s + (omp_get_wtime() - wall0); };
  const double wall_before = ls.wall_s;  // earlier sessions

  auto output = [&]() {
    // One metrics row, the frames and the fields of this output time.
    const GrainSystem& gs = sim.grains();
    Simulation::GasCounters gc = sim.take_gas_counters();
    double gm = 0, p_max = 0, p_mean = 0, balance = 0;
    if (sim.gas()) {
      const auto& p = sim.gas()->pressure().data;
      gm = sim.gas()->gas_mass();
      for (double v : p) p_max = std::max(p_max, v), p_mean += v;
      p_mean /= static_cast<double>(p.size());
      const double expect = ls.mass0 + sim.gas()->mass_in() - sim.gas()->mass_out();
      balance = (gm - expect) / ls.mass0;
    }
    Field2D rho = sim.medium().rho_s;
    const analysis::TipRegion region = analysis::inlet_region(rho, tip_threshold);
    ls.tip = region.tip_y;
    if (ls.tip > ls.stall_tip + scene.grains.diameter)
      ls.stall_tip = ls.tip, ls.stall_since = sim.time();
    const int tip_rows = analysis::rows_to_tip(region);
    const double kmean = tip_rows > 0 ? spectrum.k_mean(rho, 0, tip_rows) : 0.0;
    const analysis::FingerRows fingers = analysis::finger_rows_outer_half(region, rho);
    const std::string row = fmt::format(
        "{:.9g},{},{:.9g},{:.6g},{:.4f},{:.12g},{:.9g},{:.9g},{:.3e},{:.9g},{:.9g},{},{},{:.3e},"
        "{:.6g},{:.6g},{:.4g},{:.4g},{},{:.3f}\n",
        sim.time(), sim.steps(), gs.kinetic_energy(), gs.max_overlap_rel(), gs.contacts_per_grain(),
        gm, sim.gas() ? sim.gas()->mass_in() : 0.0, sim.gas() ? sim.gas()->mass_out() : 0.0,
        balance, p_max, p_mean, gc.substeps, gc.iterations, gc.max_residual, ls.tip, kmean,
        fingers.count, fingers.width, gs.rebuilds(), wall_now());
    // One row appended, not the table rewritten: a crash can leave a torn last row, which a
    // resume replaces with the checkpoint's rows.
    append_file(opt.out_dir / "metrics.csv", row);
    ls.metrics += row;
    Field2D pn;
    if (sim.gas()) pn = sim.pressure_norm();
    if (frames) {
      const auto& g = gs.store();
      render::FrameInput in;
      in.width_m = scene.cell.width;
      in.length_m = scene.cell.length;
      in.time_s = sim.time();
      in.rho_s0 = scene.grains.rho_s0;
      in.injection_pressure = scene.gas.injection_pressure;
      in.grains = {g.x, g.y, g.radius};
      in.solid_fraction = &sim.medium().rho_s;
      in.pressure_norm = sim.gas() ? &pn : nullptr;
      frames->write(ls.output_index, in);
    }
    if (dump) {
      const std::string idx = fmt::format("{:05d}", ls.output_index);
      if (sim.gas())
        write_file_atomic(opt.out_dir / "fields" / ("pressure_" + idx + ".npy"),
                          npy_bytes(sim.gas()->pressure().data.data(), info.ny, info.nx));
      write_file_atomic(opt.out_dir / "fields" / ("solid_fraction_" + idx + ".npy"),
                        npy_bytes(sim.medium().rho_s.data.data(), info.ny, info.nx));
    }
    ++ls.output_index;
    ls.next_output = std::lround(ls.output_index * interval_steps);
    ls.last_output_step = sim.steps();
  };

  // Checkpoints: where the last good one is, for the messages.
  bool have_checkpoint = opt.resume;
  double ck_time = opt.resume ? ck.header.time : 0.0;
  long ck_step = opt.resume ? ck.header.step : 0;
  double last_checkpoint_wall = omp_get_wtime();
  const double ck_sim_steps =
      scene.run.checkpoint_interval > 0.0 ? scene.run.checkpoint_interval / info.dt : 0.0;
  const double ck_wall_s = 60.0 * scene.run.checkpoint_wall_minutes;
  // Checkpoints by simulated time at steps lround(k ck_sim_steps), k = 1, 2, ...: the first one
  // after `step`, or -1 for none.
  auto next_checkpoint_step = [&](long step) {
    if (ck_sim_steps <= 0.0) return -1L;
    double k = std::floor(step / ck_sim_steps);
    while (k > 0 && std::lround(k * ck_sim_steps) > step) k -= 1;
    while (std::lround((k + 1) * ck_sim_steps) <= step) k += 1;
    return std::lround((k + 1) * ck_sim_steps);
  };
  auto checkpoint = [&](bool finished) {
    CheckpointHeader h;
    h.scene_hash = shash;
    h.step = sim.steps();
    h.time = sim.time();
    h.state_hash = sim.state_hash();
    h.finished = finished;
    LoopState l = ls;
    l.wall_s = wall_now();
    write_checkpoint(ck_path, h, encode(sim.snapshot(), l));
    have_checkpoint = true;
    ck_time = sim.time(), ck_step = sim.steps();
    last_checkpoint_wall = omp_get_wtime();
  };
  // A failed write stops the run; the message says which checkpoint is left to resume from.
  auto stopped = [&](const std::string& what) {
    std::string m = what + "\naerofrac: the run stopped at t = " + fmt_t(sim.time()) + " (step " +
                    std::to_string(sim.steps()) + "); ";
    if (have_checkpoint)
      m += "its last checkpoint (t = " + fmt_t(ck_time) + ", step " + std::to_string(ck_step) +
           ") is intact in " + ck_path.string() +
           ": make room and continue with `aerofrac run --resume " + opt.out_dir.string() + "`";
    else
      m += "no checkpoint had been written yet";
    return IoError(m);
  };
  auto guarded = [&](auto&& f) {
    try {
      f();
    } catch (const IoError& e) {
      throw stopped(e.what());
    } catch (const fs::filesystem_error& e) {
      throw stopped(e.what());
    } catch (const std::runtime_error& e) {  // frames: file errors
      throw stopped(e.what());
    }
  };
  auto output_now = [&] {
    // Keep the grid's rho_s current for the analysis when grains move but the gas is off.
    if (sim.grains_move() && !sim.has_gas()) sim.refresh_medium();
    guarded(output);
  };

  // Watchdog (issue E): at every output time and before every checkpoint. The last state that
  // passed is kept in memory; on a failure it is written as the checkpoint (unless a newer good
  // checkpoint exists) and the run stops with the problem, exit code 1.
  const Watchdog watchdog(sim);
  Simulation::State good_state;
  LoopState good_loop;
  long good_step = -1;
  auto remember_good = [&] {
    good_state = sim.snapshot(), good_loop = ls, good_step = sim.steps();
  };
  // `remember = false` at an output time: the good state is taken after the output, so that its
  // loop state says the output was made (a resume from it must not make it again).
  auto check_health = [&](bool remember = true) {
    const HealthReport h = watchdog.inspect(sim);
    if (h.ok()) {
      if (remember) remember_good();
      return;
    }
    if (tty) std::fprintf(stderr, "\n");
    std::string m = fmt::format("unstable at t = {} (step {}): {}\naerofrac: the run stopped; ",
                                fmt_t(sim.time()), sim.steps(), h.problem);
    if (good_step >= 0 && (!have_checkpoint || good_step > ck_step)) {
      sim.restore(good_state);
      ls = good_loop;
      guarded([&] { checkpoint(false); });
    }
    if (have_checkpoint)
      m += "the last good state (t = " + fmt_t(ck_time) + ", step " + std::to_string(ck_step) +
           ") is kept in " + ck_path.string();
    else
      m += "no good state was recorded before the failure";
    throw WatchdogError(m);
  };

  check_health();
  if (!opt.resume) guarded(output);
  const double run_wall0 = omp_get_wtime();
  const long first_step = sim.steps();
  long next_ck_step = next_checkpoint_step(sim.steps());
  // Test hook of the end-to-end watchdog test (tests/reliability): AEROFRAC_TEST_NAN_AT_STEP=N
  // puts a NaN into one grain's velocity after step N, a run gone unstable on demand.
  const char* nan_env = std::getenv("AEROFRAC_TEST_NAN_AT_STEP");
  const long nan_step = nan_env ? std::atol(nan_env) : -1;
  // run.stop_after_tip_stall: the run ends at the output where Y_t has not grown by more than a
  // mean grain diameter for that long (the fingers have stopped); run.end_time stays a ceiling.
  // Checked at outputs, where Y_t is measured; a resumed run that had stalled ends at once.
  const double stall = scene.run.stop_after_tip_stall;
  auto tip_stalled = [&] {
    // Half a step of slack: output times sit on whole steps, within dt / 2 of the asked time.
    return stall > 0.0 && sim.time() - ls.stall_since >= stall - 0.5 * info.dt;
  };
  // Only at an output: a checkpoint between outputs (a signal) must go on to the next one, as
  // the uninterrupted run does.
  bool stalled = ls.last_output_step == sim.steps() && tip_stalled();
  while (!stalled && sim.steps() < total_steps) {
    // Gas windows end at outputs, not at the end: an end off the output grid with
    // gas.update_interval > 1 leaves the gas up to that many steps ahead in its last row, so that
    // extending run.end_time continues bit for bit as a longer run would.
    sim.set_gas_sync_step(ls.next_output);
    sim.step();
    if (sim.steps() == nan_step && sim.grains().store().size() > 0)
      sim.grains().store().vx[0] = NAN;
    if (sim.steps() >= ls.next_output) {
      check_health(false), output_now(), remember_good();
      if ((stalled = tip_stalled())) break;
    }
    bool want = false;
    if (next_ck_step >= 0 && sim.steps() >= next_ck_step) {
      want = true;
      next_ck_step = next_checkpoint_step(sim.steps());
    }
    if (ck_wall_s > 0.0 && omp_get_wtime() - last_checkpoint_wall >= ck_wall_s) want = true;
    const int sig = g_stop_signal;
    if (sig) want = true;
    // The last step's checkpoint is written after the loop, before the forced end output.
    if (want && sim.steps() < total_steps) check_health(), guarded([&] { checkpoint(false); });
    if (sig && sim.steps() < total_steps) {
      if (tty) std::fprintf(stderr, "\n");
      std::fprintf(
          stderr,
          "aerofrac: %s: stopped at t = %.6g s (step %ld of %ld); checkpoint written to %s; "
          "continue with `aerofrac run --resume %s`\n",
          signal_name(sig), sim.time(), sim.steps(), total_steps, ck_path.c_str(),
          opt.out_dir.c_str());
      res.stop_signal = sig;
      res.steps = sim.steps();
      res.sim_time = sim.time();
      res.state_hash = sim.state_hash();
      res.wall_s = wall_now();
      res.final_tip_y = ls.tip;
      return res;
    }
    if (tty) {
      const double now = omp_get_wtime();
      if (now - last_progress > 0.5) {
        last_progress = now;
        const double frac =
            static_cast<double>(sim.steps() - first_step) / std::max(1L, total_steps - first_step);
        const double eta = (now - run_wall0) * (1.0 - frac) / std::max(frac, 1e-9);
        std::fprintf(stderr, "\r  t = %.4g s  step %ld/%ld  %5.1f%%  ETA %.0f s   ", sim.time(),
                     sim.steps(), total_steps,
                     100.0 * static_cast<double>(sim.steps()) / total_steps, eta);
      }
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  // The end: a checkpoint of the state an uninterrupted longer run would also have here (so that
  // `--resume RUN --set run.end_time=...` can extend the run), then the end's own output when
  // the end is not an output time.
  check_health();
  guarded([&] { checkpoint(true); });
  if (ls.last_output_step != sim.steps()) output_now();
  const double wall = wall_now();
  const double run_wall = omp_get_wtime() - run_wall0;

  res.steps = sim.steps();
  res.sim_time = sim.time();
  res.wall_s = wall;
  res.state_hash = sim.state_hash();
  res.final_tip_y = ls.tip;
  res.stop_reason = stalled ? "tip_stall" : "end_time";
  const StepTimers& tm = sim.timers();
  const long session_steps = res.steps - first_step;
  const double gsps = sim.grains_move() && run_wall > 0.0
                          ? info.grains * static_cast<double>(session_steps) / run_wall
                          : 0.0;
  std::string js = fmt::format(
      "{{\n  \"steps\": {},\n  \"sim_time_s\": {:.9g},\n  \"wall_s\": {:.3f},\n"
      "  \"step_wall_s\": {:.3f},\n  \"grain_steps_per_s\": {:.4g},\n  \"threads\": {},\n"
      "  \"state_hash\": \"{}\",\n  \"gas_hash\": \"{}\",\n  \"grains\": {},\n  \"dt\": {:.6g},\n"
      "  \"contact_time\": {:.6g},\n  \"stiffness\": {:.6g},\n  \"final_tip_y\": {:.6g},\n"
      "  \"resumed_from_step\": {},\n  \"wall_s_earlier_sessions\": {:.3f},\n"
      "  \"stop\": {{\"reason\": \"{}\", \"time_s\": {:.9g}, \"tip_last_grew_at_s\": {:.9g}}},\n"
      "  \"kernel_width\": {:.9g},\n"
      "  \"packing\": {{\"area_fraction\": {:.6f}, \"rho_s_mean\": {:.6f}, "
      "\"worst_overlap_rel\": {:.4g}, \"rho_s_fluctuation\": {:.4g}, "
      "\"rho_s_fluctuation_interior\": {:.4g}, \"iterations\": {}}},\n"
      "  \"grid\": {{\"nx\": {}, \"ny\": {}, \"dx\": {:.9g}, \"dy\": {:.9g}, \"origin\": [0.0, "
      "0.0]}},\n"
      "  \"timers_s\": {{\"neighbors\": {:.3f}, \"contacts\": {:.3f}, \"deposit\": {:.3f}, "
      "\"gas\": {:.3f}, \"interpolation\": {:.3f}, \"integration_and_plate_friction\": {:.3f}}},\n"
      "  \"sleeping_skipped_fraction\": {:.4g}\n}}\n",
      res.steps, res.sim_time, wall, run_wall, gsps, max_threads(), Hasher::to_hex(res.state_hash),
      Hasher::to_hex(sim.gas_hash()), info.grains, info.dt, info.contact_time, info.stiffness,
      ls.tip, res.resumed_from_step, wall_before, res.stop_reason, res.sim_time, ls.stall_since,
      info.kernel_width, info.packing.area_fraction, info.rho_s_mean,
      info.packing.worst_overlap_rel, info.rho_s_fluctuation, info.rho_s_fluctuation_interior,
      info.packing.iterations, info.nx, info.ny, info.dx, info.dy, tm.neighbors, tm.contacts,
      tm.deposit, tm.gas, tm.interpolation, tm.integration,
      // Of this session's grain-steps, the share whose contact force sleeping kept.
      sim.grains().evaluated() > 0
          ? static_cast<double>(sim.grains().skipped()) / sim.grains().evaluated()
          : 0.0);
  guarded([&] { write_file_atomic(opt.out_dir / "summary.json", js); });
  if (g_stop_signal) {
    // Stopped during the end's output: the run is complete; only the movies are left out.
    res.stop_signal = g_stop_signal;
    std::fprintf(stderr, "aerofrac: %s: the run is complete (t = %.6g s); movies not encoded\n",
                 signal_name(res.stop_signal), sim.time());
    return res;
  }
  // A movie that fails (bad frames, a target that is not a regular file, ffmpeg) is said by
  // encode_movies_checked; the run is complete, and its command reports the movie's failure.
  if (frames && scene.render.movie) {
    const render::MovieOutcome m =
        render::encode_movies_checked(opt.out_dir, scene.render.movie_fps, std::cerr);
    res.movie_failed = !m.stop_signal && m.exit_code() != 0;
  }
  if (!opt.quiet)
    std::printf(
        "aerofrac: %ld steps to t = %.4g s in %.1f s (%.3g grain-steps/s), state_hash %s, "
        "tip %.3g m -> %s\n",
        res.steps, res.sim_time, wall, gsps, Hasher::to_hex(res.state_hash).c_str(), ls.tip,
        opt.out_dir.c_str());
  return res;
}

}  // namespace af::app
