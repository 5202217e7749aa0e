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
    "scenes, cell, width, length, end_time, output_interval, seeds, set, [grid], [[points]], "
    "[figures]";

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
  void grid(const toml::node& node);
  void points(const toml::node& node);
  std::string assignment(const std::string& key, const toml::node& n, const std::string& where);
  void finish(const toml::table& root);

  fs::path file_;
  SweepDef def_;
  std::string cell_at_;              // the line of `cell`, empty when not given
  std::set<std::string> dedicated_;  // scene keys set by the dedicated sweep keys
  std::vector<std::pair<std::string, std::string>> sets_;  // key=value, file:line
  std::vector<Point> grid_points_, explicit_points_;
};

// The scene keys of a [grid] or [[points]] table, flattened: "gas.viscosity" = ... and
// [grid.gas] viscosity = ... both give gas.viscosity.
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, node] : t) {
    const std::string name =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table())
      flatten(*sub, name, out);
    else
      out.emplace_back(name, &node);
  }
}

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
  } else if (key == "grid") {
    grid(node);
  } else if (key == "points") {
    points(node);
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

// key=value for --set from one TOML value of [grid] or [[points]]: a number, a boolean or a
// string (the scene parser checks it against the key).
std::string Parser::assignment(const std::string& key, const toml::node& n,
                               const std::string& where) {
  if (n.is_integer() || n.is_floating_point()) return key + "=" + number_text(number(where, n));
  if (auto b = n.as_boolean()) return key + "=" + (b->get() ? "true" : "false");
  if (auto t = n.as_string()) {
    // A start file (grains.from) is found beside the sweep file, as its scenes are.
    fs::path p(t->get());
    if (key == "grains.from" && !t->get().empty() && p.is_relative())
      return key + "=" + (file_.parent_path() / p).lexically_normal().string();
    return key + "=" + t->get();
  }
  bad(at(n), where, "wrong type, expected a number, a boolean or a string");
}

void Parser::grid(const toml::node& node) {
  const auto* t = node.as_table();
  if (!t || t->empty())
    bad(at(node), "grid",
        "expected a table of scene keys over lists, e.g. [grid] \"gas.viscosity\" = [1.8e-5, "
        "1.8e-2]");
  std::vector<std::pair<std::string, const toml::node*>> keys;
  flatten(*t, "", keys);
  // The product's size first: 6 keys of 10 values are a million points, each a planned run of
  // kilobytes, before a word is printed.
  double product = 1.0;
  for (const auto& [key, n] : keys)
    if (const auto* arr = n->as_array()) product *= static_cast<double>(arr->size());
  if (product > kMaxSweepRuns)
    bad(at(node), "grid",
        fmt::format("the grid's {} keys make {:.0f} points, more than a sweep may have ({:.0f} "
                    "runs): split it into several sweeps, or list the points wanted ([[points]])",
                    keys.size(), product, kMaxSweepRuns));
  // The product, the first key slowest: points are listed as nested loops read.
  grid_points_ = {Point{}};
  for (const auto& [key, n] : keys) {
    const std::string where = "grid." + key;
    const auto* arr = n->as_array();
    if (!arr || arr->empty())
      bad(at(*n), where, "expected a non-empty list of values, e.g. [1e5, 2e5]");
    def_.varied.push_back(key);
    std::vector<Point> next;
    for (const Point& p : grid_points_)
      for (const auto& v : *arr) {
        Point q = p;
        q.values.push_back({assignment(key, v, where), at(v), where});
        next.push_back(std::move(q));
      }
    grid_points_ = std::move(next);
  }
}

void Parser::points(const toml::node& node) {
  const auto* arr = node.as_array();
  if (!arr || arr->empty() || !arr->is_array_of_tables())
    bad(at(node), "points",
        "expected tables [[points]], each with scene keys, e.g. \"gas.viscosity\" = 1.8e-5");
  for (const auto& e : *arr) {
    std::vector<std::pair<std::string, const toml::node*>> keys;
    flatten(*e.as_table(), "", keys);
    if (keys.empty()) bad(at(e), "points", "a point without keys");
    Point p;
    for (const auto& [key, n] : keys) {
      if (n->is_array() || n->is_table())
        bad(at(*n), "points." + key, "expected one value (lists go in [grid])");
      p.values.push_back({assignment(key, *n, "points." + key), at(*n), "points." + key});
    }
    explicit_points_.push_back(std::move(p));
  }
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
    // A start file (grains.from) is found beside the sweep file, as its scenes are.
    const std::string value =
        assignment.substr(eq == std::string::npos ? assignment.size() : eq + 1);
    if (scene_key == "grains.from" && !value.empty() && fs::path(value).is_relative())
      def_.overrides.push_back(
          {scene_key + "=" + (file_.parent_path() / value).lexically_normal().string(), line,
           "set"});
    else
      def_.overrides.push_back({assignment, line, "set"});
  }
  // The keys of the points: every point of the grid has them all; an explicit point gives its
  // own, which join the varied keys. None may be set elsewhere in the file, or be run.seed.
  for (const Point& p : explicit_points_)
    for (const Override& v : p.values) {
      const std::string k = v.assignment.substr(0, v.assignment.find('='));
      if (std::find(def_.varied.begin(), def_.varied.end(), k) == def_.varied.end())
        def_.varied.push_back(k);
    }
  std::set<std::string> set_keys(dedicated_);
  for (const auto& [assignment, line] : sets_)
    set_keys.insert(assignment.substr(0, assignment.find('=')));
  def_.points = std::move(grid_points_);
  def_.points.insert(def_.points.end(), explicit_points_.begin(), explicit_points_.end());
  std::set<std::string> seen;
  for (const Point& p : def_.points)
    for (const Override& v : p.values) {
      const std::string k = v.assignment.substr(0, v.assignment.find('='));
      if (k == "run.seed")
        bad(v.at, v.sweep_key, "the seeds are the sweep key seeds (seeds = [1, 2]), not a point's");
      if (set_keys.count(k))
        bad(v.at, v.sweep_key,
            "'" + k +
                "' is also set by another sweep key (set, cell, width, length, end_time, "
                "output_interval): give it in one place");
      if (!seen.insert(v.at + " " + v.assignment).second) continue;
      try {  // each value on its own against the built-in scene, at its line
        (void)load_scene(std::nullopt, {v.assignment});
      } catch (const SceneError& e) {
        bad(v.at, v.sweep_key, e.what());
      }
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
  if (def_.scenes.empty() && !def_.points.empty())
    def_.scenes.push_back({fs::path(), file_at});  // the built-in default scene
  else if (def_.scenes.empty())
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
