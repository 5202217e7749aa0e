#include <cstdio>
#include <optional>

#include "app/commands.hpp"
#include "app/run_loop.hpp"
#include "io/atomic_file.hpp"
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
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("scene", args->scene, "Scene file (TOML)");
  cmd->add_option("--set", args->sets, "Override a scene key: --set gas.injection_pressure=1e5")
      ->take_all();
  cmd->add_option("--out", args->out, "Run folder (default runs/<scene name>)");
  cmd->add_option("--threads", args->threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--dump-fields", args->dump_fields, "Write fields/*.npy at every output time");
  cmd->callback([args, &exit_code] {
    SceneDef scene;
    try {
      std::optional<std::filesystem::path> file;
      if (!args->scene.empty()) file = args->scene;
      scene = load_scene(file, args->sets);
    } catch (const SceneError& e) {
      std::fprintf(stderr, "aerofrac: %s\n", e.what());
      exit_code = 2;
      return;
    }
    RunOptions opt;
    opt.out_dir = args->out.empty()
                      ? std::filesystem::path("runs") /
                            (args->scene.empty() ? std::string("default")
                                                 : std::filesystem::path(args->scene).stem().string())
                      : std::filesystem::path(args->out);
    opt.threads = args->threads;
    opt.dump_fields = args->dump_fields;
    try {
      run_scene(scene, opt);
      exit_code = 0;
    } catch (const SceneError& e) {
      std::fprintf(stderr, "aerofrac: %s\n", e.what());
      exit_code = 2;
    } catch (const IoError& e) {
      std::fprintf(stderr, "aerofrac: output failed: %s\n", e.what());
      exit_code = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "aerofrac: %s\n", e.what());
      exit_code = 1;
    }
  });

  auto* keys = app.add_subcommand("keys", "Print every scene key with its default, unit and meaning");
  keys->callback([&exit_code] {
    std::fputs(scene_keys_markdown().c_str(), stdout);
    exit_code = 0;
  });
}

}  // namespace af::app
