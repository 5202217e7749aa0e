// Issue R, round three: what a hostile user tried beyond issue M, through the binary. A crafted
// checkpoint, in-range values that hung or gave nonsense, signals delivered twice or inside a
// long step, a file-size limit, a thread count from the environment, start paths a scene file
// cannot hold. Each ends in exit 2 before anything is written, in a correct run, or (a stop or a
// failed write) in exit 1/130/143 with the last checkpoint kept. AEROFRAC_TEST_BIN runs them
// against another binary: against 396cc09 each of them fails.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdlib>

#include "cli_util.hpp"
#include "io/checkpoint.hpp"
#include "run/checkpoint_state.hpp"

namespace af::test {
namespace {

// What used to hang is given this long before it fails.
constexpr double kTimeoutS = 60;

Outcome run_bounded(const std::vector<std::string>& args, const fs::path& log) {
  return wait_at_most(spawn(args, log), kTimeoutS);
}

// Exit 2, `message` in the output, `out` not created.
void expect_refused(const Outcome& o, const std::string& message, const fs::path& out) {
  EXPECT_EQ(o.code, 2) << "signal " << o.signal << ": " << o.out.substr(0, 2000);
  EXPECT_NE(o.out.find(message), std::string::npos)
      << "want: " << message << "\ngot: " << o.out.substr(0, 2000);
  EXPECT_FALSE(fs::exists(out)) << "a refused command wrote " << out;
}

std::vector<std::string> tiny_out(const std::string& end, const fs::path& out,
                                  std::vector<std::string> more = {}) {
  more.insert(more.end(),
              {"--set", "render.enabled=false", "--threads", "1", "--out", out.string()});
  return tiny(end, more);
}

// The grains of a CSV (one line per grain: x, y, radius, vx, vy) inside the 3 mm test cell.
fs::path grain_csv(const fs::path& p, const std::string& rows) {
  write_file(p, "x,y,radius,vx,vy\n" + rows);
  return p;
}

// ---- 1. a crafted checkpoint: correct checksums, grain arrays of unequal length ----

TEST(Hostile, ACraftedCheckpointIsRefusedByEveryCommandThatReadsIt) {
  TempDir tmp;
  // A run started from a file: its resume and export rebuild the grains from the checkpoint.
  std::string rows;
  for (int i = 0; i < 20; ++i)
    rows += std::to_string(0.0004 + 0.00012 * (i % 10)) + "," +
            std::to_string(0.0005 + 0.0005 * (i / 10)) + ",5e-5,0,0\n";
  const fs::path csv = grain_csv(tmp / "g.csv", rows);
  const fs::path run_dir = tmp / "run";
  ASSERT_EQ(run(tiny_out("2e-5", run_dir, {"--from", csv.string()}), tmp / "a.log").code, 0);
  const LoadedCheckpoint ck = read_checkpoint(run_dir / "checkpoint.bin");
  Simulation::State st;
  run::LoopState loop;
  run::decode_run_state(ck.payload(), "ck", st, loop);
  for (const int which : {0, 1}) {
    Simulation::State bad = st;
    if (which == 0) bad.grains.x.clear();                                    // x's count set to 0
    if (which == 1) bad.grains.radius.resize(bad.grains.radius.size() / 2);  // radius's to n/2
    write_checkpoint(run_dir / "checkpoint.bin", ck.header, run::encode_run_state(bad, loop));
    const std::string name = (run_dir / "checkpoint.bin").string();
    expect_refused(
        run_bounded(tiny_out("2e-5", tmp / "from", {"--from", run_dir.string()}), tmp / "from.log"),
        "the grain arrays have unequal lengths", tmp / "from");
    const Outcome r = run_bounded(
        {"run", "--resume", run_dir.string(), "--set", "run.end_time=3e-5"}, tmp / "resume.log");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(name), std::string::npos) << r.out;
    const Outcome e = run_bounded(
        {"export", run_dir.string(), "--format", "csv", "--out", (tmp / "exp").string()},
        tmp / "export.log");
    EXPECT_EQ(e.code, 2) << e.out;
    EXPECT_NE(e.out.find(name), std::string::npos) << e.out;
  }
}

// ---- 3-5, 14: in-range values that hung, gave nonsense or failed after starting ----

struct InRange {
  const char* name;
  std::vector<std::string> sets;
  const char* message;
};

void PrintTo(const InRange& c, std::ostream* os) {
  *os << c.name;
}

class InRangeNonsense : public ::testing::TestWithParam<InRange> {};

TEST_P(InRangeNonsense, IsRefusedBeforeTheFolderIsTouched) {
  TempDir tmp;
  std::vector<std::string> more;
  for (const std::string& kv : GetParam().sets) more.insert(more.end(), {"--set", kv});
  expect_refused(run_bounded(tiny_out("3e-5", tmp / "run", more), tmp / "log"), GetParam().message,
                 tmp / "run");
}

INSTANTIATE_TEST_SUITE_P(
    Hostile, InRangeNonsense,
    ::testing::Values(
        // 3: the schedule's setup looped ~1e12 times or forever; SIGINT was ignored.
        InRange{"checkpoint_interval_denormal",
                {"run.checkpoint_interval=5e-324"},
                "key 'run.checkpoint_interval' = 4.94066e-324 s is shorter than the time step"},
        InRange{"checkpoint_interval_tiny",
                {"run.checkpoint_interval=1e-20"},
                "key 'run.checkpoint_interval' = 1e-20 s is shorter than the time step"},
        // 4: up to 1e9 explicit sub-steps in one step, signals checked only between steps.
        InRange{"viscosity_denormal", {"gas.viscosity=5e-324"}, "sub-steps"},
        InRange{"safety_denormal", {"gas.safety=5e-324"}, "sub-steps"},
        // 5: lround(end_time / dt) overflowed; the run "completed" after one step, exit 0.
        InRange{"density_tiny",
                {"grains.density=1e-30"},
                "key 'run.end_time' = 3e-05 s is 2.24e+19 steps"},
        InRange{"density_tinier", {"grains.density=1e-300"}, "the time step dt = "},
        InRange{"p0_denormal", {"gas.p0=5e-324"}, "key 'gas.p0' = 4.94066e-324 Pa"},
        // 14: never runnable, once exit 1 after starting.
        InRange{"packing_tolerance_denormal",
                {"grains.packing_tolerance=5e-324"},
                "the packing did not relax below ten times the tolerance"},
        InRange{"restitution_denormal",
                {"grains.restitution=5e-324"},
                "above the stability limit 0.828 / w0 of the damped contact"},
        // 8: the implicit solve lost 88% of the gas by 0.1 ms at 0.01, exit 0.
        InRange{"implicit_tolerance_loose",
                {"gas.solver=implicit", "gas.tolerance=0.01"},
                "key 'gas.tolerance': value 0.01 out of range"}),
    [](const auto& info) { return std::string(info.param.name); });

// 4: a start file with a grain at 1e20 m/s (the gas sub-steps) or 1e300 m/s (its energy inf,
// which the watchdog once passed: its bound was infinite too); 5: a radius of 1e-200 m, dt 0.
TEST(Hostile, AStartFileThatCannotRunIsRefusedBeforeTheFolderIsTouched) {
  TempDir tmp;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0.0015,0.0015,5e-5,1e20,0\n", "sub-steps"},
      {"0.0015,0.0015,5e-5,1e300,0\n", "the grains' kinetic energy at the start is inf J"},
      {"0.0015,0.0015,1e-200,0,0\n0.001,0.001,5e-5,0,0\n", "the time step dt = "}};
  int k = 0;
  for (const auto& [rows, message] : cases) {
    const fs::path csv = grain_csv(tmp / ("g" + std::to_string(k++) + ".csv"), rows);
    expect_refused(
        run_bounded(tiny_out("3e-5", tmp / "run", {"--from", csv.string()}), tmp / "log"), message,
        tmp / "run");
  }
}

