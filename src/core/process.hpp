#pragma once
// The one way aerofrac starts another program (ffmpeg for the movies, gnuplot for the figures,
// aerofrac itself for each run of a sweep): found on PATH, started with posix_spawn (no shell
// between: every argument as it is), stdin from /dev/null, waited for; a stop request ends it
// with SIGTERM.
#include <sys/types.h>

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
  // The child's stdout and stderr appended to this file, opened without following a link (a
  // planted link must not send the output elsewhere); empty: this process's.
  std::filesystem::path output;
  // The child leads a process group of its own: a terminal's Ctrl-C reaches this process only,
  // which decides what its children get.
  bool own_group = false;
  // NAME=VALUE entries added to the child's environment.
  std::vector<std::string> env;
};

// This process's own executable (/proc/self/exe), for starting another aerofrac.
std::string this_program();

// Starts `program` as run_program does and returns at once: the child's pid, or -1 when it could
// not be started (the program, its output file). SIGINT and SIGTERM have their default action
// in the child, whatever handlers this process installed; `stop` is not used.
pid_t spawn_program(const std::string& program, const std::vector<std::string>& args,
                    const SpawnOptions& options = {});

// Runs `program` (a path, as find_program gives) with argv `program args...` and waits for it.
// Its exit status, or -1 when it could not be started or did not exit normally (a signal).
int run_program(const std::string& program, const std::vector<std::string>& args,
                const SpawnOptions& options = {});

}  // namespace af
