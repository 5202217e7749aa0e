// `aerofrac sweep SWEEP.toml [--jobs N] [--threads N] [--out DIR]`: a set of scenes, each over a
// list of seeds, with the sweep's overrides (cell size, end time, any scene key), run one after
// another or N at a time into DIR/<scene>-s<seed>/, resumable, then the paper's figures of all
// runs into DIR/figures/.
//
// A sweep file (TOML, every key optional; paths relative to the sweep file):
//   scenes = ["../paper/PI50kPa.toml", ...]  # default: the six of configs/paper/
//   cell = 0.025                # m, cell.width and cell.length (or width = ..., length = ...)
//   end_time = 0.0025           # s, run.end_time
//   output_interval = 1.25e-4   # s, run.output_interval
//   seeds = 3                   # seeds 1, 2, 3 (or a list: seeds = [1, 7]); run.seed
//   set = ["render.movie=false"]  # any scene key, as with `aerofrac run --set`
//   [figures]                   # passed to `aerofrac figures`
//   montage_times = [5e-4, 1e-3]   fit_t_min = 0.0   fit_t_max = 0.01   fit_y_max = 0.8
//   fit_stall = 0.9
//
// Resuming. A run folder with summary.json whose scene.toml resolves to the scene the sweep would
// run is finished and left alone. One without summary.json (the sweep was stopped during that
// run) continues from its checkpoint.bin (run --resume); without a checkpoint its files are
// removed and it is run again; with one that cannot be read the sweep refuses (exit 2) unless
// --restart says to start it over. A finished run whose end time the sweep has since raised
// continues from its end checkpoint. A folder with another scene (the sweep file changed) is
// cleared and run again. Clearing removes only the files a run writes (is_run_file); a folder
// holding anything else is refused up front. Each run folder is locked (RUN/.lock) by its run
// from before it is cleared to the end. Each run is a child process (fork) calling run_scene, so
// one run's crash does not end the sweep; SIGINT/SIGTERM to the sweep stop every running run at a
// checkpoint.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/run_loop.hpp"
#include "core/parallel.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "scene/presets.hpp"
#include "scene/scene_parser.hpp"

namespace af::app {

namespace {

namespace fs = std::filesystem;

// A bad sweep file: the message names the file, line and key. Exit code 2.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One scene-key override and the sweep-file line it came from.
struct Override {
  std::string assignment;  // key=value, as for --set
  std::string at;          // file:line
  std::string sweep_key;   // the sweep key that made it
};

struct SweepDef {
  fs::path file;
  struct SceneRef {
    fs::path path;
    std::string at;
  };
  std::vector<SceneRef> scenes;
  std::vector<Override> overrides;       // cell, width, length, end_time, output_interval, set
  std::vector<std::uint64_t> seeds;      // empty: each scene's own run.seed
  std::vector<std::string> figure_args;  // options of `aerofrac figures`
};

struct PlannedRun {
  std::string name;  // folder name: <scene stem>-s<seed>
  fs::path scene_file;
  SceneDef scene;
  std::string scene_text;  // resolved_scene_toml(scene)
  fs::path dir;
};

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string at_line(const fs::path& file, const toml::node& n) {
  return file.string() + ":" + std::to_string(n.source().begin.line);
}

[[noreturn]] void bad(const std::string& at, const std::string& key, const std::string& what) {
  throw SweepError(at + ": key '" + key + "': " + what);
}

// Shortest text that reads back to the same double (TOML and the scene parser take it).
std::string number_text(double v) {
  return fmt::format("{}", v);
}

double number_of(const fs::path& file, const std::string& key, const toml::node& n) {
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  if (auto f = n.as_floating_point()) return f->get();
  bad(at_line(file, n), key, "wrong type, expected a number");
}

// The default scene list: the six paper scenes. Sweep files live in configs/sweeps/, so
// ../paper/ beside the sweep file first, then configs/paper/ below the working folder.
std::vector<fs::path> default_scenes(const fs::path& sweep_file, const std::string& at) {
  const fs::path candidates[] = {sweep_file.parent_path() / ".." / "paper",
                                 fs::path("configs/paper")};
  for (const fs::path& dir : candidates) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".toml") found.push_back(e.path().lexically_normal());
    std::sort(found.begin(), found.end());
    if (!found.empty()) return found;
  }
  throw SweepError(at +
                   ": key 'scenes' not given and no default scenes found (looked for *.toml in " +
                   candidates[0].lexically_normal().string() + " and " + candidates[1].string() +
                   "); list them: scenes = [\"PI50kPa.toml\", ...]");
}