// 11: OMP_NUM_THREADS=100000 segfaulted after the folder was claimed, 2000 made a 0.2 s run
// last over a minute; the environment is held to --threads' range.
TEST(Hostile, AThreadCountFromTheEnvironmentOutOfRangeIsRefused) {
  TempDir tmp;
  for (const char* n : {"100000", "2000", "0", "two"}) {
    ::setenv("OMP_NUM_THREADS", n, 1);
    const Outcome o = run_bounded(tiny_out("3e-5", tmp / "run"), tmp / "log");
    ::setenv("OMP_NUM_THREADS", "2", 1);
    expect_refused(o, std::string("OMP_NUM_THREADS=") + n + ": give a thread count from 1 to 1024",
                   tmp / "run");
  }
}

// 12: a relative --from inside a folder whose name holds a quote or non-ASCII: the run
// finished, but its scene.toml named a path no resume or export could read.
TEST(Hostile, AStartPathTheSceneFileCannotHoldIsRefused) {
  TempDir tmp;
  for (const char* dir_name : {"with\"quote", "caf\xc3\xa9"}) {
    const fs::path dir = tmp / dir_name;
    fs::create_directories(dir);
    grain_csv(dir / "g.csv", "0.0015,0.0015,5e-5,0,0\n");
    // Started inside that folder, so that the relative path becomes the folder's.
    const Proc p = spawn(tiny_out("3e-5", tmp / "run", {"--from", "g.csv"}), tmp / "log", 0, [&] {
      if (::chdir(dir.c_str()) != 0) ::_exit(126);
    });
    const Outcome o = wait_at_most(p, kTimeoutS);
    expect_refused(o, "key 'grains.from': the start file's absolute path", tmp / "run");
  }
}

// ---- 9, 10, and item 3: signals ----

// A run long enough to be signalled in the middle (the tiny scene to 2 ms: ~30,000 steps).
std::vector<std::string> long_run(const fs::path& out) {
  return tiny_out("2e-3", out, {"--set", "run.checkpoint_interval=1e-5"});
}

