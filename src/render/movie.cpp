// Movies from the frame series: ffmpeg, run as a child process (never through a shell).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "render/frame_series.hpp"

extern char** environ;

namespace af::render {
namespace {

namespace fs = std::filesystem;

std::optional<fs::path> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    start = end + 1;
    if (dir.empty()) continue;  // an empty entry would mean ".": never run ./ffmpeg by accident
    const fs::path exe = fs::path(dir) / name;
    if (::access(exe.c_str(), X_OK) == 0 && !fs::is_directory(exe)) return exe;
  }
  return std::nullopt;
}

int count_frames(const fs::path& frames, const std::string& kind) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(frames, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(kind + "_") && name.ends_with(".png")) ++n;
  }
  return n;
}

// ffmpeg's glob pattern: the folder part literal, then KIND_*.png.
std::string glob_pattern(const fs::path& frames, const std::string& kind) {
  std::string out;
  for (char c : frames.string()) {
    if (std::string_view("*?[]{}\\").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out + "/" + kind + "_*.png";
}

int run(const fs::path& exe, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

bool encode_movies(const fs::path& run_dir, double fps, std::ostream& log) {
  if (!(fps > 0.0)) {
    log << "movie: the frame rate must be positive (got " << fps << ")\n";
    return false;
  }
  const fs::path frames = run_dir / "frames";
  if (!fs::is_directory(frames)) {
    log << "movie: " << frames.string() << " does not exist: no frames to encode\n";
    return false;
  }
  const auto ffmpeg = find_on_path("ffmpeg");
  if (!ffmpeg) {
    log << "movie: ffmpeg was not found on PATH, so no movie was made (Debian: apt-get install "
           "ffmpeg; then run `aerofrac movie "
        << run_dir.string() << "`)\n";
    return false;
  }

  int made = 0;
  bool failed = false;
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  for (const std::string kind : {"density", "pressure"}) {
    const int n = count_frames(frames, kind);
    if (n == 0) {
      log << "movie: no " << kind << " frames in " << frames.string() << "; skipped\n";
      continue;
    }
    const fs::path out = run_dir / (kind + ".mp4");
    fs::path tmp = out;
    tmp += ".tmp";
    // H.264 in yuv420p plays everywhere; the frames' even sizes are what yuv420p needs.
    const std::vector<std::string> args = {
        "ffmpeg",        "-hide_banner", "-loglevel",  "error",
        "-nostdin",      "-y",           "-framerate", rate,
        "-pattern_type", "glob",         "-i",         glob_pattern(frames, kind),
        "-c:v",          "libx264",      "-preset",    "veryfast",
        "-crf",          "18",           "-pix_fmt",   "yuv420p",
        "-movflags",     "+faststart",   "-f",         "mp4",
        tmp.string()};
    const int rc = run(*ffmpeg, args);
    std::error_code ec;
    if (rc != 0) {
      fs::remove(tmp, ec);
      log << "movie: ffmpeg failed (exit " << rc << ") on " << n << " " << kind << " frames; no "
          << out.string() << "\n";
      failed = true;
      continue;
    }
    fs::rename(tmp, out, ec);
    if (ec) {
      log << "movie: cannot rename " << tmp.string() << ": " << ec.message() << "\n";
      failed = true;
      continue;
    }
    log << "movie: " << out.string() << " (" << n << " frames at " << rate << " fps)\n";
    ++made;
  }
  return made > 0 && !failed;
}

bool encode_movies(const fs::path& run_dir, double fps) {
  return encode_movies(run_dir, fps, std::cerr);
}

}  // namespace af::render
