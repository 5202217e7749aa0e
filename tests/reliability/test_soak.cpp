// The soak test of issue M ("nothing lost, nothing silent"): one tiny run, with frames, fields
// and a checkpoint every half output interval, interrupted 30 times at random moments (a seeded
// RNG: the same moments every time) by SIGKILL or SIGTERM, each time resumed with `run --resume`
// (at 1 or 2 threads), ends exactly as the uninterrupted run: the state hash, every metrics row
// but the wall-time column, every frame PNG and every field .npy, and nothing else left behind.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "cli_util.hpp"
#include "io/checkpoint.hpp"

namespace af::test {
namespace {

// 0.12 ms of the tiny scene: 1789 steps (0.5 to 2 s on a free core), 13 outputs (every 149
// steps, the last at the end), a checkpoint every 75 steps. The 30 interruptions take the run
// most of the way, often past its end (then into its end checkpoint, end output, summary, and
// resumes of the finished run). Their delays are fractions of the uninterrupted run's wall
// time, so that a faster step (or a quieter machine) does not make them land after the end.
const std::string kEnd = "1.2e-4";
const std::vector<std::string> kMore = {"--set", "run.checkpoint_interval=2.5e-6"};
constexpr int kInterruptions = 30;

// The step of RUN/checkpoint.bin, or -1 while there is none (or it is being replaced).
long checkpoint_step(const fs::path& run) {
  try {
    return parse_checkpoint(read_file(run / "checkpoint.bin"), "checkpoint.bin").step;
  } catch (const CheckpointError&) {
    return -1;
  }
}

// Any temporary (NAME.tmp, NAME.tmp.<pid>) or lock left anywhere below `dir`.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp") != std::string::npos || name == ".lock" ||
        name.find(".progress") != std::string::npos)
      found.push_back(fs::relative(e.path(), dir).string());
  }
  return found;
}

