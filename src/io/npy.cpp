#include "io/npy.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "io/atomic_file.hpp"

namespace af {

namespace {

[[noreturn]] void bad(const std::string& name, const std::string& what) {
  throw IoError(name + ": not a 2-D float64 .npy file: " + what);
}

}  // namespace

NpyArray parse_npy(std::string_view s, const std::string& name) {
  if (s.size() < 10 || s.substr(0, 6) != std::string_view("\x93NUMPY", 6))
    bad(name, "no NumPy magic");
  const int major = static_cast<unsigned char>(s[6]);
  if (major < 1 || major > 3) bad(name, "version " + std::to_string(major));
  auto byte = [&](std::size_t k) {
    return static_cast<std::size_t>(static_cast<unsigned char>(s[k]));
  };
  std::size_t off = 10, hlen = byte(8) | byte(9) << 8;
  if (major > 1) {
    if (s.size() < 12) bad(name, "truncated header");
    hlen |= byte(10) << 16 | byte(11) << 24;
    off = 12;
  }
  if (s.size() < off + hlen) bad(name, "truncated header");
  const std::string h(s.substr(off, hlen));
  if (h.find("'descr': '<f8'") == std::string::npos) bad(name, "dtype is not '<f8'");
  if (h.find("'fortran_order': False") == std::string::npos) bad(name, "not in C order");
  const auto a = h.find("'shape': (");
  NpyArray g;
  if (a == std::string::npos || std::sscanf(h.c_str() + a + 10, "%d, %d)", &g.ny, &g.nx) != 2 ||
      g.ny < 0 || g.nx < 0)
    bad(name, "shape is not (ny, nx)");
  const std::size_t n = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  if (s.size() - off - hlen != 8 * n)
    bad(name, std::to_string(s.size() - off - hlen) + " data bytes for shape (" +
                  std::to_string(g.ny) + ", " + std::to_string(g.nx) + ")");
  g.values.resize(n);
  if (n) std::memcpy(g.values.data(), s.data() + off + hlen, 8 * n);
  return g;
}

NpyArray read_npy(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path.string() + ": cannot open");
  const std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return parse_npy(s, path.string());
}

}  // namespace af
