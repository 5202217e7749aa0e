#include "scene/scene_parser.hpp"

#include <toml++/toml.h>
#include <charconv>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string_view>

#include "scene/scene_keys.hpp"

namespace af {
namespace {

// Where each key's value came from, so that validation errors can point at the line.
using Origins = std::map<std::string, std::string>;

std::string where(const std::string& file, const toml::source_region& src) {
  return file + ":" + std::to_string(src.begin.line);
}

std::string describe_allowed(const SceneKey& key) {
  std::ostringstream os;
  if (std::holds_alternative<double*>(key.target) || std::holds_alternative<int*>(key.target)) {
    os << (std::holds_alternative<int*>(key.target) ? "an integer" : "a number");
    os << " in " << (key.min_exclusive ? "(" : "[") << key.min << ", " << key.max << "]";
    if (!key.unit.empty()) os << " " << key.unit;
  } else if (std::holds_alternative<bool*>(key.target)) {
    os << "true or false";
  } else if (std::holds_alternative<std::uint64_t*>(key.target)) {
    os << "a non-negative integer";
  } else if (key.choices.empty()) {
    os << "a string of printable ASCII without \" or \\";
  } else {
    os << "one of";
    for (const auto& c : key.choices) os << " \"" << c << "\"";
  }
  return os.str();
}

[[noreturn]] void fail(const std::string& at, const std::string& key, const std::string& what,
                       const SceneKey* k) {
  std::string msg = at + ": key '" + key + "': " + what;
  if (k) msg += "; allowed: " + describe_allowed(*k);
  throw SceneError(msg);
}

bool in_range(const SceneKey& k, double v) {
  if (!std::isfinite(v)) return false;
  if (k.min_exclusive ? v <= k.min : v < k.min) return false;
  return v <= k.max;
}

// Assigns one TOML value to its key, checking type and range.
void assign(const SceneKey& k, const toml::node& node, const std::string& at) {
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          std::optional<double> v;
          if (auto i = node.as_integer()) v = static_cast<double>(i->get());
          if (auto f = node.as_floating_point()) v = f->get();
          if (!v) fail(at, k.name, "wrong type, expected a number", &k);
          if (!in_range(k, *v))
            fail(at, k.name, "value " + number_for_message(*v) + " out of range", &k);
          *p = *v;
        } else if constexpr (std::is_same_v<T, int>) {
          auto i = node.as_integer();
          if (!i) fail(at, k.name, "wrong type, expected an integer", &k);
          if (!in_range(k, static_cast<double>(i->get())))
            fail(at, k.name, "value " + std::to_string(i->get()) + " out of range", &k);
          *p = static_cast<int>(i->get());
        } else if constexpr (std::is_same_v<T, bool>) {
          auto b = node.as_boolean();
          if (!b) fail(at, k.name, "wrong type, expected a boolean", &k);
          *p = b->get();
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          auto i = node.as_integer();
          if (!i || i->get() < 0) fail(at, k.name, "wrong type or negative", &k);
          *p = static_cast<std::uint64_t>(i->get());
        } else {
          auto s = node.as_string();
          if (!s) fail(at, k.name, "wrong type, expected a string", &k);
          bool ok = k.choices.empty();
          for (const auto& c : k.choices) ok = ok || c == s->get();
          // Free text (a path) is written back between quotes as it is: nothing to escape.
          for (const char ch : s->get())
            ok = ok && static_cast<unsigned char>(ch) >= 0x20 &&
                 static_cast<unsigned char>(ch) < 0x7f && ch != '"' && ch != '\\';
          if (!ok) fail(at, k.name, "value \"" + clip_for_message(s->get()) + "\" not allowed", &k);
          *p = s->get();
        }
      },
      k.target);
}

