// Issue M: the rules of a run folder. One writer at a time (RUN/.lock); only a new, empty or
// same-scene folder is written; outputs are regular files created without following links;
// nothing is removed that a run did not write; --dump-fields survives a resume; metrics rows
// are appended; a scene with too many outputs is refused before anything is written.
#include <gtest/gtest.h>

#include <sys/file.h>
#include <sys/stat.h>
#include <algorithm>

#include "cli_util.hpp"
#include "io/atomic_file.hpp"
#include "io/run_folder.hpp"

namespace af::test {
namespace {

const std::string kEnd = "4e-5";  // 596 steps, 5 outputs of the tiny scene

Outcome tiny_run(const fs::path& dir, const fs::path& log, std::vector<std::string> more = {}) {
  return run(cat(tiny(kEnd, std::move(more)), {"--threads", "1", "--out", dir.string()}), log);
}

// ---- 1: the lock ----

// The test process holds RUN/.lock as a running aerofrac would: a run into RUN is refused with
// exit 2 naming the holder's pid, and writes nothing.
TEST(RunFolderLock, ARunIntoAFolderSomeoneHoldsIsRefusedNamingThePid) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  fs::create_directories(dir);
  const int fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(::write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  const auto before = folder_snapshot(dir);
  const Outcome o = tiny_run(dir, tmp / "a.log");
  EXPECT_EQ(o.code, 2) << o.out;
  EXPECT_NE(o.out.find("in use by another aerofrac process (pid " + pid + ", lock "),
            std::string::npos)
      << o.out;
  EXPECT_EQ(folder_snapshot(dir), before);
  ::close(fd);  // the holder ends: the lock is free; its stale file (a dead holder's) is no bar
  const Outcome after = tiny_run(dir, tmp / "b.log");
  EXPECT_EQ(after.code, 0) << after.out;
  EXPECT_FALSE(fs::exists(dir / ".lock"));  // the last holder removes it
}

// The issue's case: two runs into one folder at once. The second is refused while the first
// runs, naming the first one's pid; the folder is the first run's alone.
TEST(RunFolderLock, TwoRunsIntoOneFolderAtOnceOneIsRefused) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  const auto args = cat(tiny("1e-4"), {"--threads", "1", "--out", dir.string()});
  const Proc first = spawn(args, tmp / "first.log");
  ASSERT_TRUE(wait_rows(first, dir, 1)) << read_file(tmp / "first.log");
  {
    const Paused held(first);  // still running, whatever the machine's speed
    ASSERT_TRUE(held.stopped) << read_file(tmp / "first.log");
    const Outcome same = run(args, tmp / "same.log");
    EXPECT_EQ(same.code, 2) << same.out;
    EXPECT_NE(same.out.find("(pid " + std::to_string(first.pid) + ", lock "), std::string::npos)
        << same.out;
    const Outcome other =
        run(cat(args, {"--set", "gas.injection_pressure=1e5"}), tmp / "other.log");
    EXPECT_EQ(other.code, 2) << other.out;
  }
  const Outcome a = wait_for(first);
  EXPECT_EQ(a.code, 0) << a.out;
  EXPECT_NE(read_file(dir / "scene.toml").find("injection_pressure = 200000"), std::string::npos);
  EXPECT_EQ(metrics_rows(dir).size(), 12u);  // header + 11 outputs, one run's
}

// Started at the same moment with different scenes: exactly one writes the folder.
TEST(RunFolderLock, TwoScenesStartedTogetherLeaveOneConsistentFolder) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  const auto args = cat(tiny(kEnd), {"--threads", "1", "--out", dir.string()});
  const Proc a = spawn(args, tmp / "a.log");
  const Proc b = spawn(cat(args, {"--set", "gas.injection_pressure=1e5"}), tmp / "b.log");
  const Outcome oa = wait_for(a), ob = wait_for(b);
  EXPECT_EQ((oa.code == 0) + (ob.code == 0), 1) << oa.out << "\n---\n" << ob.out;
  EXPECT_EQ(oa.code + ob.code, 2) << oa.out << "\n---\n" << ob.out;
  const bool a_won = oa.code == 0;
  const std::string p = a_won ? "injection_pressure = 200000" : "injection_pressure = 100000";
  EXPECT_NE(read_file(dir / "scene.toml").find(p), std::string::npos);
  // Its summary: a rerun of the winner alone gives the same state.
  const fs::path ref = tmp / "ref";
  const auto ref_args = cat(tiny(kEnd), {"--threads", "1", "--out", ref.string()});
  ASSERT_EQ(run(a_won ? ref_args : cat(ref_args, {"--set", "gas.injection_pressure=1e5"}),
                tmp / "ref.log")
                .code,
            0);
  EXPECT_EQ(summary_value(dir, "state_hash"), summary_value(ref, "state_hash"));
  EXPECT_EQ(metrics_rows(dir), metrics_rows(ref));
}

