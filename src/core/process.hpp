#pragma once
// The one way aerofrac starts another program (ffmpeg for the movies, gnuplot for the figures):
// found on PATH, started with posix_spawn (no shell between: every argument as it is), stdin
// from /dev/null, waited for; a stop request ends it with SIGTERM.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace af {

// `name` as a path when it holds a '/' (if it is executable), else the first executable
// regular file of that name in a PATH folder (default "/usr/bin:/bin"); "" when none. An empty
// PATH entry is skipped, never taken as the working folder (no ./ffmpeg run by accident).
std::string find_program(const std::string& name);

struct SpawnOptions {
  std::filesystem::path cwd;  // the child's working folder; empty: this process's
  // Polled while the child runs (every 10 ms): true stops it with SIGTERM, once. Empty: the
  // wait blocks.
  std::function<bool()> stop;
};

// Runs `program` (a path, as find_program gives) with argv `program args...` and waits for it.
// Its exit status, or -1 when it could not be started or did not exit normally (a signal).
int run_program(const std::string& program, const std::vector<std::string>& args,
                const SpawnOptions& options = {});

}  // namespace af