const SceneKey* find_key(const std::vector<SceneKey>& keys, const std::string& name) {
  for (const auto& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

void apply_table(SceneDef& def, const toml::table& root, const std::string& file,
                 Origins& origins) {
  auto keys = scene_keys(def);
  for (const auto& [section, node] : root) {
    const std::string sec(section.str());
    const auto* table = node.as_table();
    if (!table)
      throw SceneError(where(file, node.source()) + ": key '" + clip_for_message(sec) +
                       "': expected a section such as [cell], [grains], [plates], [gas], [run], "
                       "[render]");
    for (const auto& [name, value] : *table) {
      const std::string full = sec + "." + std::string(name.str());
      const SceneKey* k = find_key(keys, full);
      if (!k) {
        throw SceneError(where(file, value.source()) + ": unknown key '" + clip_for_message(full) +
                         "' (see `aerofrac keys` for every key)");
      }
      assign(*k, value, where(file, value.source()));
      // A start file named in a scene file is found beside it, as a sweep file's scenes are.
      if (full == "grains.from" && !def.grains.from.empty() &&
          std::filesystem::path(def.grains.from).is_relative())
        def.grains.from = (std::filesystem::path(file).parent_path() / def.grains.from)
                              .lexically_normal()
                              .string();
      origins[full] = where(file, value.source());
    }
  }
}

// toml++ 3.3 (Debian's) reaches __builtin_unreachable() on some non-ASCII bytes outside
// comments (found by scripts/fuzz-scene; upstream issues 190 and 295): undefined behaviour, so
// such text never reaches it. Scene files are ASCII (units are written um, not the micro sign);
// comments may hold anything. Returns the 1-based line of the first offending byte, or 0.
int non_ascii_line(std::string_view s) {
  enum { code, comment, basic, literal, ml_basic, ml_literal } st = code;
  int line = 1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n') ++line;
    if (st == comment) {
      if (c == '\n') st = code;
      continue;
    }
    if (c >= 0x80) return line;
    switch (st) {
      case code:
        if (c == '#')
          st = comment;
        else if (s.substr(i, 3) == "\"\"\"")
          st = ml_basic, i += 2;
        else if (s.substr(i, 3) == "'''")
          st = ml_literal, i += 2;
        else if (c == '"')
          st = basic;
        else if (c == '\'')
          st = literal;
        break;
      case basic:
      case ml_basic:
        if (c == '\\' && i + 1 < s.size() && s[i + 1] != '\n')
          ++i;
        else if (st == basic && (c == '"' || c == '\n'))
          st = code;
        else if (st == ml_basic && s.substr(i, 3) == "\"\"\"")
          st = code, i += 2;
        break;
      case literal:
        if (c == '\'' || c == '\n') st = code;
        break;
      case ml_literal:
        if (s.substr(i, 3) == "'''") st = code, i += 2;
        break;
      case comment:
        break;
    }
  }
  return 0;
}

// The first byte of s that is a control character (a newline would cut a --set value short
// where toml++ stops reading), or npos.
std::size_t control_at(std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) return i;
  }
  return std::string_view::npos;
}