const char* const kSweepKeys =
    "scenes, cell, width, length, end_time, output_interval, seeds, set, [figures]";

SweepDef parse_sweep(const fs::path& file) {
  SweepDef def;
  def.file = file;
  std::error_code ec;
  // The scene files' rules: a readable regular file (a folder, a device, a FIFO are refused
  // without blocking) of at most 1 MiB.
  std::string text;
  try {
    text = read_scene_file(file, "sweep");
  } catch (const SceneError& e) {
    throw SweepError(e.what());
  }
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw SweepError(file.string() + ":" + std::to_string(e.source().begin.line) +
                     ": malformed TOML: " + std::string(e.description()));
  }
  const fs::path base = file.parent_path();
  const std::string file_at = file.string() + ":1";
  bool cell = false;
  std::string cell_at;
  std::set<std::string> dedicated;  // scene keys set by the dedicated sweep keys
  auto add_number = [&](const std::string& key, const toml::node& n, const std::string& scene_key) {
    const double v = number_of(file, key, n);
    def.overrides.push_back({scene_key + "=" + number_text(v), at_line(file, n), key});
    dedicated.insert(scene_key);
  };
  std::vector<std::pair<std::string, const toml::node*>> sets;
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    const std::string at = at_line(file, node);
    if (key == "scenes") {
      const auto* arr = node.as_array();
      if (!arr)
        bad(at, key,
            "wrong type, expected a list of scene files, e.g. [\"../paper/PI50kPa.toml\"]");
      if (arr->empty()) bad(at, key, "the list is empty");
      for (const auto& e : *arr) {
        const auto* s = e.as_string();
        if (!s) bad(at_line(file, e), key, "wrong type, expected a scene file name (a string)");
        fs::path p(s->get());
        if (p.is_relative()) p = base / p;
        p = p.lexically_normal();
        if (!fs::is_regular_file(p, ec))
          bad(at_line(file, e), key, "cannot open the scene file " + p.string());
        def.scenes.push_back({p, at_line(file, e)});
      }
    } else if (key == "cell") {
      add_number(key, node, "cell.width");
      add_number(key, node, "cell.length");
      cell = true;
      cell_at = at;
    } else if (key == "width") {
      add_number(key, node, "cell.width");
    } else if (key == "length") {
      add_number(key, node, "cell.length");
    } else if (key == "end_time") {
      add_number(key, node, "run.end_time");
    } else if (key == "output_interval") {
      add_number(key, node, "run.output_interval");
    } else if (key == "seeds") {
      if (auto i = node.as_integer()) {
        if (i->get() < 1 || i->get() > 10000)
          bad(at, key, "a seed count must be in [1, 10000] (or give a list: seeds = [1, 7])");
        for (std::int64_t s = 1; s <= i->get(); ++s)
          def.seeds.push_back(static_cast<std::uint64_t>(s));
      } else if (const auto* arr = node.as_array()) {
        if (arr->empty()) bad(at, key, "the list is empty");
        for (const auto& e : *arr) {
          auto s = e.as_integer();
          if (!s || s->get() < 0)
            bad(at_line(file, e), key, "wrong type, expected non-negative integers");
          const auto v = static_cast<std::uint64_t>(s->get());
          if (std::find(def.seeds.begin(), def.seeds.end(), v) != def.seeds.end())
            bad(at_line(file, e), key, "seed " + std::to_string(v) + " is listed twice");
          def.seeds.push_back(v);
        }
      } else {
        bad(at, key,
            "wrong type, expected a seed count (seeds = 3: seeds 1, 2, 3) or a list of seeds");
      }
      dedicated.insert("run.seed");
    } else if (key == "set") {
      const auto* arr = node.as_array();
      if (!arr)
        bad(at, key,
            "wrong type, expected a list of \"key=value\" strings, e.g. [\"render.movie=false\"]");
      for (const auto& e : *arr) {
        if (!e.as_string())
          bad(at_line(file, e), key, "wrong type, expected a \"key=value\" string");
        sets.emplace_back(e.as_string()->get(), &e);
      }
    } else if (key == "figures") {
      const auto* t = node.as_table();
      if (!t) bad(at, key, "expected a table [figures]");
      for (const auto& [fk, fnode] : *t) {
        const std::string name(fk.str());
        const std::string full = "figures." + name;
        if (name == "montage_times") {
          const auto* arr = fnode.as_array();
          if (!arr || arr->empty())
            bad(at_line(file, fnode), full, "expected a list of times in s");
          std::string list;
          for (const auto& e : *arr) {
            const double v = number_of(file, full, e);
            if (!(v > 0)) bad(at_line(file, e), full, "times must be positive (s)");
            list += (list.empty() ? "" : ",") + number_text(v);
          }
          def.figure_args.insert(def.figure_args.end(), {"--montage-times", list});
        } else if (name == "fit_t_min" || name == "fit_t_max" || name == "fit_y_max" ||
                   name == "fit_stall") {
          const double v = number_of(file, full, fnode);
          if (v < 0) bad(at_line(file, fnode), full, "must not be negative");
          std::string opt = "--" + name;
          std::replace(opt.begin(), opt.end(), '_', '-');
          def.figure_args.insert(def.figure_args.end(), {opt, number_text(v)});
        } else {
          throw SweepError(
              at_line(file, fnode) + ": unknown key '" + full +
              "' (figures keys: montage_times, fit_t_min, fit_t_max, fit_y_max, fit_stall)");
        }
      }
    } else {
      throw SweepError(at + ": unknown key '" + key + "' (sweep keys: " + kSweepKeys + ")");
    }
  }
  if (cell && (root.contains("width") || root.contains("length")))
    bad(cell_at, "cell", "give either cell (a square cell) or width and length, not both");
  for (const auto& [assignment, node] : sets) {
    const auto eq = assignment.find('=');
    const std::string scene_key = assignment.substr(0, eq == std::string::npos ? 0 : eq);
    if (dedicated.count(scene_key))
      bad(at_line(file, *node), "set",
          "'" + scene_key +
              "' is already set by another sweep key (cell, width, length, "
              "end_time, output_interval, seeds)");
    def.overrides.push_back({assignment, at_line(file, *node), "set"});
  }
  // Each override on its own against the built-in scene: a bad value is reported at its line.
  for (const Override& o : def.overrides) {
    try {
      (void)load_scene(std::nullopt, {o.assignment});
    } catch (const SceneError& e) {
      bad(o.at, o.sweep_key, e.what());
    }
  }
  if (def.scenes.empty())
    for (const fs::path& p : default_scenes(file, file_at)) def.scenes.push_back({p, file_at});
  return def;
}

