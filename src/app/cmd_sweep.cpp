// `aerofrac sweep SWEEP.toml [--jobs N] [--threads N] [--out DIR]`: a set of scenes, each over the
// points of a grid of scene keys (and explicit points) and a list of seeds, with the sweep's
// overrides (cell size, end time, any scene key), run one after another or N at a time into
// DIR/<name>/, resumable, then the paper's figures of all runs into DIR/figures/.
//
// The sweep file's format (sweep/sweep_file.hpp), its plan of runs (sweep/sweep_plan.hpp) and
// what each run folder's state means (sweep/run_state.hpp) are library code; this file parses
// the command line and launches the runs. Each run folder is locked (RUN/.lock) by its run from
// before it is cleared to the end. Each run is a child process (fork) calling run_scene, so one
// run's crash does not end the sweep; SIGINT/SIGTERM to the sweep stop every running run at a
// checkpoint.
#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "setup/setup.hpp"

#include "analysis/run_summary.hpp"
#include "app/commands.hpp"
#include "app/report_error.hpp"
#include "app/run_loop.hpp"
#include "core/parallel.hpp"
#include "core/signal_guard.hpp"
#include "figures/make_figures.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "run/preflight.hpp"
#include "run/start_grains.hpp"
#include "scene/presets.hpp"
#include "scene/scene_keys.hpp"
#include "scene/scene_parser.hpp"
#include "sweep/run_state.hpp"
#include "sweep/sweep_file.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_report.hpp"