// %.17g with a decimal point or exponent: TOML reads it back as the same double.
std::string fmt_double_exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::optional<double> number_with_unit(std::string_view text, std::string_view si_unit) {
  struct Prefix {
    std::string_view name;
    int exponent;
  };
  static constexpr Prefix kPrefixes[] = {{"", 0}, {"k", 3}, {"M", 6}, {"m", -3}, {"u", -6}};
  std::size_t end = text.size();
  while (end > 0 && std::isalpha(static_cast<unsigned char>(text[end - 1]))) --end;
  const std::string_view number = text.substr(0, end), unit = text.substr(end);
  int shift = 0;
  bool known = unit.empty();
  for (const Prefix& p : kPrefixes)
    if (!known && !si_unit.empty() && unit.size() == p.name.size() + si_unit.size() &&
        unit.substr(0, p.name.size()) == p.name && unit.substr(p.name.size()) == si_unit) {
      // Only the prefixes a quantity of this unit is written with: ms and us, mm and um, kPa and
      // MPa.
      const bool fits = p.exponent == 0 || (si_unit == "Pa" ? p.exponent > 0 : p.exponent < 0);
      if (fits) known = true, shift = p.exponent;
    }
  if (!known || number.empty()) return std::nullopt;
  // The exponent moved in the text: "1.1ms" reads as "1.1e-3" would, to the same double.
  const std::size_t e = number.find_first_of("eE");
  long exponent = shift;
  std::string mantissa(number.substr(0, e));
  if (e != std::string_view::npos) {
    const std::string_view ex = number.substr(e + 1);
    long v = 0;
    const auto [ptr, ec] =
        std::from_chars(ex.data() + (ex.starts_with('+') ? 1 : 0), ex.data() + ex.size(), v);
    if (ec != std::errc() || ptr != ex.data() + ex.size()) return std::nullopt;
    exponent += v;
  }
  const std::string rebuilt = mantissa + "e" + std::to_string(exponent);
  double out = 0.0;
  const char* b = rebuilt.data();
  if (*b == '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, rebuilt.data() + rebuilt.size(), out);
  if (ec != std::errc() || ptr != rebuilt.data() + rebuilt.size() || !std::isfinite(out))
    return std::nullopt;
  return out;
}

namespace {

void apply_override(SceneDef& def, const std::string& kv, Origins& origins) {
  const auto eq = kv.find('=');
  const std::string at = "--set " + clip_for_message(kv);
  if (eq == std::string::npos || eq == 0)
    throw SceneError(at + ": expected key=value, e.g. --set gas.injection_pressure=1.5e5");
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  const std::string key_text = clip_for_message(key);
  if (const auto c = control_at(key); c != std::string::npos)
    throw SceneError("--set " + key_text + ": the key holds a control character (byte " +
                     std::to_string(c + 1) + "); keys are printable ASCII such as gas.p0");
  auto keys = scene_keys(def);
  const SceneKey* k = find_key(keys, key);
  if (!k) throw SceneError(at + ": unknown key '" + key_text + "' (see `aerofrac keys`)");
  if (const auto c = control_at(value); c != std::string::npos)
    fail("--set " + key, key,
         "the value holds a control character (byte " + std::to_string(c + 1) + " of the value: " +
             clip_for_message(value) + "); a value is one line of printable ASCII",
         k);
  for (char ch : kv)
    if (static_cast<unsigned char>(ch) >= 0x80)
      throw SceneError(at + ": non-ASCII character; scene values are ASCII");
  // A number with its unit (--set run.end_time=5ms, gas.injection_pressure=200kPa): the key's
  // own SI unit, or a prefixed one, as `montage --times` takes times.
  std::string text = value;
  if (std::holds_alternative<double*>(k->target) && !value.empty() &&
      std::isalpha(static_cast<unsigned char>(value.back())) &&
      (std::isdigit(static_cast<unsigned char>(value.front())) || value.front() == '.' ||
       ((value.front() == '-' || value.front() == '+') && value.size() > 1 &&
        std::isdigit(static_cast<unsigned char>(value[1]))))) {
    const std::optional<double> v = number_with_unit(value, k->unit);
    if (!v)
      fail(at, key,
           "'" + clip_for_message(value) + "' is not a number in " +
               (k->unit.empty() ? std::string("no unit") : k->unit) +
               (k->unit == "s"    ? " (or ms, us)"
                : k->unit == "m"  ? " (or mm, um)"
                : k->unit == "Pa" ? " (or kPa, MPa)"
                                  : ""),
           k);
    text = fmt_double_exact(*v);
  }
  toml::table t;
  try {
    t = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    if (!std::holds_alternative<std::string*>(k->target))
      fail(at, key, "'" + clip_for_message(value) + "' is not a valid value", k);
    t = toml::table{{"v", value}};  // bare words are strings: --set gas.solver=implicit
  }
  if (std::holds_alternative<std::string*>(k->target) && !t["v"].is_string())
    t = toml::table{{"v", value}};
  assign(*k, *t.get("v"), at);
  origins[key] = at;
}

std::string origin_of(const Origins& o, const std::string& key) {
  auto it = o.find(key);
  return it == o.end() ? std::string("built-in default") : it->second;
}

[[noreturn]] void bad_key(const Origins& o, const std::string& key, const std::string& what) {
  throw SceneError(origin_of(o, key) + ": key '" + key + "': " + what);
}

// The radial cell's own checks: the hole inside the rim, an annulus grains fit in, a hole the
// gas grid resolves.
void validate_radial(const SceneDef& d, const Origins& o) {
  if (d.cell.shape != "radial") return;
  const double d_max = d.grains.diameter * (1.0 + d.grains.polydispersity);
  auto bad = [&](const std::string& key, const std::string& what) { bad_key(o, key, what); };
  if (d.cell.hole_radius >= 0.5 * d.cell.radius)
    bad("cell.hole_radius",
        "must be under half of cell.radius (" + number_for_message(d.cell.radius) + " m)");
  if (d.cell.radius - d.cell.hole_radius < 4.0 * d_max)
    bad("cell.radius",
        "the annulus between the hole and the rim is narrower than four of the "
        "largest grains (d_max = " +
            number_for_message(d_max) + " m)");
  // The hole must hold cells of the gas grid, or no face of the grid is the inlet.
  if (d.gas.mode != "off" && d.cell.hole_radius < grid_spacing(d))
    bad("cell.hole_radius",
        "is " + number_for_message(d.cell.hole_radius) +
            " m, less than a gas cell (gas.dx resolved: " + number_for_message(grid_spacing(d)) +
            " m): the hole would have no cell on the gas grid");
}

// Checks that involve several keys; single-key ranges were checked on assignment.
void validate(const SceneDef& d, const Origins& o) {
  constexpr double kStiffnessPerLoadMin = 150.0;  // k >= 150 h P_I (tests/extremes)
  const double d_max = d.grains.diameter * (1.0 + d.grains.polydispersity);
  auto bad = [&](const std::string& key, const std::string& what) { bad_key(o, key, what); };
  validate_radial(d, o);
  if (d.cell.width < 2.0 * d_max || d.cell.length < 2.0 * d_max)
    bad("cell.width", "the cell (" + number_for_message(d.cell.width) + " x " +
                          number_for_message(d.cell.length) +
                          " m) is too small for two of the largest grains (d_max = " +
                          number_for_message(d_max) + " m)");
  // Tsuji's dashpot is solved for e (grains/contact_law.hpp); below 0.05 the contact hardly
  // separates and the solve would take seconds.
  if (d.grains.contact_law == "hertz" && d.grains.restitution < 0.05)
    bad("grains.restitution", "must be at least 0.05 with grains.contact_law = \"hertz\"");
  if (d.grains.diameter * (1.0 + d.grains.polydispersity) > d.cell.gap * 10.0)
    bad("grains.diameter", "grains must be smaller than ten plate gaps");
  const double dx = grid_spacing(d);
  if (d.gas.mode != "off" && (dx > 0.5 * d.cell.width || dx > 0.5 * d.cell.length))
    bad("gas.dx", "the gas grid needs at least 2 cells across the cell (dx = " +
                      number_for_message(dx) + " m)");
  const double w = kernel_width(d);
  // Derived lengths (3 d, ...) in four digits: exactness is no help to the reader here.
  auto approx = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  if (d.gas.mode != "off" && w < d.grains.diameter * (1.0 - 1e-9))
    bad(d.gas.kernel_width > 0.0 ? "gas.kernel_width" : "gas.dx",
        "the averaging kernel (" + approx(w) + " m) must be at least one mean grain diameter (" +
            number_for_message(d.grains.diameter) +
            " m): rho_s and u are averages over several grains");
  if (d.gas.mode != "off" && dx > w * (1.0 + 1e-9))
    bad("gas.dx", "is " + approx(dx) + " m, wider than gas.kernel_width (" + approx(w) +
                      " m): the grid's cloud-in-cell deposit already averages over dx; refine "
                      "the grid below the kernel, or widen the kernel");
  // An explicit stiffness must carry the gas load: a grain column bears about P_I h d, so the
  // static overlap is about P_I h / k of d, and the impacts of grains the gas accelerated
  // multiply it by about 8 (a fixed 3e4 N/m saw transient overlaps of 5% at 2e5 Pa and 8% at
  // 3e5 Pa, where the static estimate is 0.7% and 1%), by up to 18 in the loosest packing of
  // tests/extremes (5.9% at 300 h P_I, rho_s0 = 0.30). The linear contact model of rigid grains
  // holds while overlaps stay a few percent of d; refuse where the static estimate exceeds 2/3%
  // (transients ~5%, up to ~12% in loose packings): k >= 150 h P_I. Between that and the
  // automatic rule (300 h P_I) the scene runs with a warning (scene_warnings).
  if (d.grains.stiffness > 0.0 && d.gas.mode != "off" && d.grains.mode == "moving") {
    const double k_min = kStiffnessPerLoadMin * d.gas.injection_pressure * d.cell.gap;
    if (d.grains.stiffness < k_min * (1.0 - 1e-9)) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "%g N/m is too soft for gas.injection_pressure = %g Pa: the estimated static "
                    "overlap P_I h / k = %.3g of the diameter is above the contact model's limit "
                    "2/3%% (transients reach ~8x that); the limit is k >= 150 h P_I = %g N/m, or "
                    "0 "
                    "(auto, 300 h max(P_I, 1e5 Pa))",
                    d.grains.stiffness, d.gas.injection_pressure,
                    d.gas.injection_pressure * d.cell.gap / d.grains.stiffness, k_min);
      bad("grains.stiffness", buf);
    }
  }
  if (d.run.tip_stall_fraction > 0.0 && d.run.stop_after_tip_stall <= 0.0)
    bad("run.tip_stall_fraction",
        "is a fraction of the tip's growth over run.stop_after_tip_stall, which is 0 (off): set "
        "run.stop_after_tip_stall to the window (s), or this key to 0");
  if (d.grains.from.empty() && (d.grains.from_kind != "auto" || !d.grains.from_hash.empty()))
    bad(d.grains.from_hash.empty() ? "grains.from_kind" : "grains.from_hash",
        "is given without grains.from (the file to start from)");
  if (!d.grains.from_hash.empty() &&
      (d.grains.from_hash.size() != 16 ||
       d.grains.from_hash.find_first_not_of("0123456789abcdef") != std::string::npos))
    bad("grains.from_hash", "\"" + clip_for_message(d.grains.from_hash) +
                                "\" is not 16 lower-case hex digits (an FNV-1a 64 hash)");
  const double n_grains = (1.5 * d.grains.rho_s0) * d.cell.width * d.cell.length /
                          (M_PI * 0.25 * d.grains.diameter * d.grains.diameter);
  // Whether they fit in memory is the run's preflight to say (it knows the machine); here only
  // what no machine can run: no grain at all (dt would follow from no contact), or more than
  // the grain ids count.
  if (n_grains < 1.0)
    bad("grains.rho_s0", "the " + number_for_message(d.cell.width) + " x " +
                             number_for_message(d.cell.length) +
                             " m cell holds no grain at this solid fraction and diameter "
                             "(expected " +
                             number_for_message(n_grains) + ")");
  if (n_grains > 4.0e9)
    bad("cell.width", "the scene would hold " + std::to_string(static_cast<long long>(n_grains)) +
                          " grains; grain ids count to 4e9");
}

