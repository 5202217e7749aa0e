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

void register_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run a scene (the built-in default scene without SCENE)");
  struct Args {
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
  auto args = std::make_shared<Args>();
  cmd->add_option("scene", args->scene, "Scene file (TOML)");
  cmd->add_option("--set", args->sets, "Override a scene key: --set gas.injection_pressure=1e5")
      ->take_all();
  cmd->add_option("--out", args->out, "Run folder (default runs/<scene name>)");
  cmd->add_option("--threads", args->threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, af::kMaxThreads));
  cmd->add_flag("--dump-fields", args->dump_fields, "Write fields/*.npy at every output time");
  cmd->add_option("--progress", args->progress,
                  "What the console shows: thermo (a row per output on stdout: t, step, Y_t, "
                  "p_max, KE, grain-steps/s, ETA; on a terminal also a progress line), line (the "
                  "progress line alone) or off; RUN/log.txt gets the rows whatever is chosen")
      ->check(CLI::IsMember({"thermo", "line", "off"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet,
                "Nothing on stdout and no progress line (warnings and errors still on stderr; "
                "RUN/log.txt as always)");
  cmd->add_option("--preset", args->preset,
                  "Speed/accuracy preset, applied after SCENE and before --set:\n" + preset_help())
      ->check(CLI::IsMember(preset_names()));
  cmd->add_flag("--restart", args->restart,
                "Start the run over in a folder whose checkpoint.bin is of an interrupted run or "
                "cannot be read (it is removed); without it such a checkpoint is never "
                "overwritten");
  cmd->add_option("--from", args->from,
                  "Start from the grains of FILE instead of the generated packing (grains.from): "
                  "a LAMMPS data file (atom_style sphere), a CSV of x, y, radius (optional id, vx, "
                  "vy), a grain dump (.afg), or another run's checkpoint.bin or run folder (a new "
                  "run, not a resume: any key may change); SI units, the cell is the scene's");
  cmd->add_option("--resume", args->resume,
                  "Continue the run in folder RUN from RUN/checkpoint.bin, with the scene of "
                  "RUN/scene.toml (no SCENE or --out; --set may change only " +
                      run::resume_changeable_text() + ")");
  cmd->callback([args, &exit_code] {
    SceneDef scene;
    run::StartFile start_file;  // read once: resolving the scene and starting the run
    const bool resume = !args->resume.empty();
    try {
      std::optional<std::filesystem::path> file;
      if (resume) {
        if (!args->scene.empty())
          throw SceneError("--resume " + args->resume + " takes the scene from " + args->resume +
                           "/scene.toml: give no SCENE file (" + args->scene + ")");
        if (!args->out.empty())
          throw SceneError("--resume " + args->resume +
                           " continues in its own folder: give no --out (" + args->out + ")");
        if (args->restart)
          throw SceneError("--resume " + args->resume +
                           " with --restart: give one (--restart starts the run over)");
        if (!args->from.empty())
          throw SceneError("--resume " + args->resume + " with --from " + args->from +
                           ": a resume continues from its checkpoint (to branch a new run from "
                           "it, give --from " +
                           args->resume + " --out NEW)");
        for (const auto& kv : args->sets) {
          const std::string key = kv.substr(0, kv.find('='));
          if (!resume_may_change(key))
            throw SceneError("--set " + clip_for_message(kv) + ": with --resume only " +
                             run::resume_changeable_text() +
                             " may change (the rest of the scene is the run's own, " +
                             args->resume + "/scene.toml)");
        }
        const std::filesystem::path st = std::filesystem::path(args->resume) / "scene.toml";
        if (!std::filesystem::is_directory(args->resume))
          throw SceneError("--resume " + args->resume + ": no such run folder");
        if (!std::filesystem::exists(st))
          throw SceneError("--resume " + args->resume + ": not a run folder (no scene.toml)");
        file = st;
      } else if (!args->scene.empty()) {
        file = args->scene;
      }
      std::vector<std::string> sets;
      if (!args->preset.empty()) {
        if (resume)
          throw SceneError("--preset " + args->preset +
                           " with --resume: the run keeps its own scene");
        sets = preset_overrides(args->preset);
      }
      sets.insert(sets.end(), args->sets.begin(), args->sets.end());
      if (!args->from.empty()) {
        for (const auto& kv : args->sets)
          if (kv.starts_with("grains.from="))
            throw SceneError("--from " + args->from + " with --set " + clip_for_message(kv) +
                             ": give one");
        sets.push_back("grains.from=" + args->from);
      }
      scene = load_scene(file, sets);
      if (!resume) start_file = run::resolve_start_file(scene);
    } catch (const SceneError& e) {
      std::fprintf(stderr, "aerofrac: %s\n", e.what());
      exit_code = 2;
      return;
    }
    RunOptions opt;
    opt.out_dir =
        resume ? std::filesystem::path(args->resume)
        : args->out.empty()
            ? std::filesystem::path("runs") /
                  (args->scene.empty() ? std::string("default")
                                       : std::filesystem::path(args->scene).stem().string())
            : std::filesystem::path(args->out);
    opt.threads = args->threads;
    opt.dump_fields = args->dump_fields;
    opt.progress = args->progress == "off"    ? run::Progress::off
                   : args->progress == "line" ? run::Progress::line
                                              : run::Progress::thermo;
    opt.quiet = args->quiet;
    opt.resume = resume;
    opt.start_file = &start_file;
    opt.restart = args->restart;
    opt.on_step = test_hook_from_environment();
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
  });

  auto* keys =
      app.add_subcommand("keys", "Print every scene key with its default, unit and meaning");
  keys->callback([&exit_code] {
    std::fputs(scene_keys_markdown().c_str(), stdout);
    exit_code = 0;
  });
}

}  // namespace af::app
