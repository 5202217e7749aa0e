// Movies from the frame series: ffmpeg, run as a child process (never through a shell).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/process.hpp"
#include "core/signal_guard.hpp"
#include "io/atomic_file.hpp"
#include "render/frame_series.hpp"
#include "render/png_io.hpp"

extern char** environ;

namespace af::render {
namespace {

namespace fs = std::filesystem;

// Why the series KIND_*.png in `frames` cannot be encoded as it is, or "" when it can; `count`
// gets its length. ffmpeg's glob takes every KIND_*.png and silently stops at (or skips) one it
// cannot decode, so everything it would take is checked here first.
std::string check_series(const fs::path& frames, const std::string& kind, int* count) {
  std::map<long, fs::path> numbered;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(frames, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(kind + "_") || !name.ends_with(".png")) continue;
    const std::string digits = name.substr(kind.size() + 1, name.size() - kind.size() - 5);
    if (digits.size() < 5 || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return e.path().string() + ": not a frame name (" + kind + "_NNNNN.png)";
    // A FIFO under a frame's name would block the reader (and ffmpeg) for ever.
    if (!e.is_regular_file(ec)) return e.path().string() + ": not a regular file";
    const auto [it, fresh] = numbered.emplace(std::stol(digits), e.path());
    if (!fresh) return e.path().string() + ": the same frame number as " + it->second.string();
  }
  if (ec) return frames.string() + ": cannot list the folder: " + ec.message();
  *count = static_cast<int>(numbered.size());
  long expected = 0;
  int width = 0, height = 0;
  fs::path first;
  for (const auto& [number, path] : numbered) {
    if (number != expected) {
      char missing[32];
      std::snprintf(missing, sizeof missing, "%s_%05ld.png", kind.c_str(), expected);
      return path.string() + ": frame " + missing + " is missing before it (frames are numbered " +
             "from 00000 without gaps)";
    }
    ++expected;
    Image img;
    std::string err;
    if (!read_png(path, &img, nullptr, &err)) return err;
    if (first.empty()) {
      first = path, width = img.width, height = img.height;
    } else if (img.width != width || img.height != height) {
      return path.string() + ": " + std::to_string(img.width) + " x " + std::to_string(img.height) +
             " px, but " + first.string() + " is " + std::to_string(width) + " x " +
             std::to_string(height) + " px (a movie's frames share one size)";
    }
  }
  return "";
}

// Why the movie `out` (RUN/KIND.mp4) cannot be encoded, or "" when it can. ffmpeg opens its
// output (out.tmp) and its -progress file (out.progress) following links, and the temporary is
// renamed over `out`: so `out` must be a regular file or absent, and a stale temporary or
// progress file (a link, a FIFO, a file of an interrupted encoding) is removed here, never
// written through. A folder by either name is refused.
std::string prepare_target(const fs::path& out) {
  try {
    check_regular_target(out);
  } catch (const IoError& e) {
    return e.what();
  }
  for (const char* suffix : {".tmp", ".progress"}) {
    const fs::path p = out.string() + suffix;
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) continue;
      return p.string() + ": cannot inspect: " + std::strerror(errno);
    }
    if (S_ISDIR(st.st_mode))
      return p.string() + ": exists and is a folder, where the movie's temporary goes: remove it";
    if (::unlink(p.c_str()) != 0)
      return p.string() + ": cannot remove the stale temporary: " + std::strerror(errno);
  }
  return "";
}

int g_last_stop_signal = 0;  // the last encoding's outcome, for last_movie_stop_signal()

// SIGINT and SIGTERM while ffmpeg runs: it is stopped and the temporary movie removed. Signals
// ignored before (a background job's SIGINT) stay ignored; on the way out, the previous handler
// (the run loop's, which checkpoints on it) is given the signal too.
constexpr SignalGuardOptions kMovieSignals{
    .second_signal_kills = false, .keep_ignored = true, .forward_on_exit = true};

// The frame count of ffmpeg's last -progress block, or -1.
long progress_frames(const fs::path& progress) {
  std::ifstream f(progress);
  long frames = -1;
  for (std::string line; std::getline(f, line);)
    if (line.starts_with("frame=")) frames = std::atol(line.c_str() + 6);
  return frames;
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

}  // namespace

int MovieOutcome::exit_code() const {
  if (stop_signal) return 128 + stop_signal;
  if (bad_input) return 2;
  return failed || movies == 0 ? 1 : 0;
}

namespace {

const std::string kKinds[2] = {"density", "pressure"};

// Everything checked before ffmpeg runs, both series first and then both targets: a bad frame
// or target of the second must not leave only the first movie new. False: `result` says why.
bool check_movie_inputs(const fs::path& run_dir, double fps, int counts[2], MovieOutcome& result,
                        std::ostream& log) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    log << "movie: --fps: the frame rate must be a positive finite number (got " << fps << ")\n";
    result.bad_input = true;
    return false;
  }
  const fs::path frames = run_dir / "frames";
  if (!fs::is_directory(frames)) {
    log << "movie: " << frames.string() << " does not exist: no frames to encode\n";
    result.failed = true;
    return false;
  }
  for (int i = 0; i < 2; ++i) {
    const std::string why = check_series(frames, kKinds[i], &counts[i]);
    if (!why.empty()) {
      log << "movie: " << why << "; no movie was encoded\n";
      result.bad_input = true;
      return false;
    }
  }
  for (int i = 0; i < 2; ++i) {
    if (counts[i] == 0) continue;
    const std::string why = prepare_target(run_dir / (kKinds[i] + ".mp4"));
    if (!why.empty()) {
      log << "movie: " << why << "; no movie was encoded\n";
      result.bad_input = true;
      return false;
    }
  }
  return true;
}