// The radial cell's box is 2 R x 2 R: cell.width and cell.length follow cell.radius, and a
// value given for either must be that one (a resolved scene.toml carries it).
void derive_box(SceneDef& def, const Origins& o) {
  if (def.cell.shape != "radial") return;
  const double side = 2.0 * def.cell.radius;
  for (auto [key, value] :
       {std::pair{"cell.width", &def.cell.width}, std::pair{"cell.length", &def.cell.length}}) {
    if (o.count(key) && *value != side)
      throw SceneError(origin_of(o, key) + ": key '" + key + "': the radial cell's box is 2 " +
                       "cell.radius = " + number_for_message(side) + " m; leave " + key +
                       " out (it follows cell.radius)");
    *value = side;
  }
  // A resolved scene.toml writes them at their default (true): only a sealed end is refused.
  for (auto [key, open] : {std::pair{"gas.inlet_open", def.gas.inlet_open},
                           std::pair{"gas.outlet_open", def.gas.outlet_open}})
    if (!open)
      throw SceneError(origin_of(o, key) + ": key '" + key +
                       "': the channel's ends; the radial cell's hole is its inlet and its rim "
                       "is cell.rim");
}

SceneDef finish(SceneDef def, Origins& origins, const std::vector<std::string>& overrides) {
  for (const auto& kv : overrides) apply_override(def, kv, origins);
  derive_box(def, origins);
  validate(def, origins);
  return def;
}

}  // namespace

