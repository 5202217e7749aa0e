#pragma once
// io/ may include core/ only.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace af {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `bytes` to `path` through a temporary file in the same folder, flushed and renamed:
// a reader sees the old file or the new one, never half of one. Throws IoError naming the file
// and the system's reason at the first failed write (disk full, no permission). With `sync`
// the data is fsync'ed before the rename and the folder after it, so that the new file also
// survives a power loss (checkpoints); without, only the rename's atomicity holds.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes,
                       bool sync = false);

// fsync of a folder: makes a rename in it durable. Throws IoError.
void fsync_directory(const std::filesystem::path& dir);

// NumPy .npy, little-endian float64, C order, shape (ny, nx).
std::string npy_bytes(const double* data, int ny, int nx);

}  // namespace af
