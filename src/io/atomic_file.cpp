#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace af {

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes, bool sync) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(tmp.string() + ": cannot create: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw IoError(tmp.string() + ": write failed: " + std::strerror(err));
    }
    done += static_cast<std::size_t>(w);
  }
  if (sync && ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw IoError(tmp.string() + ": fsync failed: " + std::strerror(err));
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(tmp.string() + ": close failed: " + std::strerror(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": rename failed: " + std::strerror(err));
  }
  if (sync)
    fsync_directory(path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
}

void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    throw IoError(dir.string() + ": cannot open the folder to sync it: " + std::strerror(errno));
  if (::fsync(fd) != 0 && errno != EINVAL) {  // EINVAL: a file system without folder fsync
    const int err = errno;
    ::close(fd);
    throw IoError(dir.string() + ": fsync of the folder failed: " + std::strerror(err));
  }
  ::close(fd);
}

std::string npy_bytes(const double* data, int ny, int nx) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(ny) +
                       ", " + std::to_string(nx) + "), }";
  // Magic (6) + version (2) + header length (2) + header, padded with spaces to 64 bytes.
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  out.push_back(static_cast<char>(len & 0xff));
  out.push_back(static_cast<char>(len >> 8));
  out += header;
  out.append(reinterpret_cast<const char*>(data),
             sizeof(double) * static_cast<std::size_t>(nx) * ny);
  return out;
}

}  // namespace af
