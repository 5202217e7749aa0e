#include <cstdio>
#include <new>
#include <optional>

#include "app/commands.hpp"
#include "app/report_error.hpp"
#include "app/run_loop.hpp"
#include "core/parallel.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "render/frame_series.hpp"
#include "run/start_grains.hpp"
#include "scene/presets.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {
namespace {

struct RunArgs {
  std::string scene;
  std::vector<std::string> sets;
  std::string out;
  int threads = 0;
  bool dump_fields = false;
  bool restart = false;
  std::string resume;
  std::string preset;
  std::string from;
  std::string progress = "thermo";
  bool quiet = false;
};

void add_run_options(CLI::App* cmd, RunArgs& a) {
  cmd->add_option("scene", a.scene, "Scene file (TOML)");
  cmd->add_option("--set", a.sets, "Override a scene key: --set gas.injection_pressure=1e5")
      ->take_all();
  cmd->add_option("--out", a.out, "Run folder (default runs/<scene name>)");
  cmd->add_option("--threads", a.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, af::kMaxThreads));
  cmd->add_flag("--dump-fields", a.dump_fields, "Write fields/*.npy at every output time");
  cmd->add_option("--progress", a.progress,
                  "What the console shows: thermo (a row per output on stdout: t, step, Y_t, "
                  "p_max, KE, grain-steps/s, ETA; on a terminal also a progress line), line (the "
                  "progress line alone) or off; RUN/log.txt gets the rows whatever is chosen")
      ->check(CLI::IsMember({"thermo", "line", "off"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", a.quiet,
                "Nothing on stdout and no progress line (warnings and errors still on stderr; "
                "RUN/log.txt as always)");
  cmd->add_option("--preset", a.preset,
                  "Speed/accuracy preset, applied after SCENE and before --set:\n" + preset_help())
      ->check(CLI::IsMember(preset_names()));
  cmd->add_flag("--restart", a.restart,
                "Start the run over in a folder whose checkpoint.bin is of an interrupted run or "
                "cannot be read (it is removed); without it such a checkpoint is never "
                "overwritten");
  cmd->add_option("--from", a.from,
                  "Start from the grains of FILE instead of the generated packing (grains.from): "
                  "a LAMMPS data file (atom_style sphere), a CSV of x, y, radius (optional id, vx, "
                  "vy), a grain dump (.afg), or another run's checkpoint.bin or run folder (a new "
                  "run, not a resume: any key may change); SI units, the cell is the scene's");
  cmd->add_option("--resume", a.resume,
                  "Continue the run in folder RUN from RUN/checkpoint.bin, with the scene of "
                  "RUN/scene.toml (no SCENE or --out; --set may change only " +
                      run::resume_changeable_text() + ")");
}

// The scene the run's options name (a resume's own scene.toml), checked against the options a
// resume refuses; a new run's start file is read here, once, into `start_file`. Throws
// SceneError.
SceneDef scene_of(const RunArgs& a, run::StartFile& start_file) {
  const bool resume = !a.resume.empty();
  std::optional<std::filesystem::path> file;
  if (resume) {
    if (!a.scene.empty())
      throw SceneError("--resume " + a.resume + " takes the scene from " + a.resume +
                       "/scene.toml: give no SCENE file (" + a.scene + ")");
    if (!a.out.empty())
      throw SceneError("--resume " + a.resume + " continues in its own folder: give no --out (" +
                       a.out + ")");
    if (a.restart)
      throw SceneError("--resume " + a.resume +
                       " with --restart: give one (--restart starts the run over)");
    if (!a.from.empty())
      throw SceneError("--resume " + a.resume + " with --from " + a.from +
                       ": a resume continues from its checkpoint (to branch a new run from "
                       "it, give --from " +
                       a.resume + " --out NEW)");
    for (const auto& kv : a.sets) {
      const std::string key = kv.substr(0, kv.find('='));
      if (!resume_may_change(key))
        throw SceneError("--set " + clip_for_message(kv) + ": with --resume only " +
                         run::resume_changeable_text() +
                         " may change (the rest of the scene is the run's own, " + a.resume +
                         "/scene.toml)");
    }
    const std::filesystem::path st = std::filesystem::path(a.resume) / "scene.toml";
    if (!std::filesystem::is_directory(a.resume))
      throw SceneError("--resume " + a.resume + ": no such run folder");
    if (!std::filesystem::exists(st))
      throw SceneError("--resume " + a.resume + ": not a run folder (no scene.toml)");
    file = st;
  } else if (!a.scene.empty()) {
    file = a.scene;
  }
  std::vector<std::string> sets;
  if (!a.preset.empty()) {
    if (resume)
      throw SceneError("--preset " + a.preset + " with --resume: the run keeps its own scene");
    sets = preset_overrides(a.preset);
  }
  sets.insert(sets.end(), a.sets.begin(), a.sets.end());
  if (!a.from.empty()) {
    for (const auto& kv : a.sets)
      if (kv.starts_with("grains.from="))
        throw SceneError("--from " + a.from + " with --set " + clip_for_message(kv) + ": give one");
    sets.push_back("grains.from=" + a.from);
  }
  SceneDef scene = load_scene(file, sets);
  if (!resume) start_file = run::resolve_start_file(scene);
  return scene;
}

RunOptions options_of(const RunArgs& a, const run::StartFile& start_file) {
  const bool resume = !a.resume.empty();
  RunOptions opt;
  opt.out_dir = resume ? std::filesystem::path(a.resume)
                : a.out.empty()
                    ? std::filesystem::path("runs") /
                          (a.scene.empty() ? std::string("default")
                                           : std::filesystem::path(a.scene).stem().string())
                    : std::filesystem::path(a.out);
  opt.threads = a.threads;
  opt.dump_fields = a.dump_fields;
  opt.progress = a.progress == "off"    ? run::Progress::off
                 : a.progress == "line" ? run::Progress::line
                                        : run::Progress::thermo;
  opt.quiet = a.quiet;
  opt.resume = resume;
  opt.start_file = &start_file;
  opt.restart = a.restart;
  opt.on_step = test_hook_from_environment();
  return opt;
}

// The run, and its exit code: 128 + a stopping signal, 1 when only the movies failed.
int run_and_report(const SceneDef& scene, const RunOptions& opt) {
  int exit_code = 0;
  try {
    const RunResult r = run_scene(scene, opt);
    // Stopped by a signal after writing a checkpoint, or while encoding the movies (which
    // then are not written): the shell's convention, 128 + signal.
    const int sig = r.stop_signal ? r.stop_signal : render::last_movie_stop_signal();
    exit_code = sig ? 128 + sig : 0;
    if (!sig && r.movie_failed) {
      // Not 0: a run asked for movies and has none. Not a failed run either: say so.
      std::fprintf(stderr,
                   "aerofrac: the run itself is complete (%s: summary.json, metrics.csv, frames, "
                   "checkpoint.bin); only its movies failed (see above): once the cause is "
                   "fixed, encode them with `aerofrac movie %s --fps %g`\n",
                   opt.out_dir.c_str(), opt.out_dir.c_str(), scene.render.movie_fps);
      exit_code = 1;
    }
  } catch (...) {
    // Out of memory: the preflight's estimate passed, but the machine (or ulimit -v) gave no
    // more later.
    exit_code = report_error("aerofrac", "cannot resume: ", [&] {
      return "out of memory: the machine gave this run no more; a checkpoint written before (" +
             (opt.out_dir / "checkpoint.bin").string() +
             ") is intact: free memory and continue with `aerofrac run --resume " +
             opt.out_dir.string() + "`";
    });
  }
  return exit_code;
}

}  // namespace

void register_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run a scene (the built-in default scene without SCENE)");
  auto args = std::make_shared<RunArgs>();
  add_run_options(cmd, *args);
  cmd->callback([args, &exit_code] {
    run::StartFile start_file;  // read once: resolving the scene and starting the run
    SceneDef scene;
    try {
      scene = scene_of(*args, start_file);
    } catch (const SceneError& e) {
      std::fprintf(stderr, "aerofrac: %s\n", e.what());
      exit_code = 2;
      return;
    }
    exit_code = run_and_report(scene, options_of(*args, start_file));
  });

  auto* keys =
      app.add_subcommand("keys", "Print every scene key with its default, unit and meaning");
  keys->callback([&exit_code] {
    std::fputs(scene_keys_markdown().c_str(), stdout);
    exit_code = 0;
  });
}

}  // namespace af::app
