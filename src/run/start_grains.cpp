#include "run/start_grains.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>

#include "core/hash.hpp"
#include "io/checkpoint.hpp"
#include "io/grain_dump.hpp"
#include "io/grain_files.hpp"
#include "io/run_files.hpp"
#include "run/checkpoint_state.hpp"
#include "scene/scene_parser.hpp"
#include "setup/setup.hpp"

namespace af::run {
namespace fs = std::filesystem;
namespace {

// The file grains.from names: a run folder stands for its checkpoint.
fs::path start_file(const SceneDef& scene) {
  const fs::path p(scene.grains.from);
  std::error_code ec;
  return fs::is_directory(p, ec) ? p / run_file::kCheckpoint : p;
}

std::string read_bytes(const fs::path& file) {
  try {
    return read_grain_file_bytes(file);
  } catch (const GrainFileError& e) {
    throw SceneError(std::string(e.what()) + " (grains.from)");
  }
}

// The grains of a binary file (a dump, a checkpoint), in id order, as a table.
GrainTable table_of(const std::vector<std::uint32_t>& id, const std::vector<double>& x,
                    const std::vector<double>& y, const std::vector<double>& r,
                    const std::vector<double>& vx, const std::vector<double>& vy) {
  for (const auto* v : {&x, &y, &r, &vx, &vy})
    if (v->size() != id.size())
      throw SceneError("the grain arrays have unequal lengths (" + std::to_string(v->size()) +
                       " against " + std::to_string(id.size()) + " ids)");
  std::vector<std::size_t> order(id.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return id[a] < id[b]; });
  GrainTable t;
  for (const std::size_t i : order) {
    t.id.push_back(id[i]);
    t.x.push_back(x[i]), t.y.push_back(y[i]), t.radius.push_back(r[i]);
    t.vx.push_back(vx[i]), t.vy.push_back(vy[i]);
  }
  return t;
}

GrainTable read_table(const fs::path& file, const std::string& kind, const std::string& bytes) {
  const std::string name = file.string();
  try {
    if (kind == "lammps-data") return read_lammps_data(name, bytes);
    if (kind == "csv") return read_grain_csv(name, bytes);
    if (kind == "grain-dump") {
      const GrainFrame f = parse_grain_dump(bytes, name);
      GrainTable t = table_of(f.id, f.x, f.y, f.radius, f.vx, f.vy);
      t.xhi = f.width, t.yhi = f.length;  // the dump's cell, as a box
      return t;
    }
    const CheckpointHeader head = parse_checkpoint(bytes, name);  // magic, version, checksums
    Simulation::State st;
    LoopState loop;
    decode_run_state(std::string_view(bytes).substr(kCheckpointHeaderSize), name, st, loop,
                     head.version);
    const GrainStore& g = st.grains;
    return table_of(g.id, g.x, g.y, g.radius, g.vx, g.vy);
  } catch (const GrainFileError& e) {
    throw SceneError(e.what());
  } catch (const CheckpointError& e) {
    throw SceneError(std::string(e.what()) + " (grains.from)");
  } catch (const std::runtime_error& e) {  // the grain dump's reader
    throw SceneError(e.what());
  }
}

// The packing report of given grains: their area fraction and worst overlap (pairs and walls,
// over the mean diameter); calls `bad_pair(i, j, overlap / (r_i + r_j))` (j = -1: a wall) for
// each overlap, pairs found by a grid of cells 2 r_max wide.
template <class F>
PackingReport report_of(const GrainStore& g, double width, double length, F&& overlap) {
  const std::size_t n = g.size();
  PackingReport rep;
  rep.grains = n;
  double area = 0.0, r_max = 0.0, r_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    area += M_PI * g.radius[i] * g.radius[i];
    r_max = std::max(r_max, g.radius[i]);
    r_sum += g.radius[i];
  }
  rep.area_fraction = area / (width * length);
  // Cells at least 2 r_max wide (a pair's overlap is then within the 3 x 3 around each grain),
  // and about a grain each at most (a few grains in a wide cell make no billion cells).
  const double cell = std::max(2.0 * r_max, std::sqrt(width * length / static_cast<double>(n)));
  const long nx = std::max(1L, static_cast<long>(width / cell));
  const long ny = std::max(1L, static_cast<long>(length / cell));
  // Clamped before the conversion: a coordinate far outside the cell (or NaN) must not be cast.
  auto bin = [&](double v, double extent, long m) {
    const double b = v / extent * static_cast<double>(m);
    return !(b >= 0.0) ? 0L : b >= static_cast<double>(m - 1) ? m - 1 : static_cast<long>(b);
  };
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx * ny));
  for (std::size_t i = 0; i < n; ++i)
    cells[bin(g.y[i], length, ny) * nx + bin(g.x[i], width, nx)].push_back(i);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = g.radius[i];
    const double walls =
        std::max({r - g.x[i], g.x[i] + r - width, r - g.y[i], g.y[i] + r - length});
    if (walls > 0.0) worst = std::max(worst, walls), overlap(i, -1L, walls / (2.0 * r));
    const long bx = bin(g.x[i], width, nx), by = bin(g.y[i], length, ny);
    for (long cy = std::max(0L, by - 1); cy <= std::min(ny - 1, by + 1); ++cy)
      for (long cx = std::max(0L, bx - 1); cx <= std::min(nx - 1, bx + 1); ++cx)
        for (const std::size_t j : cells[cy * nx + cx]) {
          if (j <= i) continue;
          const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], rs = r + g.radius[j];
          const double d2 = dx * dx + dy * dy;
          if (d2 >= rs * rs) continue;
          const double ov = rs - std::sqrt(d2);
          worst = std::max(worst, ov);
          overlap(i, static_cast<long>(j), ov / rs);
        }
  }
  rep.worst_overlap_rel = n > 0 ? worst / (2.0 * r_sum / static_cast<double>(n)) : 0.0;
  return rep;
}

