#pragma once
// Helpers for the reliability tests that drive the aerofrac binary: spawn it, wait for it,
// snapshot a folder, compare run folders.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/hash.hpp"

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderAsan = true;
#else
inline constexpr bool kUnderAsan = false;
#endif

namespace af::test {
namespace fs = std::filesystem;

// AEROFRAC_TEST_BIN runs the tests against another binary (to see a new test fail on the code
// before its fix).
inline std::string aerofrac_bin() {
  const char* other = std::getenv("AEROFRAC_TEST_BIN");
  return other && *other ? other : AEROFRAC_BIN;
}

// While alive, every write of aerofrac to a file whose name ends with `suffix` fails as on a
// full disk (the AEROFRAC_TEST_FULL hook of io/atomic_file.cpp).
struct DiskFull {
  explicit DiskFull(const std::string& suffix) {
    ::setenv("AEROFRAC_TEST_FULL", suffix.c_str(), 1);
  }
  ~DiskFull() { ::unsetenv("AEROFRAC_TEST_FULL"); }
  DiskFull(const DiskFull&) = delete;
  DiskFull& operator=(const DiskFull&) = delete;
};

inline std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline void write_file(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << s;
}

// A fresh folder under the system's temporary folder, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "aerofrac-rel-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path operator/(const std::string& s) const { return path / s; }
};

struct Proc {
  pid_t pid = -1;
  fs::path log;
};

// Starts aerofrac with `args`, stdout and stderr into `log`. max_memory_bytes (if not 0) caps its
// address space: a test of unbounded reading must not take the machine's memory with it.
// `in_child` (when given) runs in the child just before the exec: a working folder, a limit.
inline Proc spawn(const std::vector<std::string>& args, const fs::path& log,
                  std::uint64_t max_memory_bytes = 0, const std::function<void()>& in_child = {}) {
  Proc p;
  p.log = log;
  std::vector<std::string> all = {aerofrac_bin()};
  all.insert(all.end(), args.begin(), args.end());
  p.pid = ::fork();
  if (p.pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    // Not under AddressSanitizer: its shadow memory alone maps terabytes of address space, and
    // the binary under test is built with it too (the timeouts still catch a runaway read).
    if (max_memory_bytes && !kUnderAsan) {
      const rlimit lim{max_memory_bytes, max_memory_bytes};
      ::setrlimit(RLIMIT_AS, &lim);
    }
    if (in_child) in_child();
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return p;
}

struct Outcome {
  int code = -1;    // exit code, or -1 when killed by a signal
  int signal = 0;   // the signal that killed it
  std::string out;  // stdout + stderr
};

inline Outcome outcome_of(const Proc& p, int status) {
  Outcome o;
  if (WIFEXITED(status)) o.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  o.out = read_file(p.log);
  return o;
}

inline Outcome wait_for(const Proc& p) {
  int status = 0;
  while (::waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
  }
  return outcome_of(p, status);
}

inline Outcome run(const std::vector<std::string>& args, const fs::path& log) {
  return wait_for(spawn(args, log));
}

// wait_for, but a process still running after timeout_s is killed (SIGKILL) and reported with
// code -1, signal SIGKILL: a test of something that used to hang fails instead of hanging.
inline Outcome wait_at_most(const Proc& p, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(p.pid, &status, WNOHANG);
    if (r == p.pid) break;
    if (r < 0 && errno != EINTR) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      ::kill(p.pid, SIGKILL);
      while (::waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return outcome_of(p, status);
}

// `run` with the tiny coupled scene of these tests: 367 grains, 7 x 7 gas grid, outputs every 149
// steps.
inline std::vector<std::string> tiny(const std::string& end_time,
                                     std::vector<std::string> more = {}) {
  std::vector<std::string> a = {"run",
                                "--set",
                                "cell.width=0.003",
                                "--set",
                                "cell.length=0.003",
                                "--set",
                                "run.output_interval=1e-5",
                                "--set",
                                "render.long_side_px=256",
                                "--set",
                                "render.movie=false",
                                "--set",
                                "run.end_time=" + end_time};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}
inline std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A tiny rendered run (4 outputs, 256 px frames, no movie), made once per test suite and copied
// into run_dir for each test.
class RenderedRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    made_ = new TempDir;
    const Outcome o = run(cat(tiny("3e-5"), {"--out", (made_->path / "run").string()}),
                          made_->path / "setup.log");
    ASSERT_EQ(o.code, 0) << o.out;
  }
  static void TearDownTestSuite() {
    delete made_;
    made_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(made_ && fs::exists(made_->path / "run" / "frames" / "density_00003.png"));
    fs::copy(made_->path / "run", run_dir, fs::copy_options::recursive);
  }
  inline static TempDir* made_ = nullptr;
  TempDir tmp;
  fs::path run_dir = tmp / "run";
};

