#include "io/grain_dump.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "core/hash.hpp"
#include "io/atomic_file.hpp"

namespace af {
namespace {

constexpr char kMagic[9] =
    "\x89"
    "AFGRN\n";  // 8 bytes with the terminating NUL
// Version 2 added the total force (fx, fy after ffy); version 1 files are read with it NaN.
constexpr std::uint32_t kVersion = 2;
constexpr std::uint32_t kEndian = 0x01020304;
constexpr std::size_t kHeader = 72;

std::uint64_t fnv1a(const char* data, std::size_t n) {
  Hasher h;
  h.add_bytes(data, n);
  return h.value();
}

template <class T>
void put(std::string& b, const T& v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_array(std::string& b, const std::vector<T>& v) {
  b.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// Every array of a frame in file order, to write and to read with one list.
template <class F, class Frame>
void for_each_array(Frame& f, std::uint32_t version, F&& fn) {
  fn(f.id);
  for (auto* v : {&f.x, &f.y, &f.radius, &f.mass, &f.vx, &f.vy, &f.ffx, &f.ffy}) fn(*v);
  if (version >= 2) {
    fn(f.fx);
    fn(f.fy);
  }
  fn(f.contact_force);
  fn(f.contacts);
  fn(f.p_par);
}

}  // namespace

void GrainFrame::check_sizes(const std::string& what) const {
  const std::size_t n = size();
  const std::pair<const char*, std::size_t> sizes[] = {{"id", id.size()},
                                                       {"y", y.size()},
                                                       {"radius", radius.size()},
                                                       {"mass", mass.size()},
                                                       {"vx", vx.size()},
                                                       {"vy", vy.size()},
                                                       {"ffx", ffx.size()},
                                                       {"ffy", ffy.size()},
                                                       {"fx", fx.size()},
                                                       {"fy", fy.size()},
                                                       {"contact_force", contact_force.size()},
                                                       {"contacts", contacts.size()},
                                                       {"p_par", p_par.size()}};
  for (const auto& [name, s] : sizes)
    if (s != n)
      throw std::runtime_error(what + ": grain array " + name + " has " + std::to_string(s) +
                               " values for " + std::to_string(n) + " grains");
}

void write_grain_dump(const std::filesystem::path& path, const GrainFrame& f) {
  f.check_sizes(path.string());
  std::string arrays;
  for_each_array(f, kVersion, [&](const auto& v) { put_array(arrays, v); });
  std::string b;
  b.append(kMagic, 8);
  put(b, kVersion);
  put(b, kEndian);
  put<std::uint64_t>(b, f.size());
  put(b, f.step);
  put(b, f.time);
  put(b, f.width);
  put(b, f.length);
  put(b, f.gap);
  put<std::uint64_t>(b, fnv1a(arrays.data(), arrays.size()));
  b += arrays;
  write_file_atomic(path, b);
}

GrainFrame read_grain_dump(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open the grain dump");
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_grain_dump(b, path.string());
}

GrainFrame parse_grain_dump(std::string_view b, const std::string& name) {
  auto bad = [&](const std::string& what) {
    return std::runtime_error(name + ": not a usable aerofrac grain dump: " + what);
  };
  if (b.size() < kHeader || std::memcmp(b.data(), kMagic, 8) != 0)
    throw bad("no grain-dump header (magic)");
  std::size_t at = 8;
  auto get = [&](auto& v) {
    std::memcpy(&v, b.data() + at, sizeof v);
    at += sizeof v;
  };
  std::uint32_t version = 0, endian = 0;
  std::uint64_t n = 0, hash = 0;
  GrainFrame f;
  get(version);
  get(endian);
  if (endian != kEndian) throw bad("written on a machine of the other byte order");
  if (version < 1 || version > kVersion)
    throw bad("format version " + std::to_string(version) + ", this aerofrac reads 1 to " +
              std::to_string(kVersion));
  get(n);
  get(f.step);
  get(f.time);
  get(f.width);
  get(f.length);
  get(f.gap);
  get(hash);
  const std::size_t per_grain =
      2 * sizeof(std::uint32_t) + (version >= 2 ? 12 : 10) * sizeof(double);
  if (n > (b.size() - kHeader) / per_grain || b.size() - kHeader != n * per_grain)
    throw bad("truncated or padded: " + std::to_string(b.size()) + " bytes for " +
              std::to_string(n) + " grains");
  if (fnv1a(b.data() + kHeader, b.size() - kHeader) != hash) throw bad("checksum mismatch");
  for_each_array(f, version, [&](auto& v) {
    v.resize(n);
    std::memcpy(v.data(), b.data() + at, n * sizeof(v[0]));
    at += n * sizeof(v[0]);
  });
  if (version < 2) {
    f.fx.assign(n, std::nan(""));
    f.fy.assign(n, std::nan(""));
  }
  return f;
}

}  // namespace af