std::string clip_for_message(std::string_view s, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (out.size() >= max) return out + "...";
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c >= 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string number_for_message(double v) {
  // %.6g (0.0001, -50000, 1e+308), with more digits only when needed to read back as v.
  char buf[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v || !std::isfinite(v)) break;
  }
  return buf;
}

std::string read_scene_file(const std::filesystem::path& file, std::string_view kind) {
  const std::string name = file.string();
  const std::string k(kind);
  // "the scene must be ...", "the sweep file must be ...".
  const std::string subject = k == "scene" ? "the scene" : "the " + k + " file";
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below as not a file.
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw SceneError(name + ": cannot open the " + k + " file: " + std::strerror(err));
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    throw SceneError(name + ": cannot read the " + k + " file: " + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    const char* what = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw SceneError(name + ": " + subject + " must be a regular TOML file, this is " +
                     std::string(what));
  }
  const auto too_big = [&] {
    return SceneError(name + ": the " + k + " file is larger than " +
                      std::to_string(kMaxSceneFileBytes) + " bytes (1 MiB), the limit for a " + k +
                      " file");
  };
  if (static_cast<std::uint64_t>(st.st_size) > kMaxSceneFileBytes) throw too_big();
  // The size is read again as the bytes come: a file that grows while it is read stops at the cap.
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      throw SceneError(name + ": cannot read the " + k + " file: " + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxSceneFileBytes) throw too_big();
  }
  return text;
}