// H.264 in yuv420p plays everywhere; the frames' even sizes are what yuv420p needs.
std::vector<std::string> ffmpeg_args(const fs::path& frames, const std::string& kind,
                                     const std::string& rate, const fs::path& progress,
                                     const fs::path& tmp) {
  return {"-hide_banner",
          "-loglevel",
          "error",
          "-nostdin",
          "-y",
          "-framerate",
          rate,
          "-pattern_type",
          "glob",
          "-i",
          glob_pattern(frames, kind),
          "-c:v",
          "libx264",
          "-preset",
          "veryfast",
          "-crf",
          "18",
          "-pix_fmt",
          "yuv420p",
          "-movflags",
          "+faststart",
          "-progress",
          "file:" + progress.string(),
          "-f",
          "mp4",
          tmp.string()};
}

// One movie of `n` frames: encoded to OUT.tmp, checked (ffmpeg's exit, the frames it counted,
// a non-empty file, the target still a regular file), renamed over OUT.
void encode_one(const std::string& ffmpeg, const fs::path& run_dir, const std::string& kind, int n,
                const std::string& rate, const SignalGuard& signals, MovieOutcome& result,
                std::ostream& log) {
  const fs::path frames = run_dir / "frames";
  const fs::path out = run_dir / (kind + ".mp4");
  fs::path tmp = out, progress = out;
  tmp += ".tmp";
  progress += ".progress";
  SpawnOptions spawn;
  spawn.stop = [&] { return signals.signal() != 0; };
  const int rc = run_program(ffmpeg, ffmpeg_args(frames, kind, rate, progress, tmp), spawn);
  const long encoded = progress_frames(progress);
  std::error_code ec;
  fs::remove(progress, ec);
  if (signals.signal()) {
    fs::remove(tmp, ec);
    result.stop_signal = signals.signal();
    log << "movie: stopped by " << signal_name(result.stop_signal) << " while encoding "
        << out.string() << "; it was not written\n";
    return;
  }
  const auto size = fs::file_size(tmp, ec);
  if (rc != 0 || ec || size == 0 || encoded != n) {
    fs::remove(tmp, ec);
    log << "movie: ffmpeg ";
    if (rc != 0)
      log << "failed (exit " << rc << ")";
    else if (encoded != n)
      log << "encoded " << std::max(encoded, 0L) << " of the " << n << " frames";
    else
      log << "wrote no output";
    log << " on " << frames.string() << "/" << kind << "_*.png; no " << out.string() << "\n";
    result.failed = true;
    return;
  }
  // Checked again: `out` may have been replaced while ffmpeg ran.
  try {
    check_regular_target(out);
  } catch (const IoError& e) {
    log << "movie: " << e.what() << "\n";
    fs::remove(tmp, ec);
    result.failed = true;
    return;
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    log << "movie: cannot rename " << tmp.string() << ": " << ec.message() << "\n";
    fs::remove(tmp, ec);
    result.failed = true;
    return;
  }
  log << "movie: " << out.string() << " (" << encoded << " frames at " << rate << " fps)\n";
  ++result.movies;
}

}  // namespace

MovieOutcome encode_movies_checked(const fs::path& run_dir, double fps, std::ostream& log) {
  MovieOutcome result;
  g_last_stop_signal = 0;
  int counts[2] = {0, 0};
  if (!check_movie_inputs(run_dir, fps, counts, result, log)) return result;
  const std::string ffmpeg = find_program("ffmpeg");
  if (ffmpeg.empty()) {
    log << "movie: ffmpeg was not found on PATH, so no movie was made (Debian: apt-get install "
           "ffmpeg; then run `aerofrac movie "
        << run_dir.string() << "`)\n";
    result.failed = true;
    return result;
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  const SignalGuard signals(kMovieSignals);
  for (int i = 0; i < 2 && !signals.signal(); ++i) {
    if (counts[i] == 0) {
      log << "movie: no " << kKinds[i] << " frames in " << (run_dir / "frames").string()
          << "; skipped\n";
      continue;
    }
    encode_one(ffmpeg, run_dir, kKinds[i], counts[i], rate, signals, result, log);
    if (result.stop_signal) break;
  }
  if (signals.signal() && !result.stop_signal) result.stop_signal = signals.signal();
  g_last_stop_signal = result.stop_signal;
  return result;
}

int last_movie_stop_signal() {
  return g_last_stop_signal;
}

bool encode_movies(const fs::path& run_dir, double fps, std::ostream& log) {
  return encode_movies_checked(run_dir, fps, log).exit_code() == 0;
}

bool encode_movies(const fs::path& run_dir, double fps) {
  return encode_movies(run_dir, fps, std::cerr);
}

}  // namespace af::render