// Every run of the sweep, each scene loaded and validated with the sweep's overrides.
std::vector<PlannedRun> plan_runs(const SweepDef& def, const fs::path& out,
                                  const std::string& preset) {
  std::vector<PlannedRun> runs;
  std::map<std::string, fs::path> names;
  std::vector<std::optional<std::uint64_t>> seeds;
  if (def.seeds.empty()) seeds.push_back(std::nullopt);
  for (auto s : def.seeds) seeds.push_back(s);
  for (const auto& ref : def.scenes) {
    for (const auto& seed : seeds) {
      // As on `run`: the preset after the scene file, the sweep's own keys after the preset.
      std::vector<std::string> ov =
          preset.empty() ? std::vector<std::string>{} : preset_overrides(preset);
      for (const Override& o : def.overrides) ov.push_back(o.assignment);
      if (seed) ov.push_back("run.seed=" + std::to_string(*seed));
      PlannedRun r;
      r.scene_file = ref.path;
      try {
        r.scene = load_scene(ref.path, ov);
        check_output_count(r.scene);
      } catch (const SceneError& e) {
        throw SweepError(ref.at + ": key 'scenes': scene " + ref.path.string() +
                         " with the sweep's overrides: " + e.what());
      }
      r.scene_text = resolved_scene_toml(r.scene);
      r.name = ref.path.stem().string() + "-s" + std::to_string(r.scene.run.seed);
      if (r.name == "figures" || r.name == "logs")
        throw SweepError(ref.at + ": key 'scenes': the run name '" + r.name + "' is reserved");
      auto [it, fresh] = names.emplace(r.name, ref.path);
      if (!fresh)
        throw SweepError(ref.at + ": key 'scenes': two runs would share the folder " + r.name +
                         " (" + it->second.string() + " and " + ref.path.string() +
                         "): give the scene files different names");
      r.dir = out / r.name;
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

// What a run folder holds, against the run the sweep would make.
enum class RunState {
  fresh,       // no folder: run
  finished,    // summary.json, the same scene: skip
  resume,      // stopped (no summary.json) with a checkpoint of this scene: continue from it
  extend,      // finished, the sweep's end time grew, a checkpoint at its end: continue from it
  restart,     // stopped without a checkpoint: clear and run again
  changed,     // another scene (the sweep file changed): clear and run again
  unreadable,  // stopped, its checkpoint cannot be read: refused, or with --restart run again
};

// The resolved scene of a run folder, or nullopt when it has none or it no longer parses.
std::optional<SceneDef> folder_scene(const fs::path& dir) {
  std::error_code ec;
  const fs::path p = dir / "scene.toml";
  if (!fs::exists(p, ec)) return std::nullopt;
  try {
    // Not read_text: a FIFO planted as scene.toml must not hang the sweep.
    return load_scene_text(read_scene_file(p), p.string());
  } catch (const SceneError&) {
    return std::nullopt;
  }
}

RunState inspect(const PlannedRun& r) {
  std::error_code ec;
  if (!fs::exists(r.dir, ec)) return RunState::fresh;
  const bool summary = fs::exists(r.dir / "summary.json", ec);
  const bool checkpoint = fs::exists(r.dir / "checkpoint.bin", ec);
  auto readable = [&] {
    try {
      (void)read_checkpoint(r.dir / "checkpoint.bin");
      return true;
    } catch (const CheckpointError&) {
      return false;
    }
  };
  const std::optional<SceneDef> done = folder_scene(r.dir);
  // A scene this aerofrac cannot read (written by a newer one, say) with a checkpoint beside it:
  // the checkpoint is not ours to clear without --restart.
  if (!done)
    return checkpoint ? RunState::unreadable : summary ? RunState::changed : RunState::restart;
  // Scenes are compared resolved, not as texts: a key added to aerofrac since the run keeps its
  // default in both, and the comments may change. The keys a resume may change (run.end_time,
  // the checkpoint intervals) do not change the physics up to the run's end.
  SceneDef same = *done;
  same.run.end_time = r.scene.run.end_time;
  same.run.checkpoint_interval = r.scene.run.checkpoint_interval;
  same.run.checkpoint_wall_minutes = r.scene.run.checkpoint_wall_minutes;
  same.run.stop_after_tip_stall = r.scene.run.stop_after_tip_stall;
  if (resolved_scene_toml(same) != r.scene_text)
    return summary ? RunState::changed : RunState::restart;
  const double t_done = done->run.end_time, t_want = r.scene.run.end_time;
  // Another stall rule on a finished run: go on from its end checkpoint under the new rule (a
  // run still stalled ends at once; one the rule stopped early goes on).
  const bool stall_changed = done->run.stop_after_tip_stall != r.scene.run.stop_after_tip_stall;
  if (t_done == t_want && summary && stall_changed && checkpoint)
    return readable() ? RunState::extend : RunState::unreadable;
  if (t_done == t_want) {
    if (summary) return RunState::finished;
    if (!checkpoint) return RunState::restart;
    return readable() ? RunState::resume : RunState::unreadable;
  }
  if (t_done < t_want && checkpoint) {
    if (!readable()) return RunState::unreadable;
    return summary ? RunState::extend : RunState::resume;
  }
  return summary ? RunState::changed : RunState::restart;
}

const char* state_text(RunState s) {
  switch (s) {
    case RunState::fresh:
      return "new";
    case RunState::finished:
      return "finished";
    case RunState::resume:
      return "unfinished (no summary.json), with a checkpoint: resumed";
    case RunState::extend:
      return "finished to an earlier end time or under another tip-stall rule: continued from "
             "its checkpoint";
    case RunState::restart:
      return "unfinished (no summary.json), no usable checkpoint: restarted";
    case RunState::unreadable:
      return "unfinished, its checkpoint cannot be read: restarted (--restart)";
    case RunState::changed:
      return "holds another scene (the sweep changed): run again";
  }
  return "";
}

void say(const std::string& line) {
  std::fputs(("aerofrac sweep: " + line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

// The child: run_scene into the run folder (continued from its checkpoint when `resume`),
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
  int rc = 0;
  const bool resume = state == RunState::resume || state == RunState::extend;
  const bool clear =
      state == RunState::restart || state == RunState::changed || state == RunState::unreadable;
  try {
    // The folder is cleared under the run's own lock (run_scene takes it again, shared), so that
    // no other writer comes between the sweep's look at the folder and its run.
    std::optional<RunFolderLock> lock;
    if (clear || state == RunState::extend) lock.emplace(r.dir);
    if (clear) {
      const std::vector<std::string> left = remove_run_files(r.dir);
      for (const std::string& f : left)
        std::printf("aerofrac sweep: %s: left %s (not a file a run writes)\n", r.name.c_str(),
                    f.c_str());
    }
    // The extended run writes summary.json again at its new end: until then it is unfinished.
    std::error_code ec;
    if (state == RunState::extend) fs::remove(r.dir / "summary.json", ec);
    if (ec) throw IoError((r.dir / "summary.json").string() + ": cannot remove: " + ec.message());
    RunOptions opt;
    opt.out_dir = r.dir;
    opt.threads = threads;
    opt.progress = false;
    opt.resume = resume;
    std::printf("aerofrac sweep: %s from %s, %d threads%s\n", r.name.c_str(), r.scene_file.c_str(),
                threads, resume ? ", resuming from its checkpoint" : "");
    std::fflush(stdout);
    // A checkpoint that cannot be resumed is not started over here (nothing is deleted that
    // the sweep did not look at): the run fails with the reason, exit 2.
    const RunResult res = run_scene(r.scene, opt);
    if (res.stop_signal) rc = 128 + res.stop_signal;
    if (!rc && res.movie_failed) {
      std::fprintf(stderr,
                   "aerofrac: the run itself is complete; only its movies failed (see above): "
                   "encode them with `aerofrac movie %s --fps %g`\n",
                   r.dir.c_str(), r.scene.render.movie_fps);
      rc = 1;
    }
  } catch (const SceneError& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    rc = 2;
  } catch (const RunFolderError& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    rc = 2;
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "aerofrac: cannot resume: %s\n", e.what());
    rc = 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "aerofrac: output failed: %s\n", e.what());
    rc = 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerofrac: %s\n", e.what());
    rc = 1;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(rc);
}

std::string last_line(const fs::path& p) {
  std::string text = read_text(p), line;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);)
    if (!l.empty()) line = l;
  return line;
}

volatile std::sig_atomic_t g_sweep_signal = 0;
extern "C" void on_sweep_signal(int sig) {
  g_sweep_signal = sig;
}

// SIGINT/SIGTERM while the sweep runs: stop starting runs, send each running one SIGTERM (it
// writes a checkpoint and stops), wait for them. No SA_RESTART, so waitpid returns EINTR;
// SA_RESETHAND, so a second signal stops the sweep at once.
class SweepSignals {
 public:
  SweepSignals() {
    g_sweep_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_sweep_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SweepSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  SweepSignals(const SweepSignals&) = delete;
  SweepSignals& operator=(const SweepSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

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
};

int run_sweep(const SweepArgs& a) {
  SweepDef def;
  std::vector<PlannedRun> runs;
  const fs::path out = a.out.empty() ? fs::path("runs") / fs::path(a.file).stem() : fs::path(a.out);
  try {
    def = parse_sweep(a.file);
    runs = plan_runs(def, out, a.preset);
  } catch (const SweepError& e) {
    std::fprintf(stderr, "aerofrac sweep: %s\n", e.what());
    return 2;
  }
  const int total_threads = a.threads > 0 ? a.threads : max_threads();
  const int jobs = std::max(1, std::min<int>(a.jobs, static_cast<int>(runs.size())));
  const int threads = std::max(1, total_threads / jobs);

  std::vector<RunState> states;
  std::map<RunState, int> count;
  for (const PlannedRun& r : runs) {
    states.push_back(inspect(r));
    ++count[states.back()];
  }
  const std::size_t n_seeds = std::max<std::size_t>(1, def.seeds.size());
  say(fmt::format(
      "{} runs into {} ({} scene{} x {} seed{}): {} finished, {} to resume, {} to "
      "extend, {} to restart, {} changed, {} new, {} with an unreadable checkpoint; {} at a "
      "time, {} thread{} each",
      runs.size(), out.string(), def.scenes.size(), def.scenes.size() == 1 ? "" : "s", n_seeds,
      n_seeds == 1 ? "" : "s", count[RunState::finished], count[RunState::resume],
      count[RunState::extend], count[RunState::restart], count[RunState::changed],
      count[RunState::fresh], count[RunState::unreadable], jobs, threads, threads == 1 ? "" : "s"));
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (states[i] == RunState::unreadable && !a.restart) {
      std::string why;
      try {
        (void)read_checkpoint(runs[i].dir / "checkpoint.bin");
      } catch (const CheckpointError& e) {
        why = e.what();
      }
      std::fprintf(stderr,
                   "aerofrac sweep: %s\naerofrac sweep: %s: this checkpoint cannot be read, and "
                   "the sweep does not overwrite it: resume it with the aerofrac version that "
                   "wrote it, move it away, or start the run over (the checkpoint is lost) with "
                   "`aerofrac sweep ... --restart`\n",
                   why.c_str(), runs[i].dir.c_str());
      return 2;
    }
  // Only a folder the run loop could have made is cleared: is_run_file names every file in it.
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (states[i] != RunState::restart && states[i] != RunState::changed &&
        states[i] != RunState::unreadable)
      continue;
    std::vector<std::string> foreign;
    try {
      foreign = foreign_files(runs[i].dir);
    } catch (const IoError& e) {
      foreign = {e.what()};
    }
    if (!foreign.empty()) {
      std::fprintf(stderr,
                   "aerofrac sweep: %s holds files a run does not write (%s); not deleting it "
                   "(move it away or choose another --out)\n",
                   runs[i].dir.c_str(), foreign.front().c_str());
      return 2;
    }
  }
  if (a.dry_run) {
    for (std::size_t i = 0; i < runs.size(); ++i)
      say(fmt::format("{}: {} ({})", runs[i].name, state_text(states[i]),
                      runs[i].scene_file.string()));
    return 0;
  }

  std::error_code ec;
  fs::create_directories(out / "logs", ec);
  if (ec) {
    std::fprintf(stderr, "aerofrac sweep: cannot create %s: %s\n", (out / "logs").c_str(),
                 ec.message().c_str());
    return 1;
  }
  std::deque<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (states[i] == RunState::finished) {
      say(fmt::format("{}: finished before (summary.json, same scene): skipped", runs[i].name));
      continue;
    }
    todo.push_back(i);
  }
  using clock = std::chrono::steady_clock;
  const auto sweep_start = clock::now();
  std::map<pid_t, std::pair<std::size_t, clock::time_point>> running;
  int failed = 0, stopped = 0, done_now = 0, started = 0;
  const std::size_t to_run = todo.size();
  const pid_t self = ::getpid();
  int stop_signal = 0;
  bool forwarded = false;
  clock::time_point stop_at;
  constexpr auto kForwardDelay = std::chrono::seconds(3);
  {
    SweepSignals signals;
    while (!todo.empty() || !running.empty()) {
      if (g_sweep_signal && !stop_signal) {
        stop_signal = g_sweep_signal;
        stop_at = clock::now();
        say(
            fmt::format("{}: stopping; each running run writes a checkpoint (the next sweep "
                        "resumes it)",
                        stop_signal == SIGINT ? "SIGINT" : "SIGTERM"));
        todo.clear();
      }
      // The runs get their SIGTERM after a grace time: a signal sent to every aerofrac process
      // (kill by name) has reached them already, and the run loop takes a second one as "stop
      // at once, without a checkpoint".
      if (stop_signal && !forwarded && clock::now() - stop_at >= kForwardDelay) {
        for (const auto& [pid, run] : running) ::kill(pid, SIGTERM);
        forwarded = true;
      }
      while (!stop_signal && static_cast<int>(running.size()) < jobs && !todo.empty()) {
        const std::size_t i = todo.front();
        todo.pop_front();
        const PlannedRun& r = runs[i];
        const bool resume = states[i] == RunState::resume || states[i] == RunState::extend;
        const fs::path log = out / "logs" / (r.name + ".log");
        // A fresh log for a fresh run; a resumed run's log goes on.
        if (!resume) fs::remove(log, ec);
        std::fflush(nullptr);
        const pid_t pid = ::fork();
        if (pid < 0) {
          std::fprintf(stderr, "aerofrac sweep: fork failed for %s\n", r.name.c_str());
          ++failed;
          continue;
        }
        if (pid == 0) child_run(r, log, threads, states[i], self);
        ::setpgid(pid, pid);  // also here, so that a signal sent right away finds the group
        running[pid] = {i, clock::now()};
        ++started;
        say(fmt::format("{}: {} -> started, pid {} ({} of {}; log {})", r.name,
                        state_text(states[i]), pid, started, to_run, log.string()));
      }
      if (running.empty()) break;
      int status = 0;
      // Blocks until a run ends, except while a stop waits for its grace time to pass.
      const bool waiting = stop_signal && !forwarded;
      const pid_t pid = ::waitpid(-1, &status, waiting ? WNOHANG : 0);
      if (pid == 0) {
        ::usleep(100000);
        continue;
      }
      if (pid < 0) {
        if (errno == EINTR) continue;
        break;
      }
      auto it = running.find(pid);
      if (it == running.end()) continue;
      const auto [i, t0] = it->second;
      running.erase(it);
      const double wall = std::chrono::duration<double>(clock::now() - t0).count();
      const fs::path log = out / "logs" / (runs[i].name + ".log");
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      if (code == 0 && fs::exists(runs[i].dir / "summary.json", ec)) {
        ++done_now;
        say(fmt::format("{}: done in {:.0f} s", runs[i].name, wall));
      } else if (code == 128 + SIGTERM || code == 128 + SIGINT) {
        ++stopped;
        say(fmt::format("{}: stopped after {:.0f} s, checkpoint written: {}", runs[i].name, wall,
                        last_line(log)));
      } else {
        ++failed;
        const std::string why = WIFSIGNALED(status)
                                    ? fmt::format("killed by signal {}", WTERMSIG(status))
                                    : fmt::format("exit {}", code);
        say(fmt::format("{}: FAILED ({}) after {:.0f} s: {}", runs[i].name, why, wall,
                        last_line(log)));
      }
    }
  }
  const double sweep_wall = std::chrono::duration<double>(clock::now() - sweep_start).count();
  say(fmt::format("{} run{} done now, {} skipped, {} stopped, {} failed; {:.0f} s", done_now,
                  done_now == 1 ? "" : "s", runs.size() - to_run, stopped, failed, sweep_wall));
  if (stop_signal) return 128 + stop_signal;

  // A run stopped from outside (its own SIGTERM) is unfinished too: the next sweep resumes it.
  int rc = failed || stopped ? 1 : 0;
  if (a.no_figures) return rc;
  std::vector<std::string> finished;
  for (const PlannedRun& r : runs)
    if (fs::exists(r.dir / "summary.json", ec)) finished.push_back(r.dir.string());
  if (finished.empty()) {
    say("no finished runs, no figures");
    return rc;
  }
  // The figures command itself, so that `aerofrac figures DIR/*-s* --out DIR/figures` with the
  // same options gives the same files.
  const fs::path fig_dir = out / "figures";
  std::vector<std::string> argv = {"figures"};
  argv.insert(argv.end(), finished.begin(), finished.end());
  argv.insert(argv.end(), {"--out", fig_dir.string(), "--gnuplot", a.gnuplot});
  argv.insert(argv.end(), def.figure_args.begin(), def.figure_args.end());
  std::string shown = "aerofrac";
  for (const auto& s : argv) shown += " " + s;
  say("figures: " + shown);
  CLI::App fig_app{"aerofrac"};
  fig_app.require_subcommand(1);
  int fig_rc = 0;
  register_figures_command(fig_app, fig_rc);
  std::reverse(argv.begin(), argv.end());  // CLI11 takes the arguments last first
  try {
    fig_app.parse(argv);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "aerofrac sweep: figures: %s\n", e.what());
    fig_rc = 2;
  }
  if (fig_rc != 0) {
    say(fmt::format("figures failed (exit {})", fig_rc));
    rc = rc ? rc : 1;
  } else {
    say("figures in " + fig_dir.string());
  }
  return rc;
}

}  // namespace