SceneDef load_scene_text(const std::string& text, const std::string& name,
                         const std::vector<std::string>& overrides) {
  SceneDef def = default_scene_def();
  Origins origins;
  if (const int line = non_ascii_line(text))
    throw SceneError(name + ":" + std::to_string(line) +
                     ": non-ASCII character outside a comment (scene files are ASCII: write um, "
                     "not the micro sign)");
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw SceneError(name + ":" + std::to_string(e.source().begin.line) +
                     ": malformed TOML: " + std::string(e.description()));
  }
  apply_table(def, root, name, origins);
  return finish(def, origins, overrides);
}

SceneDef load_scene(const std::optional<std::filesystem::path>& file,
                    const std::vector<std::string>& overrides) {
  if (!file) {
    Origins origins;
    return finish(default_scene_def(), origins, overrides);
  }
  return load_scene_text(read_scene_file(*file), file->string(), overrides);
}

std::vector<std::string> scene_warnings(const SceneDef& d) {
  std::vector<std::string> out;
  if (d.grains.stiffness > 0.0 && d.gas.mode != "off" && d.grains.mode == "moving") {
    const double k_auto = 300.0 * d.gas.injection_pressure * d.cell.gap;
    if (d.grains.stiffness < k_auto * (1.0 - 1e-9)) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "grains.stiffness = %g N/m is below the automatic rule 300 h P_I = %g N/m: "
                    "the static overlap estimate is %.2g%% of d (auto: 0.33%%) and transients "
                    "reach ~8x that; the watchdog reports the worst overlap at every output",
                    d.grains.stiffness, k_auto,
                    100.0 * d.gas.injection_pressure * d.cell.gap / d.grains.stiffness);
      out.push_back(buf);
    }
  }
  return out;
}

// The shortest text that reads back to the same double (6e-3, not 0.0060000000000000001): plain
// digits between 1e-3 and 1e7 (200000.0, 0.006), an exponent outside (1e-04), always with a
// decimal point or exponent so that TOML reads a float.
static std::string toml_double(double v) {
  char buf[64];
  const double a = std::abs(v);
  const bool plain = a == 0.0 || (a >= 1e-3 && a < 1e7);
  const auto r = std::to_chars(buf, buf + sizeof buf, v,
                               plain ? std::chars_format::fixed : std::chars_format::scientific);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {

// "section.key" -> value text of a resolved scene, in the text's order.
std::vector<std::pair<std::string, std::string>> resolved_values(const SceneDef& d) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(resolved_scene_toml(d, SceneText::readable));
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    std::string value = line.substr(eq + 3);
    value = value.substr(0, value.find("  # "));
    out.emplace_back(section + "." + line.substr(0, eq), value);
  }
  return out;
}

}  // namespace

