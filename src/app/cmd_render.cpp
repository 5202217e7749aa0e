// `aerofrac movie` and `aerofrac montage`: the renderer's commands on finished runs.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/report_error.hpp"
#include "io/atomic_file.hpp"
#include "io/run_folder.hpp"
#include "render/frame_series.hpp"
#include "render/montage.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {
namespace {

namespace fs = std::filesystem;

// "0.005", "0.005s", "5ms" or "5000us" -> seconds, as --set takes a time (number_with_unit);
// false for anything else.
bool parse_time(const std::string& text, double* seconds) {
  const std::optional<double> v = number_with_unit(text, "s");
  if (!v || *v < 0.0) return false;
  *seconds = *v;
  return true;
}

}  // namespace

void register_movie_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "movie", "Encode RUN/frames into RUN/density.mp4 and RUN/pressure.mp4 (ffmpeg, H.264)");
  struct Args {
    std::string run;
    double fps = 0.0;  // 0: the run's render.movie_fps
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("run", args->run, "Run folder (holds frames/)")->required();
  cmd->add_option("--fps", args->fps,
                  "Frames per second of the movie (default: the run's render.movie_fps, from "
                  "RUN/scene.toml; 20 without one)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, &exit_code] {
    if (!fs::is_directory(fs::path(args->run) / "frames")) {
      std::fprintf(stderr, "aerofrac: %s has no frames/ folder (was the run rendered?)\n",
                   args->run.c_str());
      exit_code = 2;
      return;
    }
    // One writer at a time: a movie into a folder a run is writing (its frames still coming,
    // its movies about to be encoded) is refused, naming the run's pid.
    std::optional<RunFolderLock> lock;
    try {
      lock.emplace(args->run);
    } catch (const Error&) {  // a folder another process holds, or a lock file not made
      exit_code = report_error();
      return;
    }
    double fps = args->fps;
    if (fps == 0.0) {
      fps = default_scene_def().render.movie_fps;
      const fs::path scene = fs::path(args->run) / "scene.toml";
      if (fs::exists(scene)) fps = load_scene(scene, {}).render.movie_fps;  // keyed errors, exit 2
    }
    exit_code = render::encode_movies_checked(args->run, fps, std::cerr).exit_code();
  });
}

void register_montage_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "montage",
      "Compose frames of several runs into one figure: a row per run (highest P_I on top), a "
      "column per time, shared axes, one colour bar (like the paper's Figs. 2 and 3)");
  struct Args {
    std::vector<std::string> runs;
    std::vector<std::string> times;
    std::string out;
    std::string kind = "density";
    int panel_px = 360;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("runs", args->runs, "Run folders")->required();
  cmd->add_option("--times", args->times,
                  "Times, comma-separated, in s or with ms: 5ms,10ms; each panel shows the frame "
                  "nearest its time (refused with no frame within half an output interval) and "
                  "is labelled with that frame's time; a run that ended because its fingers "
                  "stopped (run.stop_after_tip_stall) shows its last frame for later times, "
                  "labelled \"stopped\". Default: five frames evenly spread up to the end of the "
                  "shortest run (runs that stopped so do not count)")
      ->delimiter(',');
  cmd->add_option("--out", args->out, "Output PNG")->required();
  cmd->add_option("--kind", args->kind, "density or pressure (default density)")
      ->check(CLI::IsMember({"density", "pressure"}));
  cmd->add_option("--panel-px", args->panel_px, "Long side of each panel in px (default 360)")
      ->check(CLI::Range(64, 4096));
  cmd->callback([args, &exit_code] {
    std::vector<double> times;
    for (const auto& t : args->times) {
      double s = 0.0;
      if (!parse_time(t, &s)) {
        std::fprintf(stderr, "aerofrac: --times: \"%s\" is not a time (use 0.005 or 5ms)\n",
                     t.c_str());
        exit_code = 2;
        return;
      }
      times.push_back(s);
    }
    for (const auto& r : args->runs) {
      if (!fs::is_directory(fs::path(r) / "frames")) {
        std::fprintf(stderr, "aerofrac: %s has no frames/ folder\n", r.c_str());
        exit_code = 2;
        return;
      }
    }
    std::vector<fs::path> runs(args->runs.begin(), args->runs.end());
    std::string error;
    render::MontageDef def;
    def.panel_px = args->panel_px;
    if (!render::make_montage(runs, times, args->kind, args->out, &error, def)) {
      std::fprintf(stderr, "aerofrac: %s\n", error.c_str());
      exit_code = 1;
      return;
    }
    std::printf("montage: %s\n", args->out.c_str());
    exit_code = 0;
  });
}

}  // namespace af::app
