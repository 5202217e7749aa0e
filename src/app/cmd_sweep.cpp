// `aerofrac sweep SWEEP.toml [--jobs N] [--threads N] [--out DIR]`: a set of scenes, each over the
// points of a grid of scene keys (and explicit points) and a list of seeds, with the sweep's
// overrides (cell size, end time, any scene key), run one after another or N at a time into
// DIR/<name>/, resumable, then the paper's figures of all runs into DIR/figures/.
//
// The sweep file's format (sweep/sweep_file.hpp), its plan of runs (sweep/sweep_plan.hpp) and
// what each run folder's state means (sweep/run_state.hpp) are library code; this file parses
// the command line and calls. Each run folder is locked (RUN/.lock) by its run from before it
// is cleared to the end. Each run is another aerofrac process, `aerofrac sweep FILE --only NAME`
// (sweep/run_pool.hpp: logs, signals), so one run's crash does not end the sweep; SIGINT/SIGTERM
// to the sweep stop every running run at a checkpoint.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "setup/setup.hpp"

#include "analysis/run_summary.hpp"
#include "app/commands.hpp"
#include "app/report_error.hpp"
#include "app/run_loop.hpp"
#include "core/parallel.hpp"
#include "core/process.hpp"
#include "figures/make_figures.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "run/preflight.hpp"
#include "run/start_grains.hpp"
#include "scene/presets.hpp"
#include "scene/scene_keys.hpp"
#include "scene/scene_parser.hpp"
#include "sweep/run_pool.hpp"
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
  for (const PlannedRun& r : p.runs)
    if (r.name == name) {
      p.runs = {r};
      return;
    }
  p.runs.clear();
}

// One run of the sweep in this process, with the sweep's own rules (a finished run is left
// alone, a stopped one resumes, the folder's lock against a second writer), its output on this
// process's stdout and stderr: a workflow job. Exit codes as a sweep's child: 0, 1, 2, 128 + sig.
int run_only(const Plan& p, const std::string& name, int threads) {
  sweep::follow_pool_parent();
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
  // One run (a workflow's job, a run of the pool): only its folder is looked at.
  if (!a.only.empty()) restrict_to(p, a.only);
  for (const PlannedRun& r : p.runs) p.states.push_back(sweep::inspect(r));
  if (!a.plan && a.only.empty()) report_plan(p);  // --plan's stdout is the JSON alone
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
  // Each run is this aerofrac again, on the same sweep file with the same choices, `--only` it.
  sweep::PoolOptions pool;
  pool.out = p.out;
  pool.jobs = p.jobs;
  pool.program = this_program();
  pool.args = {"sweep", a.file, "--out", p.out.string(), "--threads", std::to_string(p.threads)};
  if (!a.preset.empty()) pool.args.insert(pool.args.end(), {"--preset", a.preset});
  if (a.restart) pool.args.push_back("--restart");
  const int rc = sweep::run_pool(p.runs, p.states, pool);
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