SceneDifference first_scene_difference(const SceneDef& a, const SceneDef& b) {
  const auto va = resolved_values(a), vb = resolved_values(b);
  auto find = [](const auto& v, const std::string& key) -> const std::string* {
    for (const auto& [k, val] : v)
      if (k == key) return &val;
    return nullptr;
  };
  for (const auto& [k, val] : va) {
    const std::string* other = find(vb, k);
    if (!other || *other != val) return {k, val, other ? *other : "(not set)"};
  }
  for (const auto& [k, val] : vb)
    if (!find(va, k)) return {k, "(not set)", val};
  return {};
}

std::string resolved_scene_toml(const SceneDef& def_in, SceneText style) {
  const bool readable = style == SceneText::readable;
  SceneDef def = def_in;
  const std::map<std::string, double> auto_values = {{"grains.stiffness", effective_stiffness(def)},
                                                     {"gas.kernel_width", kernel_width(def)},
                                                     {"gas.dx", grid_spacing(def)},
                                                     {"gas.kappa_cap", kappa_cap(def)}};
  std::ostringstream os;
  os << "# aerofrac resolved scene: every key with the value this run used\n";
  std::string section;
  for (const auto& k : scene_keys(def)) {
    // Keys added after checkpoint format 3 leave the canonical text (the checkpoints' scene
    // hash) while at their default, so that runs made before them still resume.
    if (!readable && k.name == "run.dump_grains" && !def.run.dump_grains) continue;
    if (!readable && k.name == "run.figures" && !def.run.figures) continue;
    if (!readable && k.name == "cell.curved_boundary" && def.cell.curved_boundary == "staircase")
      continue;
    if (!readable && k.name == "run.metrics_interval" && def.run.metrics_interval == 0.0) continue;
    if (!readable && k.name == "run.tip_stall_fraction" && def.run.tip_stall_fraction == 0.0)
      continue;
    if (!readable && k.name == "grains.contact_law" && def.grains.contact_law == "linear") continue;
    if (!readable && k.name == "numerics.path" && def.numerics.path == "reference") continue;
    // The channel writes none of the radial cell's keys, in either style: a channel's scene
    // text (and its checkpoints' scene hash) is what it was before the radial cell existed.
    if (def.cell.shape == "channel" &&
        (k.name == "cell.shape" || k.name == "cell.radius" || k.name == "cell.hole_radius" ||
         k.name == "cell.rim" || k.name == "cell.curved_boundary"))
      continue;
    // A generated packing (no grains.from) writes none of the start-file keys, in either style.
    if (k.name.starts_with("grains.from") && def.grains.from.empty()) continue;
    const auto dot = k.name.find('.');
    const std::string sec = k.name.substr(0, dot), key = k.name.substr(dot + 1);
    if (sec != section) {
      os << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    os << key << " = ";
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double>) {
            if (readable) {
              os << toml_double(*p);
            } else {
              char buf[64];
              std::snprintf(buf, sizeof buf, "%.17g", *p);
              std::string s = buf;
              if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
              os << s;
            }
          } else if constexpr (std::is_same_v<T, bool>) {
            os << (*p ? "true" : "false");
          } else if constexpr (std::is_same_v<T, std::string>) {
            os << '"' << *p << '"';
          } else {
            os << *p;
          }
        },
        k.target);
    os << "  # " << (k.unit.empty() ? "" : k.unit + ", ") << k.doc;
    // A key left at 0 = auto says what the run used, so the file tells the whole story.
    const auto used = auto_values.find(k.name);
    const auto* const* value = std::get_if<double*>(&k.target);
    if (readable && used != auto_values.end() && value && **value == 0.0)
      os << "; this run used " << toml_double(used->second);
    os << "\n";
  }
  return os.str();
}

std::string scene_keys_markdown() {
  SceneDef def = default_scene_def();
  std::ostringstream os;
  os << "| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const auto& k : scene_keys(def)) {
    os << "| `" << k.name << "` | ";
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, bool>)
            os << (*p ? "true" : "false");
          else if constexpr (std::is_same_v<T, std::string>)
            os << '"' << *p << '"';
          else
            os << *p;
        },
        k.target);
    // A | inside a cell would end it (|F_I| in plates.stress): escaped for Markdown.
    std::string doc;
    for (const char c : k.doc) doc += c == '|' ? std::string("\\|") : std::string(1, c);
    os << " | " << k.unit << " | " << describe_allowed(k) << " | " << doc << " |\n";
  }
  return os.str();
}

}  // namespace af
