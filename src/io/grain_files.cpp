#include "io/grain_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>

#include "io/checkpoint.hpp"

namespace af {
namespace {

// One field of a line and where it starts (1-based column).
struct Field {
  std::string_view text;
  int column = 0;
};

[[noreturn]] void fail(const std::string& name, long line, const std::string& what) {
  throw GrainFileError(name + ":" + std::to_string(line) + ": " + what);
}

std::string quoted(std::string_view s) {
  std::string out = "'";
  for (char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out + (s.size() > 40 ? "...'" : "'");
}

// A number the strict way: the whole field, finite.
double number(const std::string& name, long line, const Field& f, const char* what) {
  const char* b = f.text.data();
  const char* e = b + f.text.size();
  if (b != e && *b == '+') ++b;  // from_chars refuses a leading '+'
  double v = 0.0;
  auto [p, ec] = std::from_chars(b, e, v);
  const std::string at = name + ":" + std::to_string(line) + ":" + std::to_string(f.column) + ": ";
  if (f.text.empty()) throw GrainFileError(at + what + ": empty field, expected a number");
  if (ec != std::errc() || p != e)
    throw GrainFileError(at + what + ": " + quoted(f.text) + " is not a number");
  if (!std::isfinite(v))
    throw GrainFileError(at + what + ": " + quoted(f.text) + " is not a finite number");
  return v;
}

std::int64_t integer(const std::string& name, long line, const Field& f, const char* what) {
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(f.text.data(), f.text.data() + f.text.size(), v);
  if (f.text.empty() || ec != std::errc() || p != f.text.data() + f.text.size())
    throw GrainFileError(name + ":" + std::to_string(line) + ":" + std::to_string(f.column) + ": " +
                         what + ": " + quoted(f.text) + " is not an integer");
  return v;
}

std::vector<Field> split_space(std::string_view s) {
  std::vector<Field> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > b) out.push_back({s.substr(b, i - b), static_cast<int>(b) + 1});
  }
  return out;
}

std::vector<Field> split_comma(std::string_view s) {
  std::vector<Field> out;
  std::size_t b = 0;
  for (;;) {
    const std::size_t c = std::min(s.find(',', b), s.size());
    std::size_t lo = b, hi = c;
    while (lo < hi && (s[lo] == ' ' || s[lo] == '\t')) ++lo;
    while (hi > lo && (s[hi - 1] == ' ' || s[hi - 1] == '\t' || s[hi - 1] == '\r')) --hi;
    out.push_back({s.substr(lo, hi - lo), static_cast<int>(lo) + 1});
    if (c == s.size()) break;
    b = c + 1;
  }
  return out;
}

// Calls fn(line_number, line) for each line of text.
template <class F>
void for_each_line(std::string_view text, F&& fn) {
  long n = 0;
  std::size_t b = 0;
  while (b < text.size()) {
    const std::size_t e = std::min(text.find('\n', b), text.size());
    fn(++n, text.substr(b, e - b));
    b = e + 1;
  }
}

std::string_view before_comment(std::string_view s) {
  return s.substr(0, std::min(s.find('#'), s.size()));
}

// The section keywords of a LAMMPS data file (its read_data manual). A line inside a section
// that starts with anything else is an error, as LAMMPS makes it: taken as a section, it would
// drop every later atom without a word.
bool is_lammps_section(std::string_view line) {
  static constexpr std::string_view kSections[] = {"Atoms",
                                                   "Velocities",
                                                   "Masses",
                                                   "Ellipsoids",
                                                   "Lines",
                                                   "Triangles",
                                                   "Bodies",
                                                   "Bonds",
                                                   "Angles",
                                                   "Dihedrals",
                                                   "Impropers",
                                                   "Pair Coeffs",
                                                   "PairIJ Coeffs",
                                                   "Bond Coeffs",
                                                   "Angle Coeffs",
                                                   "Dihedral Coeffs",
                                                   "Improper Coeffs",
                                                   "BondBond Coeffs",
                                                   "BondAngle Coeffs",
                                                   "MiddleBondTorsion Coeffs",
                                                   "EndBondTorsion Coeffs",
                                                   "AngleTorsion Coeffs",
                                                   "AngleAngleTorsion Coeffs",
                                                   "BondBond13 Coeffs",
                                                   "AngleAngle Coeffs"};
  std::string_view s = line;
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  for (const std::string_view k : kSections)
    if (s == k) return true;
  return false;
}

bool is_number_start(std::string_view s) {
  return !s.empty() && (std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-' ||
                        s[0] == '+' || s[0] == '.');
}

}  // namespace

