// Checkpoint and resume through the command line: a run to 2T equals a run to T resumed to 2T
// (state_hash, metrics rows but wall_s, frames and fields byte for byte); Ctrl-C and SIGTERM
// checkpoint and stop; failed writes stop the run with its last checkpoint intact.
#include <gtest/gtest.h>

#include "cli_util.hpp"
#include "io/checkpoint.hpp"

namespace af::test {
namespace {

// t = 4e-5 s is 596 steps, 5 outputs (every 149 steps).
const std::string kEnd = "4e-5";

CheckpointHeader header_of(const fs::path& run) {
  return parse_checkpoint(read_file(run / "checkpoint.bin"), "checkpoint.bin");
}

Outcome full_run(const TempDir& tmp, const std::string& name, const std::string& end = kEnd) {
  return run(cat(tiny(end), {"--dump-fields", "--threads", "2", "--out", (tmp / name).string()}),
             tmp / (name + ".log"));
}

TEST(Resume, ARunToTResumedTo2TEqualsARunTo2T) {
  TempDir tmp;
  ASSERT_EQ(full_run(tmp, "full").code, 0);
  // The end at an output time (2e-5 s, step 298) and between two (2.5e-5 s, step 373): the
  // forced end-of-run output row of the short run is not one of the long run's, and the resume
  // drops it.
  for (const std::string t : {"2e-5", "2.5e-5"}) {
    const fs::path part = tmp / ("part_" + t);
    ASSERT_EQ(run(cat(tiny(t), {"--dump-fields", "--threads", "2", "--out", part.string()}),
                  tmp / "a.log")
                  .code,
              0);
    const CheckpointHeader h = header_of(part);
    EXPECT_TRUE(h.finished);
    EXPECT_EQ(std::to_string(h.step), summary_value(part, "steps"));
    // At another thread count: the state is bitwise the same at any thread count.
    const Outcome r = run({"run", "--resume", part.string(), "--set", "run.end_time=" + kEnd,
                           "--dump-fields", "--threads", "1"},
                          tmp / "b.log");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("resuming " + part.string() + " from t = "), std::string::npos) << r.out;
    // No packing is built to be overwritten: the simulation starts from the checkpoint's grains,
    // and the summary still reports the run's start (the checkpoint keeps it).
    EXPECT_NE(r.out.find("built from the checkpoint's grains"), std::string::npos) << r.out;
    expect_same_run(tmp / "full", part);
    const std::string full_summary = read_file(tmp / "full" / "summary.json");
    const std::string part_summary = read_file(part / "summary.json");
    const auto packing = [](const std::string& s) {
      const auto at = s.find("\"packing\"");
      return at == std::string::npos ? std::string() : s.substr(at, s.find('}', at) - at);
    };
    EXPECT_FALSE(packing(full_summary).empty());
    EXPECT_EQ(packing(part_summary), packing(full_summary));
    EXPECT_EQ(summary_value(part, "resumed_from_step"), std::to_string(h.step));
    // The resolved scene now says the new end time.
    EXPECT_EQ(read_file(part / "scene.toml"), read_file(tmp / "full" / "scene.toml"));
  }
}

// A checkpoint of format version 3 (written before the start was recorded) still resumes, to
// the same run: the packing is built again, as it was then, and overwritten by the state.
TEST(Resume, AVersion3CheckpointResumesToTheSameRun) {
  TempDir tmp;
  ASSERT_EQ(full_run(tmp, "full").code, 0);
  const fs::path part = tmp / "part";
  ASSERT_EQ(full_run(tmp, "part", "2e-5").code, 0);
  // The same checkpoint in the version-3 layout: the payload without its STRT section.
  const std::string bytes = read_file(part / "checkpoint.bin");
  CheckpointHeader h = parse_checkpoint(bytes, "checkpoint.bin");
  std::string payload = bytes.substr(kCheckpointHeaderSize);
  const std::size_t at = payload.rfind("STRT");
  ASSERT_NE(at, std::string::npos);
  payload = payload.substr(0, at) + "END.";
  h.version = 3;
  write_file(part / "checkpoint.bin", checkpoint_bytes(h, payload));
  const Outcome r = run({"run", "--resume", part.string(), "--set", "run.end_time=" + kEnd,
                         "--dump-fields", "--threads", "1"},
                        tmp / "b.log");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("a version-3 checkpoint: the packing was built again"), std::string::npos)
      << r.out;
  expect_same_run(tmp / "full", part);
}

TEST(Resume, AFinishedRunResumedAgainChangesNothingButWallClock) {
  TempDir tmp;
  ASSERT_EQ(full_run(tmp, "full", "2.5e-5").code, 0);
  const auto before = folder_snapshot(tmp / "full" / "frames");
  const auto rows = metrics_rows(tmp / "full");
  const Outcome r = run({"run", "--resume", (tmp / "full").string()}, tmp / "r.log");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(folder_snapshot(tmp / "full" / "frames"), before);
  EXPECT_EQ(metrics_rows(tmp / "full"), rows);
}