// ---- 4: only new, empty or same-scene folders ----

TEST(RunFolderRules, AFolderHoldingNoRunIsRefusedAndLeftAsItWas) {
  TempDir tmp;
  const fs::path user = tmp / "mine";
  fs::create_directories(user / "sub");
  write_file(user / "metrics.csv", "my own numbers\n");
  write_file(user / "summary.json", "{}\n");
  const auto before = folder_snapshot(user);
  // The folder itself, and the same folder spelt with "." and "..".
  for (const fs::path& out : {user, user / ".", user / "sub" / ".."}) {
    const Outcome o = tiny_run(out, tmp / "a.log");
    EXPECT_EQ(o.code, 2) << out << ": " << o.out;
    EXPECT_NE(o.out.find("holds files but no aerofrac run (no scene.toml)"), std::string::npos)
        << o.out;
    EXPECT_EQ(folder_snapshot(user), before) << out;
  }
  // An empty folder, and one with only a dead run's lock file, are taken.
  fs::create_directories(tmp / "empty");
  EXPECT_EQ(tiny_run(tmp / "empty", tmp / "e.log").code, 0);
  fs::create_directories(tmp / "stale");
  write_file(tmp / "stale" / ".lock", "999999\n");
  EXPECT_EQ(tiny_run(tmp / "stale", tmp / "s.log").code, 0);
  EXPECT_TRUE(fs::exists(tmp / "stale" / "summary.json"));
}

// A rerun into the folder of a finished run of the same scene takes it over: the old run's
// summary.json (what `sweep` reads as "finished") goes before the first write, so that a rerun
// killed half-way does not pass for finished.
TEST(RunFolderRules, ARerunKilledHalfWayDoesNotLookFinished) {
  TempDir tmp;
  const auto args = tiny("3e-4", {"--out", (tmp / "run").string(), "--threads", "1"});
  ASSERT_EQ(run(args, tmp / "a.log").code, 0);
  ASSERT_TRUE(fs::exists(tmp / "run" / "summary.json"));
  const Proc p = spawn(args, tmp / "b.log");
  // Its first rows are the rerun's: the claim is behind it.
  for (int i = 0; i < 6000 && fs::exists(tmp / "run" / "summary.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(p.pid, SIGKILL);
  wait_for(p);
  EXPECT_FALSE(fs::exists(tmp / "run" / "summary.json"));
}

// ---- 2: outputs are regular files, created without following links ----

TEST(SafeWrites, ATargetThatIsNotARegularFileIsRefusedAndKept) {
  TempDir tmp;
  const fs::path fifo = tmp / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_THROW(write_file_atomic(fifo, "x"), IoError);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  write_file(tmp / "outside", "keep");
  fs::create_symlink(tmp / "outside", tmp / "link");
  try {
    write_file_atomic(tmp / "link", "new");
    ADD_FAILURE() << "a symlink target was replaced";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is a symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_symlink(tmp / "link"));
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
  EXPECT_THROW(append_file(tmp / "link", "more"), IoError);
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
}

// A stale temporary that is a link (the old fixed name, or this process's own) is not followed:
// the file it points to stays, the target becomes a regular file.
TEST(SafeWrites, AStaleTemporaryLinkIsNotFollowed) {
  TempDir tmp;
  write_file(tmp / "outside", "keep");
  const fs::path target = tmp / "out.txt";
  fs::create_symlink(tmp / "outside", target.string() + ".tmp");
  fs::create_symlink(tmp / "outside", temp_path(target));
  write_file_atomic(target, "new");
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
  EXPECT_FALSE(fs::is_symlink(target));
  EXPECT_EQ(read_file(target), "new");
}

// The issue's case through the binary: a rerun of a run folder with a planted metrics.csv.tmp
// link writes nothing outside the folder.
TEST(SafeWrites, ARunNeverWritesThroughAPlantedLink) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  ASSERT_EQ(tiny_run(dir, tmp / "a.log").code, 0);
  write_file(tmp / "outside", "keep");
  for (const char* name : {"metrics.csv.tmp", "summary.json.tmp", "frames/density_00001.png.tmp"})
    fs::create_symlink(tmp / "outside", dir / name);
  const Outcome o = tiny_run(dir, tmp / "b.log");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / "metrics.csv")));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / "frames" / "density_00001.png")));
}

// `montage --out` onto something that is not a regular file (a device in the issue, a FIFO
// here) fails and leaves it.
TEST(SafeWrites, MontageDoesNotReplaceAFifo) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  ASSERT_EQ(tiny_run(dir, tmp / "a.log").code, 0);
  const fs::path fifo = tmp / "fifo.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const Outcome o =
      run({"montage", dir.string(), "--times", "2e-5", "--out", fifo.string()}, tmp / "m.log");
  EXPECT_NE(o.code, 0) << o.out;
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << o.out;
}