// The child's status once it ended; polls so that a wait can be cut short.
struct Child {
  Proc p;
  bool ended = false;
  int status = 0;
  bool poll() {
    if (!ended && ::waitpid(p.pid, &status, WNOHANG) == p.pid) ended = true;
    return ended;
  }
  Outcome finish() {
    if (!ended) {
      while (::waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
      }
      ended = true;
    }
    return outcome_of(p, status);
  }
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

TEST(Soak, ThirtyRandomKillsAndResumesEndAsTheUninterruptedRun) {
  TempDir tmp;
  const auto t_start = Clock::now();
  const fs::path ref = tmp / "ref", run_dir = tmp / "run";
  auto fresh_args = [&](const fs::path& dir, int threads) {
    return cat(tiny(kEnd, kMore),
               {"--dump-fields", "--threads", std::to_string(threads), "--out", dir.string()});
  };
  const Outcome r = run(fresh_args(ref, 2), tmp / "ref.log");
  ASSERT_EQ(r.code, 0) << r.out;
  const double ref_wall = seconds_since(t_start);

  std::mt19937_64 rng(20261215);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  int kills = 0, terms = 0, finished_early = 0, restarts = 0;
  long last_step = -1;
  for (int i = 0; i < kInterruptions; ++i) {
    const int sig = rng() % 2 ? SIGKILL : SIGTERM;
    const int threads = 1 + static_cast<int>(rng() % 2);
    // Half the moments anywhere from the start (the start-up, the resume's rewrite of
    // metrics.csv, the first steps), half once the segment has made progress (a new checkpoint)
    // and then somewhere within the next output or two, so that the run moves on between kills.
    const bool anywhere = rng() % 2 == 0;
    const double delay = anywhere ? uniform(0.0, 0.2 * ref_wall) : uniform(0.0, 0.03 * ref_wall);
    const long step_before = checkpoint_step(run_dir);
    // A run killed before its first checkpoint is started again (its folder holds the same
    // scene, no checkpoint); otherwise it is resumed.
    const bool resume = step_before >= 0;
    if (!resume && i > 0) ++restarts;
    const auto t_seg = Clock::now();
    const fs::path log = tmp / ("segment" + std::to_string(i) + ".log");
    Child c{spawn(resume ? std::vector<std::string>{"run", "--resume", run_dir.string(),
                                                    "--threads", std::to_string(threads)}
                         : fresh_args(run_dir, threads),
                  log)};
    // A segment never gets past its second new checkpoint, whatever the wall times: on a machine
    // whose speed changes between the reference run and the segments, delays in seconds alone let
    // the run reach its end in a few segments, and the rest would soak nothing.
    long first_new = -1;
    auto second_new_checkpoint = [&] {
      const long s = checkpoint_step(run_dir);
      if (s > step_before && first_new < 0) first_new = s;
      return first_new >= 0 && s > first_new;
    };
    if (!anywhere) {
      const auto t0 = Clock::now();
      while (!c.poll() && checkpoint_step(run_dir) <= step_before && seconds_since(t0) < 30)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const auto t1 = Clock::now();
    while (!c.poll() && seconds_since(t1) < delay && !second_new_checkpoint())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const bool was_running = !c.poll();
    if (was_running) ::kill(c.p.pid, sig);
    const Outcome o = c.finish();
    const std::string what = "interruption " + std::to_string(i) + " (" +
                             (sig == SIGKILL ? "SIGKILL" : "SIGTERM") + " after " +
                             std::to_string(delay) + " s" + (anywhere ? "" : " past a checkpoint") +
                             (resume ? ", a resume" : ", a fresh start") + "): " + o.out;
    if (!was_running || o.code == 0) {
      // The run ended before the signal: it must have ended well.
      EXPECT_EQ(o.code, 0) << what;
      ++finished_early;
    } else if (sig == SIGKILL) {
      EXPECT_EQ(o.signal, SIGKILL) << what;
      ++kills;
    } else {
      // Before the handler is installed SIGTERM ends the process as SIGKILL would; after, the
      // run checkpoints and exits 143.
      EXPECT_TRUE(o.code == 143 || o.signal == SIGTERM) << what;
      if (o.code == 143) {
        EXPECT_NE(o.out.find("SIGTERM: "), std::string::npos) << what;
        EXPECT_GE(checkpoint_step(run_dir), 0) << what;
      }
      ++terms;
    }
    // Never a refusal or a failure: exit 1 or 2 would be a bug of the resume.
    EXPECT_NE(o.code, 1) << what;
    EXPECT_NE(o.code, 2) << what;
    const long step_after = checkpoint_step(run_dir);
    EXPECT_GE(step_after, last_step) << "the checkpoint went back: " << what;
    last_step = std::max(last_step, step_after);
    // AF_SOAK_VERBOSE=1: one line per interruption (what, when, the checkpoint step before and
    // after, how long it took), for a soak that fails or runs long.
    if (std::getenv("AF_SOAK_VERBOSE"))
      std::printf("segment %2d: %s %s delay %.3f s, step %ld -> %ld, %.2f s\n", i,
                  sig == SIGKILL ? "KILL" : "TERM", anywhere ? "anywhere" : "progress", delay,
                  step_before, step_after, seconds_since(t_seg));
    if (HasFailure()) break;
  }
  // The run's end, uninterrupted.
  const Outcome end = run({"run", "--resume", run_dir.string(), "--threads", "2"}, tmp / "end.log");
  ASSERT_EQ(end.code, 0) << end.out;
  expect_same_run(ref, run_dir);
  EXPECT_EQ(read_file(ref / "scene.toml"), read_file(run_dir / "scene.toml"));
  EXPECT_EQ(metrics_rows(run_dir).size(), 14u);  // header + 13 outputs
  EXPECT_EQ(leftovers(run_dir), std::vector<std::string>{});
  const double total = seconds_since(t_start);
  std::printf(
      "soak: %d SIGKILL, %d SIGTERM, %d ended before the signal, %d fresh starts again; last "
      "checkpoint before the end at step %ld; uninterrupted run %.1f s, whole test %.1f s\n",
      kills, terms, finished_early, restarts, last_step, ref_wall, total);
  // Most interruptions must land inside the run, or the test soaks nothing.
  EXPECT_GE(kills + terms, kInterruptions * 2 / 3);
}

}  // namespace
}  // namespace af::test
