#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace af {
namespace {

// Test hook of the disk-full tests (tests/reliability): AEROFRAC_TEST_FULL=SUFFIX makes every
// write to a file whose name ends with SUFFIX fail as on a full disk. A link to /dev/full did
// this before; links are no longer followed.
bool test_full(const std::filesystem::path& path) {
  const char* env = std::getenv("AEROFRAC_TEST_FULL");
  if (!env || !*env) return false;
  const std::string p = path.string(), s = env;
  return p.size() >= s.size() && p.compare(p.size() - s.size(), s.size(), s) == 0;
}

// Writes all of `bytes` to fd; false with errno set on failure.
bool write_all(int fd, std::string_view bytes, bool full) {
  if (full && !bytes.empty()) {
    errno = ENOSPC;
    return false;
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  return true;
}

// A new temporary file, never a link followed: a stale one of a dead process that had our pid
// (anything but a folder) is unlinked, which removes the link itself, not its target.
int create_temp(const std::filesystem::path& tmp) {
  constexpr int kFlags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::open(tmp.c_str(), kFlags, 0644);
  if (fd < 0 && errno == EEXIST) {
    struct stat st {};
    if (::lstat(tmp.c_str(), &st) == 0 && !S_ISDIR(st.st_mode) && ::unlink(tmp.c_str()) == 0)
      fd = ::open(tmp.c_str(), kFlags, 0644);
    else
      errno = EEXIST;
  }
  if (fd < 0) throw IoError(tmp.string() + ": cannot create: " + std::strerror(errno));
  return fd;
}

}  // namespace

std::string file_kind_of(unsigned mode) {
  const mode_t m = static_cast<mode_t>(mode);
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISDIR(m)) return "a folder";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::filesystem::path temp_path(const std::filesystem::path& path) {
  return path.string() + ".tmp." + std::to_string(::getpid());
}

void check_regular_target(const std::filesystem::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw IoError(path.string() + ": cannot inspect: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode))
    throw IoError(path.string() + ": exists and is " + file_kind_of(st.st_mode) +
                  "; aerofrac writes only regular files and does not replace it: remove it or "
                  "choose another name");
}

void ensure_directory(const std::filesystem::path& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return;
    throw IoError(dir.string() + ": exists and is " + file_kind_of(st.st_mode) +
                  ", not a folder; aerofrac does not write through it: remove it or choose "
                  "another folder");
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot create the folder: " + ec.message());
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes, bool sync) {
  check_regular_target(path);
  const std::filesystem::path tmp = temp_path(path);
  const int fd = create_temp(tmp);
  auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw IoError(tmp.string() + ": " + what + ": " + std::strerror(err));
  };
  if (!write_all(fd, bytes, test_full(path))) fail("write failed");
  if (sync && ::fsync(fd) != 0) fail("fsync failed");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(tmp.string() + ": close failed: " + std::strerror(err));
  }
  // Checked again: the target may have been replaced since the first look.
  try {
    check_regular_target(path);
  } catch (const IoError&) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": rename failed: " + std::strerror(err));
  }
  if (sync)
    fsync_directory(path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
}

void append_file(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0)
    throw IoError(path.string() + ": cannot open to append: " + std::strerror(errno) +
                  (errno == ELOOP ? " (a symbolic link; aerofrac does not write through it)" : ""));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw IoError(path.string() + ": not a regular file; aerofrac does not append to it");
  }
  if (!write_all(fd, bytes, test_full(path))) {
    const int err = errno;
    ::close(fd);
    throw IoError(path.string() + ": append failed: " + std::strerror(err));
  }
  if (::close(fd) != 0) throw IoError(path.string() + ": close failed: " + std::strerror(errno));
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