std::string grain_file_kind(const std::filesystem::path& path, std::string_view head) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "checkpoint";
  if (head.size() >= 8 && std::memcmp(head.data(),
                                      "\x89"
                                      "AFGRN\n",
                                      8) == 0)
    return "grain-dump";
  if (head.size() >= 8 && std::memcmp(head.data(), kCheckpointMagic, 8) == 0) return "checkpoint";
  if (path.extension() == ".csv") return "csv";
  // A LAMMPS data file's title line is free text (ours holds commas): its Atoms section tells.
  if (head.find("\nAtoms") != std::string_view::npos) return "lammps-data";
  std::string_view first;
  for_each_line(head, [&](long, std::string_view l) {
    if (first.empty() && !split_space(before_comment(l)).empty()) first = l;
  });
  return first.find(',') != std::string_view::npos ? "csv" : "lammps-data";
}

std::string read_grain_file_bytes(const std::filesystem::path& path) {
  const std::string name = path.string();
  // O_NONBLOCK: a FIFO must not wait for a writer; it is refused below as not a file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw GrainFileError(name + ": cannot open the grain file: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw GrainFileError(name + ": the grain file must be a regular file");
  // A start file of a billion grains is far beyond what a run can hold; a larger file (a
  // sparse one, a wrong path) is refused before it is read into memory.
  if (static_cast<double>(st.st_size) > kMaxGrainFileBytes)
    throw GrainFileError(name + ": " + std::to_string(st.st_size / (1024 * 1024)) +
                         " MiB, larger than a grain file may be (" +
                         std::to_string(static_cast<long>(kMaxGrainFileBytes / (1024 * 1024))) +
                         " MiB)");
  std::string bytes;
  try {
    bytes.reserve(static_cast<std::size_t>(st.st_size));
  } catch (const std::bad_alloc&) {
    throw GrainFileError(name + ": out of memory reading the grain file (" +
                         std::to_string(st.st_size) + " bytes)");
  }
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw GrainFileError(name + ": cannot read the grain file: " + std::strerror(errno));
    if (n == 0) break;
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  return bytes;
}

GrainTable read_lammps_data(const std::string& name, std::string_view text) {
  GrainTable t;
  std::optional<std::int64_t> atoms;
  std::string section;  // "" in the header
  long section_line = 0;
  bool header_done = false, saw_atoms = false;
  std::map<std::int64_t, std::size_t> index;  // id -> grain, for the Velocities
  std::vector<char> has_velocity;
  for_each_line(text, [&](long ln, std::string_view raw) {
    if (ln == 1) return;  // the title line
    const std::string_view body = before_comment(raw);
    const std::vector<Field> f = split_space(body);
    if (f.empty()) return;
    if (!is_number_start(f[0].text)) {  // a section: Atoms, Velocities, Masses, Pair Coeffs, ...
      if (!is_lammps_section(body))
        fail(name, ln,
             quoted(body) + " is neither a number" + (section.empty() ? "" : " of " + section) +
                 " nor a LAMMPS data-file section (Atoms, Velocities, Masses, ...)");
      header_done = true;
      section = std::string(f[0].text);
      section_line = ln;
      if (section == "Atoms") {
        if (saw_atoms) fail(name, ln, "a second Atoms section");
        saw_atoms = true;
        const std::size_t hash = raw.find('#');
        if (hash != std::string_view::npos) {
          const std::vector<Field> style = split_space(raw.substr(hash + 1));
          if (!style.empty() && style[0].text != "sphere")
            fail(name, ln,
                 "Atoms of atom_style " + quoted(style[0].text) +
                     ": aerofrac reads atom_style sphere (id type diameter density x y z)");
        }
      }
      return;
    }
    if (!header_done) {  // "N atoms", "xlo xhi", "ylo yhi", ...
      if (f.size() == 2 && f[1].text == "atoms") atoms = integer(name, ln, f[0], "atoms");
      if (f.size() == 4 && f[2].text == "xlo" && f[3].text == "xhi")
        t.xlo = number(name, ln, f[0], "xlo"), t.xhi = number(name, ln, f[1], "xhi");
      if (f.size() == 4 && f[2].text == "ylo" && f[3].text == "yhi")
        t.ylo = number(name, ln, f[0], "ylo"), t.yhi = number(name, ln, f[1], "yhi");
      return;
    }
    if (section == "Atoms") {
      if (f.size() != 7 && f.size() != 10)
        fail(name, ln,
             std::to_string(f.size()) +
                 " columns in Atoms: atom_style sphere has 7 (id type diameter density x y z) or "
                 "10 (with the image flags ix iy iz)");
      const std::int64_t id = integer(name, ln, f[0], "id");
      const double d = number(name, ln, f[2], "diameter");
      t.id.push_back(id);
      t.radius.push_back(0.5 * d);
      t.x.push_back(number(name, ln, f[4], "x"));
      t.y.push_back(number(name, ln, f[5], "y"));
      (void)number(name, ln, f[6], "z");
      t.vx.push_back(0.0), t.vy.push_back(0.0);
      t.line.push_back(ln);
      if (!index.emplace(id, t.x.size() - 1).second)
        fail(name, ln, "atom id " + std::to_string(id) + " is listed twice in Atoms");
    } else if (section == "Velocities") {
      if (f.size() < 4) fail(name, ln, "Velocities need id vx vy vz");
      const std::int64_t id = integer(name, ln, f[0], "id");
      const auto it = index.find(id);
      if (it == index.end())
        fail(name, ln, "velocity of atom id " + std::to_string(id) + ", which Atoms does not list");
      has_velocity.resize(t.x.size(), 0);
      if (has_velocity[it->second])
        fail(name, ln, "atom id " + std::to_string(id) + " has a second velocity");
      has_velocity[it->second] = 1;
      t.vx[it->second] = number(name, ln, f[1], "vx");
      t.vy[it->second] = number(name, ln, f[2], "vy");
    }
    // Other sections (Masses, Pair Coeffs, ...) carry nothing aerofrac uses.
  });
  if (!saw_atoms) throw GrainFileError(name + ": no Atoms section (an empty or foreign file)");
  if (t.x.empty()) fail(name, section_line, "the Atoms section lists no atom");
  if (atoms && *atoms != static_cast<std::int64_t>(t.x.size()))
    throw GrainFileError(name + ": the header says " + std::to_string(*atoms) +
                         " atoms, the Atoms section lists " + std::to_string(t.x.size()));
  return t;
}