// Each grain finite, of positive radius and inside the cell; `at(i)` names grain i.
template <class At>
void check_grains(const GrainTable& t, double w, double l, At&& at) {
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    for (const double v : {t.x[i], t.y[i], t.radius[i], t.vx[i], t.vy[i]})
      if (!std::isfinite(v))
        throw SceneError(at(i) + ": a position, radius or velocity that is not a finite number");
    if (!(t.radius[i] > 0.0))
      throw SceneError(at(i) + ": radius " + number_for_message(t.radius[i]) +
                       " m: a radius must be positive");
    if (t.x[i] < 0.0 || t.x[i] > w || t.y[i] < 0.0 || t.y[i] > l)
      throw SceneError(at(i) + ": the grain at (" + number_for_message(t.x[i]) + ", " +
                       number_for_message(t.y[i]) +
                       ") m is outside the cell, 0 <= x <= " + number_for_message(w) +
                       " (cell.width), 0 <= y <= " + number_for_message(l) + " (cell.length)");
  }
}

// The kind of the file's bytes (grains.from_kind = auto: by the content), and their hash against
// a given grains.from_hash; fills both.
void check_start_file(SceneDef& scene, const StartFile& file) {
  if (scene.grains.from_kind == "auto")
    scene.grains.from_kind = grain_file_kind(scene.grains.from, file.bytes);
  Hasher h;
  h.add_bytes(file.bytes.data(), file.bytes.size());
  if (!scene.grains.from_hash.empty() && scene.grains.from_hash != h.hex())
    throw SceneError("key 'grains.from_hash': " + file.path.string() + " has the hash " + h.hex() +
                     ", the scene says " + scene.grains.from_hash +
                     " (the file changed since; give grains.from_hash = \"\" to take it as it is)");
  scene.grains.from_hash = h.hex();
}

}  // namespace

StartFile resolve_start_file(SceneDef& scene) {
  if (scene.grains.from.empty()) return {};
  // Absolute: the run's scene.toml must name the file wherever the run is continued from.
  scene.grains.from = fs::absolute(scene.grains.from).lexically_normal().string();
  if (scene.grains.from.size() > 1 && scene.grains.from.back() == '/') scene.grains.from.pop_back();
  // A relative path inside a folder whose name a scene file cannot hold (non-ASCII, a quote):
  // the run's scene.toml could not name it, so no resume or export could find it again.
  for (const char ch : scene.grains.from)
    if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f ||
        ch == '"' || ch == '\\')
      throw SceneError("key 'grains.from': the start file's absolute path " +
                       clip_for_message(scene.grains.from) +
                       " holds a character a scene file cannot (non-ASCII, a quote or a "
                       "backslash), so the run's scene.toml could not name it for a resume or an "
                       "export: give a path of printable ASCII (a link to the file will do)");
  StartFile file{start_file(scene), {}};
  file.bytes = read_bytes(file.path);
  check_start_file(scene, file);
  return file;
}

