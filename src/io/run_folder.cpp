#include "io/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <regex>
#include <utility>

#include "io/atomic_file.hpp"

namespace af {
namespace fs = std::filesystem;

struct RunFolderLock::Held {
  fs::path file;
  int fd = -1;
  std::pair<dev_t, ino_t> key;
  pid_t owner = 0;  // a forked child inherits the registry and the fd, not the lock's ownership
  ~Held();
};

namespace {

// The locks this process holds, by folder identity: a second RunFolderLock on the same folder
// shares the first one's (a new open() + flock would conflict with our own lock).
std::mutex g_mutex;
std::map<std::pair<dev_t, ino_t>, std::weak_ptr<RunFolderLock::Held>>& held_locks() {
  static std::map<std::pair<dev_t, ino_t>, std::weak_ptr<RunFolderLock::Held>> m;
  return m;
}

std::string read_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "unknown" : s;
}

}  // namespace

RunFolderLock::Held::~Held() {
  // Unlinked while still locked: a process that opened the old file finds it gone once it gets
  // the lock (the inode check below) and starts again on a new one. A forked child closes its
  // copy only: the file is its parent's.
  // Only our own file: one deleted by hand and made anew by the next holder is not ours.
  struct stat mine {
  }, there{};
  if (owner == ::getpid() && ::fstat(fd, &mine) == 0 && ::lstat(file.c_str(), &there) == 0 &&
      mine.st_dev == there.st_dev && mine.st_ino == there.st_ino)
    ::unlink(file.c_str());
  ::close(fd);
  std::lock_guard<std::mutex> g(g_mutex);
  auto it = held_locks().find(key);
  if (it != held_locks().end() && it->second.expired()) held_locks().erase(it);
}

RunFolderLock::RunFolderLock(const fs::path& dir) {
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode))
    throw IoError(dir.string() + ": not a folder, cannot lock it");
  const std::pair<dev_t, ino_t> key{ds.st_dev, ds.st_ino};
  // Declared before the guard: if it is the last reference, Held's destructor (which takes the
  // mutex) runs after the guard is gone.
  std::shared_ptr<Held> existing;
  std::lock_guard<std::mutex> g(g_mutex);
  if (auto it = held_locks().find(key); it != held_locks().end()) {
    existing = it->second.lock();
    if (existing && existing->owner == ::getpid()) {
      held_ = existing;
      return;
    }
  }
  const fs::path file = dir / kLockFileName;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0)
      throw IoError(file.string() + ": cannot create the run folder's lock file: " +
                    std::strerror(errno) + (errno == ELOOP ? " (a symbolic link: remove it)" : ""));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string pid = read_pid(fd);
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw RunFolderError(dir.string() + ": in use by another aerofrac process (pid " + pid +
                             ", lock " + file.string() +
                             "); wait for it to end, or choose another folder");
      throw IoError(file.string() + ": cannot lock: " + std::strerror(err));
    }
    // Locked; but the file may have been unlinked by its last holder in the meantime.
    struct stat fs_st {
    }, path_st{};
    if (::fstat(fd, &fs_st) != 0 || ::lstat(file.c_str(), &path_st) != 0 ||
        fs_st.st_ino != path_st.st_ino || fs_st.st_dev != path_st.st_dev) {
      ::close(fd);
      continue;
    }
    if (!S_ISREG(fs_st.st_mode)) {
      ::close(fd);
      throw IoError(file.string() + ": the lock file is not a regular file: remove it");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      const int err = errno;
      ::close(fd);
      throw IoError(file.string() + ": cannot write the lock file: " + std::strerror(err));
    }
    held_ = std::make_shared<Held>();
    held_->file = file, held_->fd = fd, held_->key = key, held_->owner = ::getpid();
    held_locks()[key] = held_;
    return;
  }
  throw IoError(file.string() + ": the lock file keeps being replaced; try again");
}

RunFolderLock::~RunFolderLock() {
  // The registry's mutex is taken in Held's destructor, if this was the last reference.
  held_.reset();
}