namespace af::app {

namespace {

namespace fs = std::filesystem;
using sweep::PlannedRun;
using sweep::RunState;

void say(const std::string& line) {
  std::fputs(("aerofrac sweep: " + line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

// Runs `r` in this (child) process; returns its exit code.
int run_child(const PlannedRun& r, int threads, RunState state) {
  const bool resume = sweep::resumes(state);
  try {
    std::optional<RunFolderLock> lock;
    for (const std::string& f : sweep::prepare_folder(r, state, lock))
      std::printf("aerofrac sweep: %s: left %s (not a file a run writes)\n", r.name.c_str(),
                  f.c_str());
    RunOptions opt;
    opt.out_dir = r.dir;
    opt.threads = threads;
    // The run's log lines (each output, and every minute between) go to its log file.
    opt.progress = run::Progress::thermo;
    opt.resume = resume;
    std::printf("aerofrac sweep: %s from %s, %d threads%s\n", r.name.c_str(),
                r.scene_file.empty() ? "the built-in scene" : r.scene_file.c_str(), threads,
                resume ? ", resuming from its checkpoint" : "");
    std::fflush(stdout);
    // A checkpoint that cannot be resumed is not started over here (nothing is deleted that
    // the sweep did not look at): the run fails with the reason, exit 2.
    const RunResult res = run_scene(r.scene, opt);
    if (res.stop_signal) return 128 + res.stop_signal;
    if (res.movie_failed) {
      std::fprintf(stderr,
                   "aerofrac: the run itself is complete; only its movies failed (see above): "
                   "encode them with `aerofrac movie %s --fps %g`\n",
                   r.dir.c_str(), r.scene.render.movie_fps);
      return 1;
    }
    return 0;
  } catch (...) {
    return report_error("aerofrac", "cannot resume: ");
  }
}

// The child: run_scene into the run folder (continued from its checkpoint when it resumes),
// stdout and stderr into the log. Exits 0, 1 (failed), 2 (refused) or 128 + signal (stopped by
// the sweep, checkpoint written). Never returns.
[[noreturn]] void child_run(const PlannedRun& r, const fs::path& log, int threads, RunState state,
                            pid_t parent) {
  // Its own process group: a terminal's Ctrl-C reaches the sweep only, which then sends each run
  // one SIGTERM (the run loop takes a second signal as "stop at once, no checkpoint").
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(1);
  // Never through a link: a planted logs/NAME.log must not send the run's output elsewhere.
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::close(fd);
  } else {
    std::fprintf(stderr, "aerofrac sweep: %s: cannot open the log (%s); the run's output follows\n",
                 log.c_str(), std::strerror(errno));
  }
  const int rc = run_child(r, threads, state);
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(rc);
}

std::string last_line(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::string line;
  for (std::string l; std::getline(f, l);)
    if (!l.empty()) line = l;
  return line;
}

// SIGINT/SIGTERM while the sweep runs (core/signal_guard.hpp, no SA_RESTART, so waitpid returns
// EINTR; a second signal stops the sweep at once): stop starting runs, send each running one
// SIGTERM (it writes a checkpoint and stops), wait for them.

struct SweepArgs {
  std::string file;
  std::string out;
  int jobs = 1;
  int threads = 0;
  bool dry_run = false;
  bool no_figures = false;
  bool restart = false;
  std::string gnuplot = "gnuplot";
  std::string preset;
  // For a workflow engine (workflow/Snakefile): print the plan, run one run, make one group's
  // figures, write sweep.csv. Each is one job of the workflow; --threads is then per run.
  bool plan = false;
  std::string only;
  std::string figures_only;
  bool summary = false;
};

// The runs of a sweep, with the state of each run folder.
struct Plan {
  sweep::SweepDef def;
  std::vector<PlannedRun> runs;
  std::vector<RunState> states;
  fs::path out;
  int jobs = 1, threads = 1;
};

void report_plan(const Plan& p) {
  std::map<RunState, int> count;
  for (RunState s : p.states) ++count[s];
  const std::size_t n_scenes = p.def.scenes.size();
  const std::size_t n_seeds = std::max<std::size_t>(1, p.def.seeds.size());
  const std::size_t n_points = p.def.points.size();
  const std::string points =
      n_points ? fmt::format(" x {} point{}", n_points, n_points == 1 ? "" : "s") : "";
  say(
      fmt::format("{} runs into {} ({} scene{}{} x {} seed{}): {} finished, {} to resume, {} to "
                  "extend, {} to restart, {} of another scene, {} new, {} with an unreadable "
                  "checkpoint; {} at a "
                  "time, {} thread{} each",
                  p.runs.size(), p.out.string(), n_scenes, n_scenes == 1 ? "" : "s", points,
                  n_seeds, n_seeds == 1 ? "" : "s", count[RunState::finished],
                  count[RunState::resume], count[RunState::extend], count[RunState::restart],
                  count[RunState::changed], count[RunState::fresh], count[RunState::unreadable],
                  p.jobs, p.threads, p.threads == 1 ? "" : "s"));
}

// Runs the plan's unfinished runs, `jobs` at a time, each a child process; stops them at a
// checkpoint on SIGINT/SIGTERM.
class RunPool {
 public:
  explicit RunPool(const Plan& p) : p_(p) {
    for (std::size_t i = 0; i < p.runs.size(); ++i) {
      if (p.states[i] == RunState::finished) {
        say(fmt::format("{}: finished before (summary.json, same scene): skipped", p.runs[i].name));
        continue;
      }
      todo_.push_back(i);
    }
    to_run_ = todo_.size();
  }
  // The sweep's exit code: 0, 1 (a run failed or was stopped from outside), 128 + signal.
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  void check_signal();
  void start_more();
  bool wait_one();  // false: nothing more to wait for
  void finished(std::size_t i, int status, double wall);
  fs::path log_of(std::size_t i) const { return p_.out / "logs" / (p_.runs[i].name + ".log"); }

  const Plan& p_;
  std::deque<std::size_t> todo_;
  std::size_t to_run_ = 0;
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running_;
  int failed_ = 0, stopped_ = 0, done_now_ = 0, started_ = 0;
  const pid_t self_ = ::getpid();
  int stop_signal_ = 0;
  const SignalGuard* signals_ = nullptr;  // while run() runs
  bool forwarded_ = false;
  Clock::time_point stop_at_;
};

int RunPool::run() {
  const auto sweep_start = Clock::now();
  {
    SignalGuard signals;
    signals_ = &signals;
    while (!todo_.empty() || !running_.empty()) {
      check_signal();
      start_more();
      if (running_.empty() || !wait_one()) break;
    }
    signals_ = nullptr;
  }
  const double sweep_wall = std::chrono::duration<double>(Clock::now() - sweep_start).count();
  say(fmt::format("{} run{} done now, {} skipped, {} stopped, {} failed; {:.0f} s", done_now_,
                  done_now_ == 1 ? "" : "s", p_.runs.size() - to_run_, stopped_, failed_,
                  sweep_wall));
  if (stop_signal_) return 128 + stop_signal_;
  // A run stopped from outside (its own SIGTERM) is unfinished too: the next sweep resumes it.
  return failed_ || stopped_ ? 1 : 0;
}

void RunPool::check_signal() {
  if (signals_ && signals_->signal() && !stop_signal_) {
    stop_signal_ = signals_->signal();
    stop_at_ = Clock::now();
    say(fmt::format(
        "{}: stopping; each running run writes a checkpoint (the next sweep resumes it)",
        stop_signal_ == SIGINT ? "SIGINT" : "SIGTERM"));
    todo_.clear();
  }
  // The runs get their SIGTERM after a grace time: a signal sent to every aerofrac process
  // (kill by name) has reached them already, and the run loop takes a second one as "stop
  // at once, without a checkpoint".
  constexpr auto kForwardDelay = std::chrono::seconds(3);
  if (stop_signal_ && !forwarded_ && Clock::now() - stop_at_ >= kForwardDelay) {
    for (const auto& [pid, run] : running_) ::kill(pid, SIGTERM);
    forwarded_ = true;
  }
}

void RunPool::start_more() {
  while (!stop_signal_ && static_cast<int>(running_.size()) < p_.jobs && !todo_.empty()) {
    const std::size_t i = todo_.front();
    todo_.pop_front();
    const PlannedRun& r = p_.runs[i];
    const fs::path log = log_of(i);
    // A fresh log for a fresh run; a resumed run's log goes on.
    std::error_code ec;
    if (!sweep::resumes(p_.states[i])) fs::remove(log, ec);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      std::fprintf(stderr, "aerofrac sweep: fork failed for %s\n", r.name.c_str());
      ++failed_;
      continue;
    }
    if (pid == 0) child_run(r, log, p_.threads, p_.states[i], self_);
    ::setpgid(pid, pid);  // also here, so that a signal sent right away finds the group
    running_[pid] = {i, Clock::now()};
    ++started_;
    say(fmt::format("{}: {} -> started, pid {} ({} of {}; log {})", r.name,
                    sweep::state_text(p_.states[i]), pid, started_, to_run_, log.string()));
  }
}

bool RunPool::wait_one() {
  int status = 0;
  // Blocks until a run ends, except while a stop waits for its grace time to pass.
  const bool waiting = stop_signal_ && !forwarded_;
  const pid_t pid = ::waitpid(-1, &status, waiting ? WNOHANG : 0);
  if (pid == 0) {
    ::usleep(100000);
    return true;
  }
  if (pid < 0) return errno == EINTR;
  auto it = running_.find(pid);
  if (it == running_.end()) return true;
  const auto [i, t0] = it->second;
  running_.erase(it);
  finished(i, status, std::chrono::duration<double>(Clock::now() - t0).count());
  return true;
}

void RunPool::finished(std::size_t i, int status, double wall) {
  const std::string& name = p_.runs[i].name;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::error_code ec;
  if (code == 0 && fs::exists(p_.runs[i].dir / "summary.json", ec)) {
    ++done_now_;
    say(fmt::format("{}: done in {:.0f} s", name, wall));
  } else if (code == 128 + SIGTERM || code == 128 + SIGINT) {
    ++stopped_;
    say(fmt::format("{}: stopped after {:.0f} s, checkpoint written: {}", name, wall,
                    last_line(log_of(i))));
  } else {
    ++failed_;
    const std::string why = WIFSIGNALED(status)
                                ? fmt::format("killed by signal {}", WTERMSIG(status))
                                : fmt::format("exit {}", code);
    say(fmt::format("{}: FAILED ({}) after {:.0f} s: {}", name, why, wall, last_line(log_of(i))));
  }
}

// The figures of every finished run into OUT/figures, as `aerofrac figures` with the sweep
// file's [figures] keys makes them; the line said names that command. Returns its exit code.
int sweep_figures(const Plan& p, const std::string& gnuplot) {
  figures::FiguresRequest req;
  std::error_code ec;
  for (const PlannedRun& r : p.runs)
    if (fs::exists(r.dir / "summary.json", ec)) req.runs.push_back(r.dir);
  if (req.runs.empty()) {
    say("no finished runs, no figures");
    return 0;
  }
  req.out_dir = p.out / "figures";
  req.gnuplot = gnuplot;
  const sweep::FigureKeys& k = p.def.figures;
  req.montage_times = k.montage_times;
  std::string shown = "aerofrac figures";
  for (const fs::path& d : req.runs) shown += " " + d.string();
  shown += " --out " + req.out_dir.string() + " --gnuplot " + gnuplot;
  req.window = k.window();
  for (auto [value, option] : {std::pair{k.fit_t_min, "--fit-t-min"},
                               {k.fit_t_max, "--fit-t-max"},
                               {k.fit_y_max, "--fit-y-max"},
                               {k.fit_stall, "--fit-stall"}})
    if (value) shown += fmt::format(" {} {}", option, *value);
  if (!k.montage_times.empty())
    shown += fmt::format(" --montage-times {}", fmt::join(k.montage_times, ","));
  say("figures: " + shown);
  req.key_units = scene_key_units();
  const int rc = figures::make_figures(req, std::cerr);
  say(rc ? fmt::format("figures failed (exit {})", rc) : "figures in " + req.out_dir.string());
  return rc;
}

// Keeps only the run called `name` (nothing when the sweep has none: run_only says so).
void restrict_to(Plan& p, const std::string& name) {
  for (std::size_t i = 0; i < p.runs.size(); ++i)
    if (p.runs[i].name == name) {
      p.runs = {p.runs[i]};
      p.states = {p.states[i]};
      return;
    }
  p.runs.clear();
  p.states.clear();
}

// One run of the sweep in this process, with the sweep's own rules (a finished run is left
// alone, a stopped one resumes, the folder's lock against a second writer), its output on this
// process's stdout and stderr: a workflow job. Exit codes as a sweep's child: 0, 1, 2, 128 + sig.
int run_only(const Plan& p, const std::string& name, int threads) {
  if (p.runs.empty()) {
    std::fprintf(stderr,
                 "aerofrac sweep: --only %s: no run of that name in this sweep (see --plan)\n",
                 name.c_str());
    return 2;
  }
  const PlannedRun& r = p.runs.front();
  if (p.states.front() == RunState::finished) {
    say(fmt::format("{}: finished before (summary.json, same scene): nothing to do", r.name));
    return 0;
  }
  say(fmt::format("{}: {}", r.name, sweep::state_text(p.states.front())));
  return run_child(r, threads, p.states.front());
}

// OUT/sweep.csv from the plan and each run's summary.json (empty columns for unfinished runs).
int write_sweep_csv(const Plan& p) {
  std::vector<std::optional<analysis::RunSummary>> summaries;
  for (const PlannedRun& r : p.runs) summaries.push_back(analysis::read_summary(r.dir, nullptr));
  const fs::path csv = p.out / "sweep.csv";
  try {
    write_file_atomic(csv, sweep::sweep_csv(p.runs, summaries));
  } catch (const IoError&) {
    return report_error("aerofrac sweep");
  }
  say("summary: " + csv.string());
  return 0;
}

int run_sweep(const SweepArgs& a) {
  Plan p;
  p.out = a.out.empty() ? fs::path("runs") / fs::path(a.file).stem() : fs::path(a.out);
  try {
    p.def = sweep::parse_sweep(a.file);
    // Each run's scene as `run` completes it: the start file's kind and hash (grains.from) are
    // part of the scene, so that a changed file is a changed run.
    p.runs = sweep::plan_runs(p.def, p.out, a.preset, [](SceneDef& s) {
      run::resolve_start_file(s);
      check_output_count(s);
    });
  } catch (const sweep::SweepError&) {
    return report_error("aerofrac sweep");
  }
  const int total_threads = a.threads > 0 ? a.threads : max_threads();
  p.jobs = std::max(1, std::min<int>(a.jobs, static_cast<int>(p.runs.size())));
  p.threads = std::max(1, total_threads / p.jobs);
  for (const PlannedRun& r : p.runs) p.states.push_back(sweep::inspect(r));
  if (!a.plan) report_plan(p);  // --plan's stdout is the JSON alone
  if (!a.only.empty()) restrict_to(p, a.only);
  if (auto why = sweep::refusal(p.runs, p.states, a.restart)) {
    std::fprintf(stderr, "aerofrac sweep: %s\n", why->c_str());
    return 2;
  }
  if (a.plan) {
    std::vector<sweep::RunResources> res;
    for (const PlannedRun& r : p.runs) {
      const SceneSetup setup = resolve_scene(r.scene);
      res.push_back(
          sweep::estimate_resources(setup, total_threads, run::estimate_memory(setup).resident()));
    }
    std::fputs(sweep::plan_json(p.def, p.out, p.runs, p.states, res).c_str(), stdout);
    return 0;
  }
  if (a.summary) return write_sweep_csv(p);
  if (!a.figures_only.empty()) {
    if (a.figures_only != "all") {
      std::fprintf(stderr,
                   "aerofrac sweep: --figures-only %s: this sweep has one figure group, all\n",
                   a.figures_only.c_str());
      return 2;
    }
    return sweep_figures(p, a.gnuplot) ? 1 : 0;
  }
  if (!a.only.empty()) return run_only(p, a.only, total_threads);
  if (a.dry_run) {
    for (std::size_t i = 0; i < p.runs.size(); ++i)
      say(fmt::format(
          "{}: {} ({})", p.runs[i].name, sweep::state_text(p.states[i]),
          p.runs[i].scene_file.empty() ? "the built-in scene" : p.runs[i].scene_file.string()));
    return 0;
  }
  std::error_code ec;
  fs::create_directories(p.out / "logs", ec);
  if (ec) {
    std::fprintf(stderr, "aerofrac sweep: cannot create %s: %s\n", (p.out / "logs").c_str(),
                 ec.message().c_str());
    return 1;
  }
  const int rc = RunPool(p).run();
  if (rc > 1 || a.no_figures) return rc;
  const int fig_rc = sweep_figures(p, a.gnuplot);
  return rc ? rc : fig_rc ? 1 : 0;
}

}  // namespace

void register_sweep_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a sweep file's scenes over its grid points and seeds into DIR/<name>/, skipping "
      "finished runs and restarting unfinished ones, then the paper's figures of all runs into "
      "DIR/figures/ (one curve per point, its seeds averaged)");
  cmd->footer(R"(The sweep file (TOML; every key optional; paths relative to the file):
  scenes = ["../paper/PI50kPa.toml", ...]  scene files (default: with [grid] or [[points]] the
                                 built-in scene, without them the six of configs/paper/)
  cell = 0.025                   m: cell.width and cell.length (or width = ..., length = ...)
  end_time = 0.0025              s: run.end_time
  output_interval = 1.25e-4      s: run.output_interval
  seeds = 3                      seeds 1, 2, 3 (or a list: seeds = [1, 7]): run.seed
  set = ["render.movie=false"]   any scene key, as with `aerofrac run --set`
  [grid]                         any scene keys over lists; every combination is a point
  "gas.viscosity" = [0.018, 0.036]        (or [grid.gas] viscosity = [...])
  "gas.injection_pressure" = [1e5, 2e5]
  [[points]]                     explicit points, one table each, run after the grid's
  "gas.viscosity" = 1.8e-5
  [figures]                      montage_times = [5e-4, 1e-3], fit_t_min, fit_t_max,
                                 fit_y_max, fit_stall: the options of `aerofrac figures`
The runs are scenes x points x seeds, each into DIR/<name>: <scene>-s<seed> without varied keys,
else <scene>-<key>=<value>,...-s<seed> (the key after its section, the whole key where two
varied keys share that name; the built-in scene adds no <scene>; keys in name order), e.g.
injection_pressure=100000,viscosity=0.018-s1. A key may be set in one place only; run.seed is
`seeds`. Errors name FILE:LINE and the key. Example: configs/sweeps/grid-example.toml.
sweep.csv (--summary): per run its name, scene, seed, a column per varied key, P_I, cell, end
time, steps, stop time and reason, final Y_t, wall time and state hash.)");
  cmd->add_option("sweep", args->file, "Sweep file (TOML; see configs/sweeps/)")->required();
  cmd->add_option("--out", args->out, "Sweep folder (default runs/<sweep file name>)");
  cmd->add_option("--jobs", args->jobs, "Runs at a time")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  "OpenMP threads in all (default: all cores); each run gets threads / jobs")
      ->check(CLI::Range(1, af::kMaxThreads));
  cmd->add_option(
         "--preset", args->preset,
         "Speed/accuracy preset for every run, applied after each scene file and before the "
         "sweep file's keys (see `aerofrac run --help` and docs/guide/tradeoff.md)")
      ->check(CLI::IsMember(preset_names()));
  cmd->add_flag("--dry-run", args->dry_run, "Validate and say what would be run; run nothing");
  cmd->add_flag("--no-figures", args->no_figures, "Do not make the figures at the end");
  cmd->add_flag("--restart", args->restart,
                "Start over the runs whose checkpoint.bin cannot be read, and clear the folders "
                "that hold another scene's run (their files are removed); without it the sweep "
                "refuses them");
  cmd->add_option("--gnuplot", args->gnuplot,
                  "gnuplot program for the figures (empty: CSVs and scripts only)")
      ->capture_default_str();
  cmd->add_flag("--plan", args->plan,
                "Print the plan as JSON (runs, folders, states, figure groups, each run's "
                "estimated threads, memory and time) and exit: what workflow/Snakefile reads");
  cmd->add_option("--only", args->only,
                  "Run only the run of this name (as --plan names it), in this process, with the "
                  "sweep's rules (finished: left alone; stopped: resumed); --threads is its own");
  cmd->add_option("--figures-only", args->figures_only,
                  "Make only the figures of this group (as --plan names it: all) and exit");
  cmd->add_flag("--summary", args->summary,
                "Write OUT/sweep.csv (one row per run: parameters, steps, stop, final Y_t, wall "
                "time, state hash) and exit");
  cmd->callback([args, &exit_code] { exit_code = run_sweep(*args); });
}

}  // namespace af::app