// Stops the run when its metrics show `rows` data rows; returns the outcome.
Outcome interrupt_at(const std::vector<std::string>& args, const fs::path& run_dir,
                     std::size_t rows, int sig, const fs::path& log) {
  const Proc p = spawn(args, log);
  const bool reached = wait_rows(p, run_dir, rows);
  EXPECT_TRUE(reached) << "the run ended before it was interrupted: " << read_file(log);
  if (reached) ::kill(p.pid, sig);
  return wait_for(p);
}

TEST(Resume, SigintAndSigtermCheckpointStopAndResumeBitwise) {
  TempDir tmp;
  const std::string end = "1e-4";  // 1490 steps, 11 outputs
  ASSERT_EQ(full_run(tmp, "full", end).code, 0);
  const fs::path run_dir = tmp / "run";
  const auto args = cat(tiny(end), {"--dump-fields", "--threads", "2", "--out", run_dir.string()});

  Outcome a = interrupt_at(args, run_dir, 3, SIGINT, tmp / "a.log");
  EXPECT_EQ(a.code, 130) << a.out;
  EXPECT_NE(a.out.find("SIGINT: stopped at t = "), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("continue with `aerofrac run --resume " + run_dir.string() + "`"),
            std::string::npos)
      << a.out;
  CheckpointHeader h = header_of(run_dir);
  EXPECT_FALSE(h.finished);
  EXPECT_GT(h.step, 0);
  EXPECT_FALSE(fs::exists(run_dir / "summary.json"));
  // Starting it over by mistake is refused: it would overwrite the checkpoint.
  const auto snap = folder_snapshot(run_dir);
  const Outcome again = run(args, tmp / "again.log");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.out.find("holds an interrupted run"), std::string::npos) << again.out;
  EXPECT_EQ(folder_snapshot(run_dir), snap);

  // Resume, and stop the resumed run too (SIGTERM), a few outputs later.
  const std::size_t rows = metrics_rows(run_dir).size() - 1;
  Outcome b = interrupt_at({"run", "--resume", run_dir.string(), "--dump-fields", "--threads", "1"},
                           run_dir, rows + 3, SIGTERM, tmp / "b.log");
  EXPECT_EQ(b.code, 143) << b.out;
  EXPECT_NE(b.out.find("SIGTERM: stopped at t = "), std::string::npos) << b.out;
  EXPECT_GT(header_of(run_dir).step, h.step);

  const Outcome c =
      run({"run", "--resume", run_dir.string(), "--dump-fields", "--threads", "2"}, tmp / "c.log");
  ASSERT_EQ(c.code, 0) << c.out;
  expect_same_run(tmp / "full", run_dir);
}

// No temporary left behind in `dir` by a failed write.
bool no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return false;
  return true;
}