FolderContent inspect_folder(const fs::path& dir, const std::string& scene_text) {
  std::error_code ec;
  // A link to a folder given as the folder is the user's choice of where the run goes.
  if (!fs::exists(dir, ec)) return FolderContent::absent;
  if (!fs::is_directory(dir, ec)) return FolderContent::not_a_folder;
  const fs::path scene = dir / "scene.toml";
  if (fs::is_regular_file(fs::symlink_status(scene, ec))) {
    std::string text;
    const int fd = ::open(scene.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd >= 0) {
      char buf[65536];
      for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
        text.append(buf, static_cast<std::size_t>(n));
      ::close(fd);
    }
    return text == scene_text ? FolderContent::same_scene : FolderContent::other_scene;
  }
  // A stale lock or temporary of a killed writer (its first file, scene.toml.tmp.<pid>, may be
  // all there is) does not make the folder someone else's.
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name != kLockFileName && !(is_run_temporary(name) && !e.is_directory(ec)))
      return FolderContent::not_a_run;
  }
  return FolderContent::empty;
}

bool is_run_file(const std::string& rel) {
  return run_files().contains(rel);
}

bool is_run_temporary(const std::string& rel) {
  return run_files().is_temporary(rel);
}

std::vector<std::string> remove_stale_temporaries(const fs::path& dir, const RunFileSet& files) {
  std::vector<std::string> removed;
  std::error_code ec;
  auto remove_in = [&](const fs::path& folder, const std::string& prefix) {
    std::vector<std::pair<fs::path, std::string>> doomed;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      const std::string rel = prefix + e.path().filename().string();
      // A link is unlinked itself, never followed; a folder by such a name is not ours.
      if (files.is_temporary(rel) && (e.is_symlink(ec) || !e.is_directory(ec)))
        doomed.emplace_back(e.path(), rel);
    }
    if (ec) throw IoError(folder.string() + ": cannot list: " + ec.message());
    for (const auto& [p, rel] : doomed) {
      if (::unlink(p.c_str()) != 0 && errno != ENOENT)
        throw IoError(p.string() + ": cannot remove the stale temporary: " + std::strerror(errno));
      removed.push_back(rel);
    }
  };
  for (const std::string& sub : files.folders())
    if (fs::is_directory(fs::symlink_status(dir / sub, ec))) remove_in(dir / sub, sub + "/");
  remove_in(dir, "");
  return removed;
}

namespace {

// What remove_run_files would leave in `dir` (relative paths), and with `remove` removes the rest.
std::vector<std::string> sort_run_files(const fs::path& dir, bool remove, const RunFileSet& files) {
  std::vector<std::string> left;
  std::error_code ec;
  auto remove_in = [&](const fs::path& folder, const std::string& prefix) {
    std::vector<fs::path> doomed;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      const std::string rel = prefix + e.path().filename().string();
      bool sub = false;
      for (const std::string& f : files.folders()) sub = sub || (prefix.empty() && rel == f);
      if (sub && e.is_directory(ec) && !e.is_symlink(ec)) continue;
      // A run writes regular files only; anything else by that name is not its own. The lock
      // stays: it may be ours, and its holder removes it.
      if (rel == kLockFileName) continue;
      if (files.contains(rel) && e.is_regular_file(ec) && !e.is_symlink(ec))
        doomed.push_back(e.path());
      else
        left.push_back(rel);
    }
    if (ec) throw IoError(folder.string() + ": cannot list: " + ec.message());
    if (!remove) return;
    for (const fs::path& p : doomed)
      if (::unlink(p.c_str()) != 0 && errno != ENOENT)
        throw IoError(p.string() + ": cannot remove: " + std::strerror(errno));
  };
  for (const std::string& sub : files.folders()) {
    const fs::path p = dir / sub;
    if (!fs::is_directory(fs::symlink_status(p, ec))) continue;
    remove_in(p, sub + "/");
    if (remove) ::rmdir(p.c_str());  // fails, as it should, when something was left in it
  }
  remove_in(dir, "");
  return left;
}

}  // namespace

std::vector<std::string> remove_run_files(const fs::path& dir, const RunFileSet& files) {
  return sort_run_files(dir, true, files);
}

std::vector<std::string> foreign_files(const fs::path& dir, const RunFileSet& files) {
  return sort_run_files(dir, false, files);
}

}  // namespace af