GrainTable read_grain_csv(const std::string& name, std::string_view text) {
  GrainTable t;
  std::vector<std::string> header;
  int cx = -1, cy = -1, cr = -1, cvx = -1, cvy = -1, cid = -1;
  std::map<std::int64_t, long> ids;  // id -> its line
  for_each_line(text, [&](long ln, std::string_view raw) {
    if (split_space(raw).empty() || raw.find_first_not_of(" \t") == raw.find('#')) return;
    const std::vector<Field> f = split_comma(raw);
    if (header.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        std::string h(f[i].text);
        std::transform(h.begin(), h.end(), h.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        if (std::find(header.begin(), header.end(), h) != header.end())
          fail(name, ln, "column " + af::quoted(h) + " is named twice in the header");
        header.push_back(h);
        int* slot = h == "x"        ? &cx
                    : h == "y"      ? &cy
                    : h == "radius" ? &cr
                    : h == "vx"     ? &cvx
                    : h == "vy"     ? &cvy
                    : h == "id"     ? &cid
                                    : nullptr;
        if (slot) *slot = static_cast<int>(i);
      }
      for (const auto& [c, col] : {std::pair{cx, "x"}, {cy, "y"}, {cr, "radius"}})
        if (c < 0)
          fail(name, ln,
               std::string("the header names no column '") + col +
                   "' (a grain CSV needs x, y, radius; optional id, vx, vy; SI units)");
      return;
    }
    if (f.size() != header.size())
      fail(name, ln,
           std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()));
    t.x.push_back(number(name, ln, f[cx], "x"));
    t.y.push_back(number(name, ln, f[cy], "y"));
    t.radius.push_back(number(name, ln, f[cr], "radius"));
    t.vx.push_back(cvx >= 0 ? number(name, ln, f[cvx], "vx") : 0.0);
    t.vy.push_back(cvy >= 0 ? number(name, ln, f[cvy], "vy") : 0.0);
    if (cid >= 0) {
      const std::int64_t id = integer(name, ln, f[cid], "id");
      if (const auto [it, fresh] = ids.emplace(id, ln); !fresh)
        fail(name, ln,
             "id " + std::to_string(id) + " again (first at line " + std::to_string(it->second) +
                 ")");
      t.id.push_back(id);
    }
    t.line.push_back(ln);
  });
  if (header.empty()) throw GrainFileError(name + ": empty file (no header, no grains)");
  if (t.x.empty()) throw GrainFileError(name + ": a header and no grains");
  return t;
}

std::string grain_csv(const GrainFrame& f) {
  f.check_sizes("grain CSV");
  std::string s = "id,x,y,radius,vx,vy,mass,ffx,ffy,fx,fy,contact_force,contacts,p_par\n";
  s.reserve(220 * f.size() + s.size());
  char b[512];
  for (std::size_t i = 0; i < f.size(); ++i) {
    const int n = std::snprintf(
        b, sizeof b,
        "%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%u,%.17g\n", f.id[i],
        f.x[i], f.y[i], f.radius[i], f.vx[i], f.vy[i], f.mass[i], f.ffx[i], f.ffy[i], f.fx[i],
        f.fy[i], f.contact_force[i], f.contacts[i], f.p_par[i]);
    s.append(b, static_cast<std::size_t>(std::min<int>(n, sizeof b - 1)));
  }
  return s;
}

}  // namespace af
