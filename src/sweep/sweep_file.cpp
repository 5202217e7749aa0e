#include "sweep/sweep_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <set>
#include <utility>

#include "scene/scene_parser.hpp"

namespace af::sweep {

namespace {

namespace fs = std::filesystem;

const char* const kSweepKeys =
    "scenes, cell, width, length, end_time, output_interval, seeds, set, [figures]";

[[noreturn]] void bad(const std::string& at, const std::string& key, const std::string& what) {
  throw SweepError(at + ": key '" + key + "': " + what);
}

// Shortest text that reads back to the same double (TOML and the scene parser take it).
std::string number_text(double v) {
  return fmt::format("{}", v);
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

// The parse of one file: each sweep key has its own member, so the rules of a key read in one
// place.
class Parser {
 public:
  explicit Parser(const fs::path& file) : file_(file) { def_.file = file; }
  SweepDef run();

 private:
  std::string at(const toml::node& n) const {
    return file_.string() + ":" + std::to_string(n.source().begin.line);
  }
  double number(const std::string& key, const toml::node& n) const {
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    if (auto f = n.as_floating_point()) return f->get();
    bad(at(n), key, "wrong type, expected a number");
  }
  void add_number(const std::string& key, const toml::node& n, const std::string& scene_key) {
    def_.overrides.push_back({scene_key + "=" + number_text(number(key, n)), at(n), key});
    dedicated_.insert(scene_key);
  }
  void key(const std::string& key, const toml::node& node);
  void scenes(const toml::node& node);
  void seeds(const toml::node& node);
  void set(const toml::node& node);
  void figures(const toml::node& node);
  void finish(const toml::table& root);

  fs::path file_;
  SweepDef def_;
  std::string cell_at_;              // the line of `cell`, empty when not given
  std::set<std::string> dedicated_;  // scene keys set by the dedicated sweep keys
  std::vector<std::pair<std::string, std::string>> sets_;  // key=value, file:line
};

SweepDef Parser::run() {
  // The scene files' rules: a readable regular file (a folder, a device, a FIFO are refused
  // without blocking) of at most 1 MiB.
  std::string text;
  try {
    text = read_scene_file(file_, "sweep");
  } catch (const SceneError& e) {
    throw SweepError(e.what());
  }
  toml::table root;
  try {
    root = toml::parse(text, file_.string());
  } catch (const toml::parse_error& e) {
    throw SweepError(file_.string() + ":" + std::to_string(e.source().begin.line) +
                     ": malformed TOML: " + std::string(e.description()));
  }
  for (const auto& [k, node] : root) key(std::string(k.str()), node);
  finish(root);
  return std::move(def_);
}

void Parser::key(const std::string& key, const toml::node& node) {
  if (key == "scenes") {
    scenes(node);
  } else if (key == "cell") {
    add_number(key, node, "cell.width");
    add_number(key, node, "cell.length");
    cell_at_ = at(node);
  } else if (key == "width") {
    add_number(key, node, "cell.width");
  } else if (key == "length") {
    add_number(key, node, "cell.length");
  } else if (key == "end_time") {
    add_number(key, node, "run.end_time");
  } else if (key == "output_interval") {
    add_number(key, node, "run.output_interval");
  } else if (key == "seeds") {
    seeds(node);
  } else if (key == "set") {
    set(node);
  } else if (key == "figures") {
    figures(node);
  } else {
    throw SweepError(at(node) + ": unknown key '" + key + "' (sweep keys: " + kSweepKeys + ")");
  }
}

void Parser::scenes(const toml::node& node) {
  const auto* arr = node.as_array();
  if (!arr)
    bad(at(node), "scenes",
        "wrong type, expected a list of scene files, e.g. [\"../paper/PI50kPa.toml\"]");
  if (arr->empty()) bad(at(node), "scenes", "the list is empty");
  for (const auto& e : *arr) {
    const auto* s = e.as_string();
    if (!s) bad(at(e), "scenes", "wrong type, expected a scene file name (a string)");
    fs::path p(s->get());
    if (p.is_relative()) p = file_.parent_path() / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      bad(at(e), "scenes", "cannot open the scene file " + p.string());
    def_.scenes.push_back({p, at(e)});
  }
}

void Parser::seeds(const toml::node& node) {
  if (auto i = node.as_integer()) {
    if (i->get() < 1 || i->get() > 10000)
      bad(at(node), "seeds", "a seed count must be in [1, 10000] (or give a list: seeds = [1, 7])");
    for (std::int64_t s = 1; s <= i->get(); ++s)
      def_.seeds.push_back(static_cast<std::uint64_t>(s));
  } else if (const auto* arr = node.as_array()) {
    if (arr->empty()) bad(at(node), "seeds", "the list is empty");
    for (const auto& e : *arr) {
      auto s = e.as_integer();
      if (!s || s->get() < 0) bad(at(e), "seeds", "wrong type, expected non-negative integers");
      const auto v = static_cast<std::uint64_t>(s->get());
      if (std::find(def_.seeds.begin(), def_.seeds.end(), v) != def_.seeds.end())
        bad(at(e), "seeds", "seed " + std::to_string(v) + " is listed twice");
      def_.seeds.push_back(v);
    }
  } else {
    bad(at(node), "seeds",
        "wrong type, expected a seed count (seeds = 3: seeds 1, 2, 3) or a list of seeds");
  }
  dedicated_.insert("run.seed");
}

void Parser::set(const toml::node& node) {
  const auto* arr = node.as_array();
  if (!arr)
    bad(at(node), "set",
        "wrong type, expected a list of \"key=value\" strings, e.g. [\"render.movie=false\"]");
  for (const auto& e : *arr) {
    if (!e.as_string()) bad(at(e), "set", "wrong type, expected a \"key=value\" string");
    sets_.emplace_back(e.as_string()->get(), at(e));
  }
}

void Parser::figures(const toml::node& node) {
  const auto* t = node.as_table();
  if (!t) bad(at(node), "figures", "expected a table [figures]");
  FigureKeys& f = def_.figures;
  for (const auto& [fk, fnode] : *t) {
    const std::string name(fk.str());
    const std::string full = "figures." + name;
    if (name == "montage_times") {
      const auto* arr = fnode.as_array();
      if (!arr || arr->empty()) bad(at(fnode), full, "expected a list of times in s");
      for (const auto& e : *arr) {
        const double v = number(full, e);
        if (!(v > 0)) bad(at(e), full, "times must be positive (s)");
        f.montage_times.push_back(v);
      }
      continue;
    }
    std::optional<double>* slot = name == "fit_t_min"   ? &f.fit_t_min
                                  : name == "fit_t_max" ? &f.fit_t_max
                                  : name == "fit_y_max" ? &f.fit_y_max
                                  : name == "fit_stall" ? &f.fit_stall
                                                        : nullptr;
    if (!slot)
      throw SweepError(at(fnode) + ": unknown key '" + full +
                       "' (figures keys: montage_times, fit_t_min, fit_t_max, fit_y_max, "
                       "fit_stall)");
    const double v = number(full, fnode);
    if (v < 0) bad(at(fnode), full, "must not be negative");
    *slot = v;
  }
  if (auto e =
          analysis::window_error(f.window(), {"fit_t_min", "fit_t_max", "fit_y_max", "fit_stall"}))
    bad(at(node), "figures", "the fit window: " + *e);
}

void Parser::finish(const toml::table& root) {
  if (!cell_at_.empty() && (root.contains("width") || root.contains("length")))
    bad(cell_at_, "cell", "give either cell (a square cell) or width and length, not both");
  for (const auto& [assignment, line] : sets_) {
    const auto eq = assignment.find('=');
    const std::string scene_key = assignment.substr(0, eq == std::string::npos ? 0 : eq);
    if (dedicated_.count(scene_key))
      bad(line, "set",
          "'" + scene_key +
              "' is already set by another sweep key (cell, width, length, "
              "end_time, output_interval, seeds)");
    def_.overrides.push_back({assignment, line, "set"});
  }
  // Each override on its own against the built-in scene: a bad value is reported at its line.
  for (const Override& o : def_.overrides) {
    try {
      (void)load_scene(std::nullopt, {o.assignment});
    } catch (const SceneError& e) {
      bad(o.at, o.sweep_key, e.what());
    }
  }
  const std::string file_at = file_.string() + ":1";
  if (def_.scenes.empty())
    for (const fs::path& p : default_scenes(file_, file_at)) def_.scenes.push_back({p, file_at});
}

}  // namespace

analysis::EarlyWindow FigureKeys::window() const {
  analysis::EarlyWindow w;
  if (fit_t_min) w.t_min = *fit_t_min;
  if (fit_t_max) w.t_max = *fit_t_max;
  if (fit_y_max) w.y_max_fraction = *fit_y_max;
  if (fit_stall) w.stall_fraction = *fit_stall;
  return w;
}

SweepDef parse_sweep(const fs::path& file) {
  return Parser(file).run();
}

}  // namespace af::sweep