// ---- 3: nothing removed that a run did not write ----

TEST(RunFiles, RemoveRunFilesLeavesEverythingElse) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  ASSERT_EQ(tiny_run(dir, tmp / "a.log", {"--dump-fields"}).code, 0);
  write_file(dir / "notes.txt", "mine");
  write_file(dir / "frames" / "density_00001.png.bak", "mine");
  write_file(tmp / "outside", "keep");
  fs::remove(dir / "summary.json");
  fs::create_symlink(tmp / "outside", dir / "summary.json");  // a run's name, not a run's file
  auto left = remove_run_files(dir);
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"frames/density_00001.png.bak", "notes.txt",
                                            "summary.json"}));
  EXPECT_EQ(read_file(dir / "notes.txt"), "mine");
  EXPECT_EQ(read_file(dir / "frames" / "density_00001.png.bak"), "mine");
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
  EXPECT_FALSE(fs::exists(dir / "metrics.csv"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(dir / "frames" / "density_00000.png"));
  EXPECT_FALSE(fs::exists(dir / "fields"));  // emptied, so removed
  EXPECT_TRUE(is_run_file("fields/solid_fraction_00012.npy.tmp.123"));
  EXPECT_FALSE(is_run_file("frames/density_1.png.orig"));
  EXPECT_FALSE(is_run_file("../metrics.csv"));
}

// The run folder's files come from one list (io/run_files.hpp): every file a run with every
// output on writes is in it, and a new output is one entry: a toy writer's files are foreign to
// the run's set and cleared with the set that has its entry, its subfolder with them.
TEST(RunFiles, EveryFileARunWritesIsInTheListAndANewOutputIsOneEntry) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  ASSERT_EQ(tiny_run(dir, tmp / "a.log", {"--dump-fields", "--set", "run.dump_grains=true"}).code,
            0);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      const std::string rel = fs::relative(e.path(), dir).generic_string();
      EXPECT_TRUE(run_files().contains(rel)) << rel << " is written by the run but not listed";
      ++files;
    }
  EXPECT_GT(files, 10);
  for (const char* sub : {"frames", "fields", "grains"})
    EXPECT_NE(std::find(run_files().folders().begin(), run_files().folders().end(), sub),
              run_files().folders().end())
        << sub;
  write_file(dir / "toy.txt", "toy");
  fs::create_directories(dir / "toy");
  write_file(dir / "toy" / "toy_00003.dat", "toy");
  write_file(dir / "toy" / "toy_00004.dat.tmp.77", "toy");
  auto left = foreign_files(dir);
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"toy", "toy.txt"}));
  const RunFileSet with_toy =
      run_files()
          .with({"toy", R"(toy\.txt)", "a toy writer's table", "every output"})
          .with({"toy", R"(toy/toy_[0-9]+\.dat)", "its numbered files", "every output"});
  EXPECT_TRUE(with_toy.is_temporary("toy/toy_00004.dat.tmp.77"));
  EXPECT_EQ(remove_stale_temporaries(dir, with_toy),
            (std::vector<std::string>{"toy/toy_00004.dat.tmp.77"}));
  EXPECT_TRUE(foreign_files(dir, with_toy).empty());
  EXPECT_TRUE(remove_run_files(dir, with_toy).empty());
  EXPECT_FALSE(fs::exists(dir / "toy"));
  EXPECT_FALSE(fs::exists(dir / "toy.txt"));
  EXPECT_FALSE(fs::exists(dir / "metrics.csv"));
}

// ---- 8: --dump-fields is kept on resume ----

TEST(DumpFields, AResumeWithoutTheFlagKeepsWritingFields) {
  TempDir tmp;
  const fs::path full = tmp / "full", part = tmp / "part";
  ASSERT_EQ(tiny_run(full, tmp / "f.log", {"--dump-fields"}).code, 0);
  ASSERT_EQ(run(cat(tiny("2e-5"), {"--dump-fields", "--threads", "1", "--out", part.string()}),
                tmp / "p.log")
                .code,
            0);
  const Outcome r =
      run({"run", "--resume", part.string(), "--set", "run.end_time=" + kEnd}, tmp / "r.log");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(part / "fields" / "pressure_00004.npy"));
  expect_same_run(full, part);
}

// ---- 16: metrics rows appended; a bound on the outputs ----