TEST(DiskFull, AFailedFrameStopsTheRunWithItsLastCheckpointIntact) {
  TempDir tmp;
  ASSERT_EQ(full_run(tmp, "full").code, 0);
  const fs::path run_dir = tmp / "run";
  // A checkpoint every output interval; the frame of output 3 cannot be written.
  const auto args = cat(tiny(kEnd), {"--set", "run.checkpoint_interval=1e-5", "--dump-fields",
                                     "--threads", "2", "--out", run_dir.string()});
  Outcome a;
  {
    DiskFull full("density_00003.png");
    a = run(args, tmp / "a.log");
  }
  EXPECT_EQ(a.code, 1) << a.out;
  EXPECT_NE(a.out.find("aerofrac: output failed: " +
                       (run_dir / "frames" / "density_00003.png.tmp.").string()),
            std::string::npos)
      << a.out;
  EXPECT_NE(a.out.find(": write failed: No space left on device"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("the run stopped at t = 2.99828e-05 s (step 447)"), std::string::npos)
      << a.out;
  EXPECT_NE(a.out.find("its last checkpoint (t = "), std::string::npos) << a.out;
  EXPECT_NE(a.out.find(") is intact in " + (run_dir / "checkpoint.bin").string()),
            std::string::npos)
      << a.out;
  // The last checkpoint is the one of output 2 (step 298), not later.
  const CheckpointHeader h = header_of(run_dir);
  EXPECT_EQ(h.step, 298);
  EXPECT_FALSE(h.finished);
  EXPECT_TRUE(no_temporaries(run_dir / "frames"));
  const Outcome b = run({"run", "--resume", run_dir.string(), "--dump-fields"}, tmp / "b.log");
  ASSERT_EQ(b.code, 0) << b.out;
  expect_same_run(tmp / "full", run_dir);
}

TEST(DiskFull, AFailedMetricsWriteOnResumeLeavesTheCheckpointAsItWas) {
  TempDir tmp;
  const fs::path run_dir = tmp / "run";
  ASSERT_EQ(full_run(tmp, "run", "2e-5").code, 0);
  const std::string ck = read_file(run_dir / "checkpoint.bin");
  DiskFull full("metrics.csv");
  const Outcome a =
      run({"run", "--resume", run_dir.string(), "--set", "run.end_time=" + kEnd}, tmp / "a.log");
  EXPECT_EQ(a.code, 1) << a.out;
  EXPECT_NE(a.out.find("metrics.csv.tmp."), std::string::npos) << a.out;
  EXPECT_NE(a.out.find(": write failed: No space left on device"), std::string::npos) << a.out;
  EXPECT_TRUE(no_temporaries(run_dir));
  EXPECT_EQ(read_file(run_dir / "checkpoint.bin"), ck);
}

TEST(DiskFull, AFailedCheckpointWriteKeepsThePreviousCheckpoint) {
  TempDir tmp;
  const fs::path run_dir = tmp / "run";
  ASSERT_EQ(full_run(tmp, "run", "2e-5").code, 0);
  const std::string ck = read_file(run_dir / "checkpoint.bin");
  DiskFull full("checkpoint.bin");
  const Outcome a = run({"run", "--resume", run_dir.string(), "--set", "run.end_time=" + kEnd,
                         "--set", "run.checkpoint_interval=1e-5"},
                        tmp / "a.log");
  EXPECT_EQ(a.code, 1) << a.out;
  EXPECT_NE(a.out.find("checkpoint.bin.tmp."), std::string::npos) << a.out;
  EXPECT_NE(a.out.find(": write failed: No space left on device"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("its last checkpoint (t = "), std::string::npos) << a.out;
  EXPECT_EQ(read_file(run_dir / "checkpoint.bin"), ck);
  // And a run with no checkpoint yet says so.
  const fs::path fresh = tmp / "fresh";
  const Outcome b =
      run(cat(tiny("2e-5"), {"--set", "run.checkpoint_interval=1e-5", "--out", fresh.string()}),
          tmp / "b.log");
  EXPECT_EQ(b.code, 1) << b.out;
  EXPECT_NE(b.out.find("no checkpoint had been written yet"), std::string::npos) << b.out;
  EXPECT_FALSE(fs::exists(fresh / "checkpoint.bin"));
}

TEST(DiskFull, AnUnwritableOutputFolderIsAClearError) {
  TempDir tmp;
  write_file(tmp / "file", "x");
  const Outcome a =
      run(cat(tiny("2e-5"), {"--out", (tmp / "file" / "run").string()}), tmp / "a.log");
  EXPECT_EQ(a.code, 1) << a.out;
  EXPECT_NE(a.out.find("cannot create the run folder"), std::string::npos) << a.out;
}

TEST(Checkpoints, WallClockCheckpointsAreWrittenDuringTheRun) {
  TempDir tmp;
  const fs::path run_dir = tmp / "run";
  ASSERT_EQ(full_run(tmp, "full", "2e-5").code, 0);
  // A checkpoint every 30 ms of wall time; the run fails at output 2 (step 298).
  Outcome a;
  {
    DiskFull full("density_00002.png");
    a = run(cat(tiny("2e-5"), {"--set", "run.checkpoint_wall_minutes=0.0005", "--dump-fields",
                               "--out", run_dir.string()}),
            tmp / "a.log");
  }
  EXPECT_EQ(a.code, 1) << a.out;
  const CheckpointHeader h = header_of(run_dir);
  EXPECT_GT(h.step, 0);
  EXPECT_LT(h.step, 298);
  const Outcome b = run({"run", "--resume", run_dir.string(), "--dump-fields"}, tmp / "b.log");
  ASSERT_EQ(b.code, 0) << b.out;
  expect_same_run(tmp / "full", run_dir);
}

}  // namespace
}  // namespace af::test

namespace af::test {
namespace {

// The watchdog end to end: a run that goes unstable (a NaN put into a grain's velocity after
// step 400, by the run loop's test hook) stops at the next output time (step 447) with exit 1,
// a message naming the time, the problem and the checkpoint of the last good state (the output
// at step 298); resumed from that checkpoint without the fault, it ends exactly as a run that
// never failed.
TEST(Watchdog, AnUnstableRunStopsKeepingTheLastGoodStateWhichResumesToTheCleanRun) {
  TempDir tmp;
  ASSERT_EQ(full_run(tmp, "clean").code, 0);
  ::setenv("AEROFRAC_TEST_NAN_AT_STEP", "400", 1);
  const Outcome bad = full_run(tmp, "bad");
  ::unsetenv("AEROFRAC_TEST_NAN_AT_STEP");
  ASSERT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find("unstable at t = "), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("(step 447)"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("NaN"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("step 298) is kept in " + (tmp / "bad" / "checkpoint.bin").string()),
            std::string::npos)
      << bad.out;
  EXPECT_FALSE(fs::exists(tmp / "bad" / "summary.json"));
  const CheckpointHeader h = header_of(tmp / "bad");
  EXPECT_EQ(h.step, 298);
  EXPECT_FALSE(h.finished);
  const Outcome r =
      run({"run", "--resume", (tmp / "bad").string(), "--dump-fields", "--threads", "2"},
          tmp / "r.log");
  ASSERT_EQ(r.code, 0) << r.out;
  expect_same_run(tmp / "clean", tmp / "bad");
}

}  // namespace
}  // namespace af::test