void register_sweep_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a sweep file's scenes over its seeds (default: the six of configs/paper/) into "
      "DIR/<scene>-s<seed>/, skipping finished runs and restarting unfinished ones, then the "
      "paper's figures of all runs into DIR/figures/");
  cmd->add_option("sweep", args->file, "Sweep file (TOML; see configs/sweeps/)")->required();
  cmd->add_option("--out", args->out, "Sweep folder (default runs/<sweep file name>)");
  cmd->add_option("--jobs", args->jobs, "Runs at a time")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  "OpenMP threads in all (default: all cores); each run gets threads / jobs")
      ->check(CLI::Range(1, 1024));
  cmd->add_option(
         "--preset", args->preset,
         "Speed/accuracy preset for every run, applied after each scene file and before the "
         "sweep file's keys (see `aerofrac run --help` and the README's tradeoff table)")
      ->check(CLI::IsMember(preset_names()));
  cmd->add_flag("--dry-run", args->dry_run, "Validate and say what would be run; run nothing");
  cmd->add_flag("--no-figures", args->no_figures, "Do not make the figures at the end");
  cmd->add_flag("--restart", args->restart,
                "Start over the runs whose checkpoint.bin cannot be read (it is removed); "
                "without it the sweep refuses them");
  cmd->add_option("--gnuplot", args->gnuplot,
                  "gnuplot program for the figures (empty: CSVs and scripts only)")
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run_sweep(*args); });
}

}  // namespace af::app
