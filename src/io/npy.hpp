#pragma once
// io/ may include core/ only.
#include <filesystem>
#include <string_view>
#include <vector>

namespace af {

// A 2-D float64 array of a NumPy .npy file: shape (ny, nx), row-major, row 0 at the inlet (as
// npy_bytes writes the fields).
struct NpyArray {
  int ny = 0, nx = 0;
  std::vector<double> values;
  bool empty() const { return values.empty(); }
  double operator()(int i, int j) const { return values[static_cast<std::size_t>(j) * nx + i]; }
};

// Parses the bytes of a .npy file (versions 1 to 3) holding little-endian float64 in C order
// with a 2-D shape. Throws IoError naming `name` and what is wrong otherwise.
NpyArray parse_npy(std::string_view bytes, const std::string& name);

// Reads and parses `path`; throws IoError (also when it cannot be opened).
NpyArray read_npy(const std::filesystem::path& path);

}  // namespace af