// 9: coreutils `timeout` sends SIGTERM to the process and then to its group; the second copy
// once killed the run (SA_RESETHAND), sometimes mid-checkpoint (exit 143 with no message, no
// checkpoint.bin, a stale .lock). One request delivered twice is one request: the run stops at
// a checkpoint, says so, and leaves no lock.
TEST(Hostile, OneStopRequestDeliveredTwiceIsOneRequest) {
  TempDir tmp;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const fs::path out = tmp / ("run" + std::to_string(attempt));
    const Proc p = spawn(long_run(out), tmp / "log");
    ASSERT_TRUE(wait_rows(p, out, 2)) << read_file(tmp / "log");
    // Once right after a checkpoint may have begun, once anywhere.
    if (attempt % 2) std::this_thread::sleep_for(std::chrono::milliseconds(3 * attempt));
    ::kill(p.pid, SIGTERM);
    ::kill(p.pid, SIGTERM);
    const Outcome o = wait_at_most(p, kTimeoutS);
    EXPECT_EQ(o.code, 143) << "signal " << o.signal << ": " << o.out;
    EXPECT_NE(o.out.find("SIGTERM: stopped at t = "), std::string::npos) << o.out;
    EXPECT_NO_THROW((void)read_checkpoint(out / "checkpoint.bin")) << o.out;
    EXPECT_FALSE(fs::exists(out / ".lock"));
    for (const auto& e : fs::directory_iterator(out))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// A signal inside a long gas update (here about 58,000 explicit sub-steps a step, 0.3 s, on a
// 28 x 28 grid at gas.safety = 3e-6) is honoured within kInterruptibleSubsteps sub-steps of the
// update: the step is given up and the last good state is the checkpoint, which resumes.
TEST(Hostile, ASignalInsideALongGasUpdateStopsTheRunWithinBoundedTime) {
  TempDir tmp;
  const fs::path out = tmp / "run";
  const Proc p = spawn(
      tiny_out("1e-3", out, {"--set", "gas.safety=3e-6", "--set", "gas.dx=1.07e-4"}), tmp / "log");
  ASSERT_TRUE(wait_rows(p, out, 1)) << read_file(tmp / "log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(p.pid, SIGINT);
  const Outcome o = wait_at_most(p, kTimeoutS);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(o.code, 130) << "signal " << o.signal << ": " << o.out;
  EXPECT_NE(o.out.find("SIGINT: arrived inside a long gas update"), std::string::npos) << o.out;
  EXPECT_LT(waited, 5.0) << o.out;
  const Outcome r =
      run_bounded({"run", "--resume", out.string(), "--set", "run.end_time=2e-7", "--threads", "1"},
                  tmp / "resume.log");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("resuming"), std::string::npos) << r.out;
}

// Item 3: a signal while a large packing relaxes (400,000 grains: seconds) stops the run within a
// relaxation sweep, before the folder is touched.
TEST(Hostile, ASignalWhileThePackingIsMadeStopsBeforeAnythingIsWritten) {
  TempDir tmp;
  const fs::path out = tmp / "run";
  const Proc p = spawn({"run", "--set", "cell.width=0.1", "--set", "cell.length=0.1", "--set",
                        "render.enabled=false", "--threads", "1", "--out", out.string()},
                       tmp / "log");
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(p.pid, SIGTERM);
  const Outcome o = wait_at_most(p, kTimeoutS);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(o.code, 143) << "signal " << o.signal << ": " << o.out;
  EXPECT_NE(o.out.find("SIGTERM: stopped while the packing was made; nothing was written"),
            std::string::npos)
      << o.out;
  EXPECT_LT(waited, 5.0);
  EXPECT_FALSE(fs::exists(out));
}

// 10: `ulimit -f` below a checkpoint's size: SIGXFSZ killed the run (rc 153) with no message, a
// truncated temporary and no checkpoint. The write now fails as on a full disk: exit 1, the
// message names the file, no temporary is left, and the earlier files are intact.
TEST(Hostile, AFileSizeLimitFailsTheWriteWithAMessageInsteadOfKillingTheRun) {
  TempDir tmp;
  const fs::path out = tmp / "run";
  const Proc p = spawn(tiny_out("3e-5", out), tmp / "log", 0, [] {
    const rlimit lim{16 * 1024, 16 * 1024};  // below the checkpoint (48 KB), above the rest
    ::setrlimit(RLIMIT_FSIZE, &lim);
  });
  const Outcome o = wait_at_most(p, kTimeoutS);
  EXPECT_EQ(o.code, 1) << "signal " << o.signal << ": " << o.out;
  EXPECT_NE(o.out.find("checkpoint.bin.tmp."), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("File too large"), std::string::npos) << o.out;
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  EXPECT_TRUE(fs::exists(out / "metrics.csv"));
  EXPECT_FALSE(fs::exists(out / ".lock"));
}

}  // namespace
}  // namespace af::test