StartGrains load_start_grains(const SceneDef& scene_in, const StartFile* read) {
  SceneDef scene = scene_in;
  StartFile own;
  const StartFile* file = read;
  if (read && !read->path.empty() && read->path == start_file(scene)) {
    check_start_file(scene, *read);  // the hash of the bytes read, against the scene's
  } else {
    own = resolve_start_file(scene);
    file = &own;
  }
  if (scene.grains.initial_speed > 0.0)
    throw SceneError("key 'grains.initial_speed': must be 0 with grains.from (" +
                     file->path.string() + "): the grains start with the file's velocities");
  return start_grains_of(scene, file->path, scene.grains.from_kind, file->bytes);
}
// The radial cell: every grain's centre in the annulus (the box check above passed already).
template <class At>
void check_in_domain(const GrainTable& t, const SceneDef& scene, At&& at) {
  if (scene.cell.shape != "radial") return;
  const Domain dom = resolve_scene(scene).domain;
  for (std::size_t i = 0; i < t.x.size(); ++i)
    if (!dom.walls.holds(t.x[i], t.y[i], 0.0))
      throw SceneError(at(i) + ": the grain is outside the radial cell (r = " +
                       number_for_message(std::hypot(t.x[i] - dom.cx, t.y[i] - dom.cy)) +
                       " m from its centre; grains lie between cell.hole_radius = " +
                       number_for_message(dom.hole_radius) +
                       " m and cell.radius = " + number_for_message(dom.outer_radius) + " m)");
}

StartGrains start_grains_of(const SceneDef& scene, const fs::path& file, const std::string& kind,
                            const std::string& bytes) {
  const std::string name = file.string();
  const GrainTable t = read_table(file, kind, bytes);
  const std::size_t n = t.x.size();
  // Where grain i came from, for the messages.
  auto at = [&](std::size_t i) {
    if (!t.line.empty()) return name + ":" + std::to_string(t.line[i]);
    return name + ": grain id " + std::to_string(t.id[i]);
  };
  if (n == 0) throw SceneError(name + ": no grains (grains.from)");
  if (n > 0xFFFFFFFFULL) throw SceneError(name + ": more grains than grain ids count (4e9)");
  if (t.line.empty()) {  // a binary file: its ids must be distinct, its numbers finite
    for (std::size_t i = 1; i < n; ++i)
      if (t.id[i] == t.id[i - 1]) throw SceneError(at(i) + ": the id is listed twice");
  }
  const double w = scene.cell.width, l = scene.cell.length;
  // A LAMMPS data file's box, or a grain dump's cell, must be the scene's: a 4 mm packing in a
  // 2 cm cell would run as a block in a corner of an empty cell, with no word said.
  const double bx0 = t.xlo, bx1 = t.xhi, by0 = t.ylo, by1 = t.yhi;
  const bool has_box = bx1 > bx0 || by1 > by0;
  const double tol = 1e-9 * std::max(w, l);
  if (has_box && (std::abs(bx0) > tol || std::abs(by0) > tol || std::abs(bx1 - w) > tol ||
                  std::abs(by1 - l) > tol))
    throw SceneError(
        name + ": the file's box is x " + number_for_message(bx0) + " to " +
        number_for_message(bx1) + " m, y " + number_for_message(by0) + " to " +
        number_for_message(by1) + " m; the cell is x 0 to " + number_for_message(w) +
        " m (cell.width), y 0 to " + number_for_message(l) + " m (cell.length)" +
        (std::abs(bx0) <= tol && std::abs(by0) <= tol
             ? ": give the file's cell, --set cell.width=" + number_for_message(bx1) +
                   " --set cell.length=" + number_for_message(by1)
             : ": aerofrac's cell starts at 0; shift the file's grains and box there"));
  check_grains(t, w, l, at);
  check_in_domain(t, scene, at);
  StartGrains s;
  GrainStore& g = s.grains;
  g.resize(n);  // ids 0..n-1 in file order
  g.x = t.x, g.y = t.y, g.radius = t.radius, g.vx = t.vx, g.vy = t.vy;
  s.report = report_of(g, w, l, [&](std::size_t i, long j, double rel) {
    if (rel <= kMaxStartOverlap) return;
    // The later grain of the pair in file order, against the earlier one.
    throw SceneError(
        (j < 0 ? at(i) + ": the grain overlaps a wall"
               : at(static_cast<std::size_t>(j)) + ": the grain overlaps the one of " + at(i)) +
        fmt::format(" by {:.3g}% of their mean diameter; the limit is {:g}%", 100.0 * rel,
                    100.0 * kMaxStartOverlap));
  });
  return s;
}

StartGrains start_from_state(const Simulation::State& state, const SceneDef& scene,
                             const std::string& name) {
  const GrainStore& c = state.grains;
  const GrainTable t = table_of(c.id, c.x, c.y, c.radius, c.vx, c.vy);
  // A checkpoint's grains passed the watchdog when it was written; a crafted one's did not.
  auto at = [&](std::size_t i) { return name + ": grain id " + std::to_string(t.id[i]); };
  check_grains(t, scene.cell.width, scene.cell.length, at);
  check_in_domain(t, scene, at);
  StartGrains s;
  s.grains.resize(t.x.size());
  s.grains.x = t.x, s.grains.y = t.y, s.grains.radius = t.radius;
  s.grains.vx = t.vx, s.grains.vy = t.vy;
  s.report = report_of(s.grains, scene.cell.width, scene.cell.length, [](auto, auto, auto) {});
  return s;
}

}  // namespace af::run
