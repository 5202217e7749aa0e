#include "sweep/run_pool.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <map>
#include <string>

#include "core/process.hpp"
#include "core/signal_guard.hpp"
#include "io/run_files.hpp"

namespace af::sweep {

namespace {

namespace fs = std::filesystem;

// The pool's pid, given to each run it starts.
constexpr const char* kParentEnv = "AEROFRAC_SWEEP_POOL";

void say(const std::string& line) {
  std::fputs(("aerofrac sweep: " + line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

std::string last_line(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::string line;
  for (std::string l; std::getline(f, l);)
    if (!l.empty()) line = l;
  return line;
}

class RunPool {
 public:
  RunPool(const std::vector<PlannedRun>& runs, const std::vector<RunState>& states,
          const PoolOptions& o)
      : runs_(runs), states_(states), o_(o) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (states[i] == RunState::finished) {
        say(fmt::format("{}: finished before (summary.json, same scene): skipped", runs[i].name));
        continue;
      }
      todo_.push_back(i);
    }
    to_run_ = todo_.size();
  }
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  void check_signal();
  void start_more();
  bool wait_one();  // false: nothing more to wait for
  void finished(std::size_t i, int status, double wall);
  fs::path log_of(std::size_t i) const { return o_.out / "logs" / (runs_[i].name + ".log"); }

  const std::vector<PlannedRun>& runs_;
  const std::vector<RunState>& states_;
  const PoolOptions& o_;
  std::deque<std::size_t> todo_;
  std::size_t to_run_ = 0;
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running_;
  int failed_ = 0, stopped_ = 0, done_now_ = 0, started_ = 0;
  int stop_signal_ = 0;
  const SignalGuard* signals_ = nullptr;  // while run() runs
  bool forwarded_ = false;
  Clock::time_point stop_at_;
};

int RunPool::run() {
  const auto sweep_start = Clock::now();
  {
    // No SA_RESTART (core/signal_guard.hpp): a signal makes waitpid return EINTR.
    SignalGuard signals;
    signals_ = &signals;
    while (!todo_.empty() || !running_.empty()) {
      check_signal();
      start_more();
      if (running_.empty() || !wait_one()) break;
    }
    signals_ = nullptr;
  }
  const double sweep_wall = std::chrono::duration<double>(Clock::now() - sweep_start).count();
  say(fmt::format("{} run{} done now, {} skipped, {} stopped, {} failed; {:.0f} s", done_now_,
                  done_now_ == 1 ? "" : "s", runs_.size() - to_run_, stopped_, failed_,
                  sweep_wall));
  if (stop_signal_) return 128 + stop_signal_;
  return failed_ || stopped_ ? 1 : 0;
}

void RunPool::check_signal() {
  if (signals_ && signals_->signal() && !stop_signal_) {
    stop_signal_ = signals_->signal();
    stop_at_ = Clock::now();
    say(fmt::format(
        "{}: stopping; each running run writes a checkpoint (the next sweep resumes it)",
        stop_signal_ == SIGINT ? "SIGINT" : "SIGTERM"));
    todo_.clear();
  }
  // The runs get their SIGTERM after a grace time: a signal sent to every aerofrac process
  // (kill by name) has reached them already, and the run loop takes a second one as "stop
  // at once, without a checkpoint".
  constexpr auto kForwardDelay = std::chrono::seconds(3);
  if (stop_signal_ && !forwarded_ && Clock::now() - stop_at_ >= kForwardDelay) {
    for (const auto& [pid, run] : running_) ::kill(pid, SIGTERM);
    forwarded_ = true;
  }
}

void RunPool::start_more() {
  while (!stop_signal_ && static_cast<int>(running_.size()) < o_.jobs && !todo_.empty()) {
    const std::size_t i = todo_.front();
    todo_.pop_front();
    const PlannedRun& r = runs_[i];
    const fs::path log = log_of(i);
    std::error_code ec;
    if (!resumes(states_[i])) fs::remove(log, ec);
    SpawnOptions spawn;
    spawn.output = log;
    spawn.own_group = true;
    spawn.env = {fmt::format("{}={}", kParentEnv, ::getpid())};
    std::vector<std::string> args = o_.args;
    args.insert(args.end(), {"--only", r.name});
    const pid_t pid = spawn_program(o_.program, args, spawn);
    if (pid < 0) {
      std::fprintf(stderr, "aerofrac sweep: %s: cannot start %s with its log %s\n", r.name.c_str(),
                   o_.program.c_str(), log.c_str());
      ++failed_;
      continue;
    }
    running_[pid] = {i, Clock::now()};
    ++started_;
    say(fmt::format("{}: {} -> started, pid {} ({} of {}; log {})", r.name, state_text(states_[i]),
                    pid, started_, to_run_, log.string()));
  }
}

bool RunPool::wait_one() {
  int status = 0;
  // Blocks until a run ends, except while a stop waits for its grace time to pass.
  const bool waiting = stop_signal_ && !forwarded_;
  const pid_t pid = ::waitpid(-1, &status, waiting ? WNOHANG : 0);
  if (pid == 0) {
    ::usleep(100000);
    return true;
  }
  if (pid < 0) return errno == EINTR;
  auto it = running_.find(pid);
  if (it == running_.end()) return true;
  const auto [i, t0] = it->second;
  running_.erase(it);
  finished(i, status, std::chrono::duration<double>(Clock::now() - t0).count());
  return true;
}

void RunPool::finished(std::size_t i, int status, double wall) {
  const std::string& name = runs_[i].name;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::error_code ec;
  if (code == 0 && fs::exists(runs_[i].dir / run_file::kSummary, ec)) {
    ++done_now_;
    say(fmt::format("{}: done in {:.0f} s", name, wall));
  } else if (code == 128 + SIGTERM || code == 128 + SIGINT) {
    ++stopped_;
    say(fmt::format("{}: stopped after {:.0f} s, checkpoint written: {}", name, wall,
                    last_line(log_of(i))));
  } else {
    ++failed_;
    const std::string why = WIFSIGNALED(status)
                                ? fmt::format("killed by signal {}", WTERMSIG(status))
                                : fmt::format("exit {}", code);
    say(fmt::format("{}: FAILED ({}) after {:.0f} s: {}", name, why, wall, last_line(log_of(i))));
  }
}

}  // namespace

int run_pool(const std::vector<PlannedRun>& runs, const std::vector<RunState>& states,
             const PoolOptions& options) {
  return RunPool(runs, states, options).run();
}

void follow_pool_parent() {
  const char* parent = std::getenv(kParentEnv);
  if (!parent) return;
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  // The pool died between starting this run and the line above: no signal will come.
  if (std::to_string(::getppid()) != parent) ::_exit(1);
}

}  // namespace af::sweep
