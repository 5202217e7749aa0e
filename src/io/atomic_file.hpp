#pragma once
// io/ may include core/ only.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include "core/error.hpp"

namespace af {

class IoError : public Error {
 public:
  explicit IoError(const std::string& what) : Error(what, ExitCode::failure, "output failed: ") {}
};

// Writes `bytes` to `path` through a temporary file in the same folder, flushed and renamed:
// a reader sees the old file or the new one, never half of one. Outputs are regular files
// created without following links: a `path` that exists and is not a regular file (a symlink, a
// device, a FIFO, a folder) is refused, and the temporary (`path.tmp.<pid>`) is created with
// O_EXCL | O_NOFOLLOW, so that a stale temporary or a planted link never redirects the write.
// Throws IoError naming the file and the system's reason at the first failed write (disk full,
// no permission). With `sync` the data is fsync'ed before the rename and the folder after it,
// so that the new file also survives a power loss (checkpoints); without, only the rename's
// atomicity holds.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes,
                       bool sync = false);

// Appends `bytes` to the existing regular file `path` in one write (never through a link).
// Not atomic against a crash: the caller must be able to repair a torn tail (metrics.csv is
// rewritten from the checkpoint on resume). Throws IoError.
void append_file(const std::filesystem::path& path, std::string_view bytes);

// Throws IoError when `path` exists and is not a regular file (a symlink included): a target
// aerofrac may replace.
void check_regular_target(const std::filesystem::path& path);

// Creates the folder `dir` (and its parents) unless it exists; refuses a `dir` that is a
// symlink or not a folder, so that a planted link cannot redirect a run's frames. Throws IoError.
void ensure_directory(const std::filesystem::path& dir);

// What a file of st_mode `mode` that is not a regular file is, for messages: "a symbolic link",
// "a folder", "a device", "a FIFO", "a socket".
std::string file_kind_of(unsigned mode);

// The temporary name write_file_atomic uses for `path` in this process.
std::filesystem::path temp_path(const std::filesystem::path& path);

// fsync of a folder: makes a rename in it durable. Throws IoError.
void fsync_directory(const std::filesystem::path& dir);

// NumPy .npy, little-endian float64, C order, shape (ny, nx).
std::string npy_bytes(const double* data, int ny, int nx);

}  // namespace af