// Every file below `dir` (relative path) with a hash of its bytes; symlinks by their target.
inline std::map<std::string, std::string> folder_snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_symlink()) {
      m[rel] = "-> " + fs::read_symlink(e.path()).string();
    } else if (e.is_regular_file()) {
      const std::string b = read_file(e.path());
      Hasher h;
      h.add_bytes(b.data(), b.size());
      m[rel] = h.hex();
    } else {
      m[rel] = "dir";
    }
  }
  return m;
}

// metrics.csv without the wall-clock column (the last one).
inline std::vector<std::string> metrics_rows(const fs::path& run) {
  std::vector<std::string> rows;
  std::istringstream in(read_file(run / "metrics.csv"));
  for (std::string line; std::getline(in, line);) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

// A top-level value of a run's summary.json: a string as it is, anything else as JSON text;
// empty when the file or the key is missing.
inline std::string summary_value(const fs::path& run, const std::string& key) {
  const nlohmann::json j = nlohmann::json::parse(read_file(run / "summary.json"), nullptr, false);
  if (!j.is_object() || !j.contains(key)) return "";
  const nlohmann::json& v = j.at(key);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// The same state_hash, metrics rows (but wall_s), frames and fields, byte for byte.
inline void expect_same_run(const fs::path& a, const fs::path& b) {
  EXPECT_FALSE(summary_value(a, "state_hash").empty());
  EXPECT_EQ(summary_value(a, "state_hash"), summary_value(b, "state_hash"));
  EXPECT_EQ(summary_value(a, "gas_hash"), summary_value(b, "gas_hash"));
  EXPECT_EQ(summary_value(a, "steps"), summary_value(b, "steps"));
  EXPECT_EQ(metrics_rows(a), metrics_rows(b));
  for (const char* sub : {"frames", "fields"}) {
    auto fa = folder_snapshot(a / sub), fb = folder_snapshot(b / sub);
    EXPECT_EQ(fa, fb) << sub << " differ between " << a << " and " << b;
  }
}

// Waits until RUN/metrics.csv has at least `rows` data rows (or the process ended).
inline bool wait_rows(const Proc& p, const fs::path& run, std::size_t rows, double timeout_s = 60) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (metrics_rows(run).size() >= rows + 1) return true;
    int status;
    if (::waitpid(p.pid, &status, WNOHANG) == p.pid) return false;  // ended (reaped!)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Keeps a spawned run stopped (SIGSTOP) while it lives, so that what a test does "while the run
// runs" cannot race with the run's end: a tiny run finishes in 0.4 s on a fast machine. The run
// goes on (SIGCONT) when this ends. `stopped` is false if the run had already ended (reaped!).
struct Paused {
  explicit Paused(const Proc& p) : pid(p.pid) {
    ::kill(pid, SIGSTOP);
    int status = 0;
    stopped = ::waitpid(pid, &status, WUNTRACED) == pid && WIFSTOPPED(status);
  }
  ~Paused() { ::kill(pid, SIGCONT); }
  Paused(const Paused&) = delete;
  Paused& operator=(const Paused&) = delete;
  pid_t pid;
  bool stopped = false;
};

}  // namespace af::test