// metrics.csv is one file appended to during the run (the same inode from the first row to the
// last), not rewritten whole at every output.
TEST(Metrics, RowsAreAppendedNotTheTableRewritten) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  const Proc p = spawn(cat(tiny("1e-4"), {"--threads", "1", "--out", dir.string()}), tmp / "a.log");
  ASSERT_TRUE(wait_rows(p, dir, 1)) << read_file(tmp / "a.log");
  struct stat first {};
  ASSERT_EQ(::stat((dir / "metrics.csv").c_str(), &first), 0);
  ASSERT_TRUE(wait_rows(p, dir, 5)) << read_file(tmp / "a.log");
  struct stat later {};
  ASSERT_EQ(::stat((dir / "metrics.csv").c_str(), &later), 0);
  EXPECT_EQ(first.st_ino, later.st_ino);
  EXPECT_EQ(wait_for(p).code, 0);
}

// A killed run (SIGKILL: no checkpoint at the end, maybe a torn row) resumes to the clean run:
// the resume rewrites metrics.csv from the checkpoint's rows.
TEST(Metrics, AKilledRunResumesToTheCleanRunsRows) {
  TempDir tmp;
  const fs::path clean = tmp / "clean", dir = tmp / "run";
  const std::vector<std::string> more = {"--set", "run.checkpoint_interval=1e-5"};
  ASSERT_EQ(
      run(cat(tiny("1e-4", more), {"--threads", "1", "--out", clean.string()}), tmp / "c.log").code,
      0);
  const Proc p =
      spawn(cat(tiny("1e-4", more), {"--threads", "1", "--out", dir.string()}), tmp / "a.log");
  ASSERT_TRUE(wait_rows(p, dir, 4)) << read_file(tmp / "a.log");
  ::kill(p.pid, SIGKILL);
  (void)wait_for(p);
  const Outcome r = run({"run", "--resume", dir.string()}, tmp / "r.log");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(metrics_rows(dir), metrics_rows(clean));
  EXPECT_EQ(summary_value(dir, "state_hash"), summary_value(clean, "state_hash"));
}

// A scene with more outputs than the limit is refused before anything is written (it once
// started on ten million outputs). Bounded: a run still going after 30 s has not been refused.
TEST(Metrics, TooManyOutputsAreRefusedUpFront) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  const Proc p = spawn({"run", "--set", "cell.width=0.003", "--set", "cell.length=0.003", "--set",
                        "render.movie=false", "--set", "run.end_time=1e-2", "--set",
                        "run.output_interval=1e-9", "--out", dir.string()},
                       tmp / "a.log");
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  while (::waitpid(p.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(30)) {
      ::kill(p.pid, SIGKILL);
      ::waitpid(p.pid, &status, 0);
      FAIL() << "still running after 30 s: " << read_file(tmp / "a.log");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string out = read_file(tmp / "a.log");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << out;
  EXPECT_NE(out.find("run.output_interval = 1e-09 s makes 10000001 outputs"), std::string::npos)
      << out;
  EXPECT_NE(out.find("the limit of 100000"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace af::test

namespace af::test {
namespace {

// The movies: ffmpeg writes NAME.mp4.tmp following links; the run removes a stale one first, so
// a planted link is not written through.
TEST(SafeWrites, MoviesAreNotWrittenThroughAPlantedTemporary) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  TempDir tmp;
  const fs::path dir = tmp / "run";
  const auto args =
      cat(tiny(kEnd), {"--set", "render.movie=true", "--threads", "1", "--out", dir.string()});
  ASSERT_EQ(run(args, tmp / "a.log").code, 0);
  write_file(tmp / "outside", "keep");
  fs::remove(dir / "density.mp4");
  fs::create_symlink(tmp / "outside", dir / "density.mp4.tmp");
  const Outcome o = run(args, tmp / "b.log");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / "density.mp4"))) << o.out;
}

}  // namespace
}  // namespace af::test

namespace af::test {
namespace {

// In one process the lock is shared (a sweep child clears the folder, then run_scene takes it
// again); another process is refused while it is held; the last release removes the file.
TEST(RunFolderLock, SharedWithinAProcessExclusiveAgainstOthers) {
  TempDir tmp;
  auto other_process_gets_it = [&] {
    const pid_t pid = ::fork();
    if (pid == 0) {
      try {
        RunFolderLock l(tmp.path);
        ::_exit(0);
      } catch (const RunFolderError& e) {
        const bool named =
            std::string(e.what()).find("(pid " + std::to_string(::getppid())) != std::string::npos;
        ::_exit(named ? 3 : 4);
      } catch (...) {
        ::_exit(5);
      }
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  {
    RunFolderLock a(tmp.path);
    {
      RunFolderLock b(tmp.path);
      EXPECT_EQ(other_process_gets_it(), 3);  // refused, naming this process
    }
    EXPECT_TRUE(fs::exists(tmp / ".lock"));  // a is still held
    EXPECT_EQ(other_process_gets_it(), 3);
  }
  EXPECT_FALSE(fs::exists(tmp / ".lock"));
  EXPECT_EQ(other_process_gets_it(), 0);
}

}  // namespace
}  // namespace af::test
