// Issue M, the rest of it: the run-folder rules in the commands besides `run`. `tradeoff` locks
// its run folders and removes only what a run writes; `movie` takes the folder's lock, refuses a
// movie target that is not a regular file and never writes through a stale temporary; a
// checkpoint or a sweep file that is not a regular file (a FIFO) is refused without blocking;
// a run whose movies fail does not exit 0.
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>

#include <cstdlib>

#include "cli_util.hpp"
#include "io/csv.hpp"

namespace af::test {
namespace {

// What used to hang (a FIFO) is given this long before the test fails instead.
constexpr double kTimeoutS = 30;

Outcome run_bounded(const std::vector<std::string>& args, const fs::path& log) {
  return wait_at_most(spawn(args, log), kTimeoutS);
}

// Exit `code` with `message` in the output.
void expect_says(const Outcome& o, int code, const std::string& message) {
  EXPECT_EQ(o.code, code) << "signal " << o.signal << ": " << o.out;
  EXPECT_NE(o.out.find(message), std::string::npos) << "want: " << message << "\ngot: " << o.out;
}

bool have_ffmpeg() {
  return std::system("command -v ffmpeg > /dev/null 2>&1") == 0;
}

bool is_a_fifo(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

// Holds DIR/.lock as a running aerofrac would (flock, this process's pid in it).
struct HeldLock {
  explicit HeldLock(const fs::path& dir) {
    fs::create_directories(dir);
    fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
    EXPECT_GE(fd, 0);
    EXPECT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const std::string pid = std::to_string(::getpid());
    EXPECT_EQ(::write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  }
  ~HeldLock() { ::close(fd); }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;
  int fd = -1;
};

// PATH set to `dir` (an ffmpeg there, or none) while alive.
struct PathOnly {
  explicit PathOnly(const fs::path& dir) {
    fs::create_directories(dir);
    ::setenv("PATH", dir.c_str(), 1);
  }
  ~PathOnly() { ::setenv("PATH", saved.c_str(), 1); }
  PathOnly(const PathOnly&) = delete;
  PathOnly& operator=(const PathOnly&) = delete;
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
};

// ---- tradeoff: the lock, and only the files a run writes removed ----

std::vector<std::string> tradeoff_args(const fs::path& out) {
  return {"tradeoff", "--out",  out.string(), "--size",    "0.003", "--end-time",
          "2e-5",     "--only", "n20",        "--threads", "1"};
}

// It used to remove_all each run folder before running it: a user's notes in it were lost.
TEST(TradeoffFolders, AUsersFileInARunFolderSurvivesAndIsNamed) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  fs::create_directories(out / "runs" / "n20" / "frames");
  write_file(out / "runs" / "n20" / "notes.txt", "mine\n");
  write_file(out / "runs" / "n20" / "frames" / "density_00000.png.orig", "mine too\n");
  const auto before = folder_snapshot(out);
  const Outcome o = run_bounded(tradeoff_args(out), tmp / "a.log");
  expect_says(o, 2, (out / "runs" / "n20").string() + ": holds ");
  EXPECT_NE(o.out.find("not a file a run writes"), std::string::npos) << o.out;
  EXPECT_EQ(read_file(out / "runs" / "n20" / "notes.txt"), "mine\n");
  // Refused before anything ran: no reference run either.
  EXPECT_FALSE(fs::exists(out / "runs" / "reference" / "summary.json"));
  for (const auto& [path, hash] : before) EXPECT_EQ(folder_snapshot(out)[path], hash) << path;

  // Moved away, the tradeoff runs; run again over its own run folders, it replaces their files.
  fs::remove(out / "runs" / "n20" / "notes.txt");
  fs::remove(out / "runs" / "n20" / "frames" / "density_00000.png.orig");
  const Outcome a = run_bounded(tradeoff_args(out), tmp / "b.log");
  ASSERT_EQ(a.code, 0) << a.out;
  const std::string hash = summary_value(out / "runs" / "n20", "state_hash");
  EXPECT_FALSE(hash.empty());
  write_file(out / "runs" / "reference" / "frames" / "stale.txt", "mine\n");
  const Outcome b = run_bounded(tradeoff_args(out), tmp / "c.log");
  expect_says(b, 2, "frames/stale.txt");
  EXPECT_EQ(read_file(out / "runs" / "reference" / "frames" / "stale.txt"), "mine\n");
  fs::remove(out / "runs" / "reference" / "frames" / "stale.txt");
  const Outcome c = run_bounded(tradeoff_args(out), tmp / "d.log");
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(summary_value(out / "runs" / "n20", "state_hash"), hash);
  EXPECT_FALSE(fs::exists(out / "runs" / "n20" / ".lock"));  // released at the end
}

// The tradeoff on a radial cell (issue P, item 6): --size is the disk's diameter, the tip its
// R_t, the profile over rings; the chaos floor (a 1e-9 d move of every grain) barely moves the
// tip, a gas grid twice as fine moves it more.
TEST(TradeoffFolders, ARadialCellHasItsTradeoff) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  const Outcome o = run_bounded(
      {"tradeoff", "--out", out.string(), "--size", "0.006", "--end-time", "1.5e-4", "--only",
       "perturbed", "dx_half", "--threads", "1", "--set", "cell.shape=\"radial\"", "--set",
       "cell.hole_radius=8e-4", "--set", "gas.injection_pressure=2e5"},
      tmp / "a.log");
  ASSERT_EQ(o.code, 0) << o.out;
  const std::string scene = read_file(out / "runs" / "reference" / "scene.toml");
  EXPECT_NE(scene.find("radius = 0.003"), std::string::npos) << scene;
  EXPECT_NE(read_file(out / "runs" / "reference" / "metrics.csv").find("tip_radius"),
            std::string::npos);
  // tradeoff.csv's tip error: the perturbed run's under dx_half's.
  const std::string csv = read_file(out / "tradeoff.csv");
  // Counted from the row's end: the description before it is quoted and holds commas.
  auto tip_error = [&](const std::string& name) {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> head = split_csv_line(line);
    const int from_end = static_cast<int>(head.size()) - csv_column(head, "err_tip_l2");
    while (std::getline(in, line)) {
      const std::vector<std::string> f = split_csv_line(line);
      if (!f.empty() && f[0] == name && static_cast<int>(f.size()) >= from_end)
        return std::stod(f[f.size() - static_cast<std::size_t>(from_end)]);
    }
    return std::nan("");
  };
  EXPECT_LT(tip_error("perturbed"), 0.05) << csv;
  EXPECT_GT(tip_error("dx_half"), tip_error("perturbed")) << csv;
}

// A tradeoff into a run folder another process writes is refused, naming its pid, and removes
// nothing from it.
TEST(TradeoffFolders, ARunFolderSomeoneHoldsIsRefusedNamingThePid) {
  TempDir tmp;
  const fs::path out = tmp / "out", dir = out / "runs" / "reference";
  HeldLock held(dir);
  write_file(dir / "metrics.csv", "the other run's rows\n");
  const Outcome o = run_bounded(tradeoff_args(out), tmp / "a.log");
  expect_says(o, 2, "in use by another aerofrac process (pid " + std::to_string(::getpid()));
  EXPECT_EQ(read_file(dir / "metrics.csv"), "the other run's rows\n");
}

// ---- movie: the lock, the targets, the stale temporaries ----

// `aerofrac movie` on a copy of a tiny rendered run, with a file outside it to protect.
class MovieFolder : public RenderedRunTest {
 protected:
  void SetUp() override {
    RenderedRunTest::SetUp();
    write_file(tmp / "outside", "keep");
  }
  Outcome movie() { return run_bounded({"movie", run_dir.string()}, tmp / "movie.log"); }
};

TEST_F(MovieFolder, AMovieIntoAFolderARunIsWritingIsRefusedNamingThePid) {
  const auto before = folder_snapshot(run_dir);
  HeldLock held(run_dir);
  const Outcome o = movie();
  expect_says(o, 2, "in use by another aerofrac process (pid " + std::to_string(::getpid()));
  auto after = folder_snapshot(run_dir);
  after.erase(".lock");
  EXPECT_EQ(after, before);
}

// The lock of a real run: `movie` while the run writes its frames.
TEST_F(MovieFolder, AMovieWhileARunWritesTheFolderIsRefused) {
  const fs::path dir = tmp / "running";
  const Proc p = spawn(cat(tiny("1e-4"), {"--threads", "1", "--out", dir.string()}), tmp / "r.log");
  ASSERT_TRUE(wait_rows(p, dir, 1)) << read_file(tmp / "r.log");
  {
    const Paused held(p);  // still running, whatever the machine's speed
    ASSERT_TRUE(held.stopped) << read_file(tmp / "r.log");
    const Outcome o = run_bounded({"movie", dir.string()}, tmp / "m.log");
    expect_says(o, 2, "(pid " + std::to_string(p.pid) + ", lock ");
  }
  EXPECT_EQ(wait_for(p).code, 0);
  EXPECT_FALSE(fs::exists(dir / "density.mp4"));
}

// ffmpeg's temporary used to be renamed over whatever the target was.
TEST_F(MovieFolder, ATargetThatIsNotARegularFileIsRefusedAndKept) {
  if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg";
  ASSERT_EQ(::mkfifo((run_dir / "density.mp4").c_str(), 0644), 0);
  Outcome o = movie();
  expect_says(o, 2, (run_dir / "density.mp4").string() + ": exists and is a FIFO");
  EXPECT_TRUE(is_a_fifo(run_dir / "density.mp4"));
  EXPECT_FALSE(fs::exists(run_dir / "pressure.mp4")) << "checked before any movie is encoded";
  fs::remove(run_dir / "density.mp4");

  fs::create_symlink(tmp / "outside", run_dir / "pressure.mp4");
  o = movie();
  expect_says(o, 2, (run_dir / "pressure.mp4").string() + ": exists and is a symbolic link");
  EXPECT_TRUE(fs::is_symlink(run_dir / "pressure.mp4"));
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
  fs::remove(run_dir / "pressure.mp4");

  fs::create_directories(run_dir / "density.mp4");
  o = movie();
  expect_says(o, 2, (run_dir / "density.mp4").string() + ": exists and is a folder");
  EXPECT_TRUE(fs::is_directory(run_dir / "density.mp4"));
}

// A stale temporary (a link, a FIFO) or progress file (a link) is removed, not written through:
// the file a link points to stays, and a FIFO no longer blocks ffmpeg for ever.
TEST_F(MovieFolder, AStaleTemporaryIsRemovedNotWrittenThrough) {
  if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg";
  fs::create_symlink(tmp / "outside", run_dir / "density.mp4.tmp");
  fs::create_symlink(tmp / "outside", run_dir / "density.mp4.progress");
  ASSERT_EQ(::mkfifo((run_dir / "pressure.mp4.tmp").c_str(), 0644), 0);
  const Outcome o = movie();
  EXPECT_EQ(o.code, 0) << "signal " << o.signal << ": " << o.out;
  EXPECT_TRUE(read_file(tmp / "outside") == "keep") << "written through a stale temporary";
  for (const char* name : {"density.mp4", "pressure.mp4"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(run_dir / name))) << name << ": " << o.out;
    EXPECT_FALSE(fs::exists(fs::symlink_status(run_dir / (std::string(name) + ".tmp")))) << name;
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(run_dir / "density.mp4.progress")));
}

// ---- a checkpoint that is not a regular file ----

// read_checkpoint opened checkpoint.bin blocking: a FIFO there hung `run --resume` (and a rerun
// into the folder) until someone wrote to it.
TEST(CheckpointNotAFile, AFifoOrALinkIsRefusedWithoutBlocking) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  const auto args = cat(tiny("2e-5"), {"--threads", "1", "--out", dir.string()});
  ASSERT_EQ(run(args, tmp / "a.log").code, 0);
  fs::rename(dir / "checkpoint.bin", tmp / "checkpoint.bin");
  ASSERT_EQ(::mkfifo((dir / "checkpoint.bin").c_str(), 0644), 0);
  const Outcome r = run_bounded({"run", "--resume", dir.string()}, tmp / "r.log");
  expect_says(r, 2, (dir / "checkpoint.bin").string() + ": is a FIFO, not a regular file");
  const Outcome again = run_bounded(args, tmp / "b.log");
  expect_says(again, 2, "is a FIFO, not a regular file");
  EXPECT_TRUE(is_a_fifo(dir / "checkpoint.bin"));

  // A link to a good checkpoint is no checkpoint of this folder either: a resume could not
  // replace it (outputs are never written through links).
  fs::remove(dir / "checkpoint.bin");
  fs::create_symlink(tmp / "checkpoint.bin", dir / "checkpoint.bin");
  const Outcome link =
      run_bounded({"run", "--resume", dir.string(), "--set", "run.end_time=3e-5"}, tmp / "c.log");
  expect_says(link, 2, (dir / "checkpoint.bin").string() + ": is a symbolic link");
  EXPECT_TRUE(fs::is_symlink(dir / "checkpoint.bin"));
}

// ---- temporaries left by a killed writer ----

// A writer killed in the middle of a write leaves NAME.tmp.<pid> (the soak test found a
// checkpoint.bin.tmp.<pid> left for good): the next holder of the folder's lock removes them,
// links unlinked, not followed.
TEST(StaleTemporaries, AResumeRemovesWhatAKilledWriterLeft) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  ASSERT_EQ(run(cat(tiny("2e-5"), {"--threads", "1", "--out", dir.string()}), tmp / "a.log").code,
            0);
  write_file(tmp / "outside", "keep");
  write_file(dir / "checkpoint.bin.tmp.999999", "half a checkpoint");
  write_file(dir / "metrics.csv.tmp.4", "t,step\n");
  write_file(dir / "frames" / "density_00001.png.tmp.999999", "half a frame");
  fs::create_symlink(tmp / "outside", dir / "summary.json.tmp.77");
  write_file(dir / "notes.tmp.5", "mine: not a run's name");
  const Outcome r =
      run({"run", "--resume", dir.string(), "--set", "run.end_time=3e-5"}, tmp / "r.log");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("removed 4 temporary files of an interrupted writer of " + dir.string()),
            std::string::npos)
      << r.out;
  for (const char* f : {"checkpoint.bin.tmp.999999", "metrics.csv.tmp.4",
                        "frames/density_00001.png.tmp.999999", "summary.json.tmp.77"})
    EXPECT_FALSE(fs::exists(fs::symlink_status(dir / f))) << f;
  EXPECT_EQ(read_file(tmp / "outside"), "keep");
  EXPECT_EQ(read_file(dir / "notes.tmp.5"), "mine: not a run's name");
}

// A run killed at its first write leaves only its lock and scene.toml.tmp.<pid>: the folder is
// still empty for a new run, not "a folder holding files but no run".
TEST(StaleTemporaries, AFolderWithOnlyAKilledRunsFirstTemporaryIsTaken) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  fs::create_directories(dir);
  write_file(dir / ".lock", "999999\n");
  write_file(dir / "scene.toml.tmp.999999", "# aerofrac resolved scene: every key");
  const Outcome o =
      run(cat(tiny("2e-5"), {"--threads", "1", "--out", dir.string()}), tmp / "a.log");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_FALSE(fs::exists(dir / "scene.toml.tmp.999999"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
}

// ---- the sweep file ----

TEST(SweepFile, ADirectoryAFifoOrAHugeFileIsRefusedNamingIt) {
  TempDir tmp;
  const fs::path dir = tmp / "sweep_dir.toml", fifo = tmp / "sweep.fifo", big = tmp / "big.toml";
  fs::create_directories(dir);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  write_file(big, std::string((1 << 20) + 1, '#'));  // valid TOML (a comment) over the cap
  const std::pair<fs::path, std::string> cases[] = {
      {dir, "the sweep file must be a regular TOML file, this is a directory"},
      {fifo, "the sweep file must be a regular TOML file, this is a FIFO"},
      {big, "the sweep file is larger than 1048576 bytes (1 MiB)"}};
  for (const auto& [file, what] : cases) {
    const fs::path out = tmp / "out";
    const Outcome o =
        run_bounded({"sweep", file.string(), "--out", out.string(), "--dry-run"}, tmp / "log");
    expect_says(o, 2, file.string() + ": " + what);
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_TRUE(is_a_fifo(fifo));
}

// ---- run: a movie that fails is not exit 0 ----

// The run is complete, its movies are not: exit 1, saying so and how to encode them later.
TEST(RunMovie, AFailedMovieIsExit1WithTheRunComplete) {
  TempDir tmp;
  const fs::path dir = tmp / "run";
  const auto args =
      cat(tiny("2e-5"), {"--set", "render.movie=true", "--threads", "1", "--out", dir.string()});
  {
    // No ffmpeg on PATH.
    PathOnly path(tmp / "no-bin");
    const Outcome o = run_bounded(args, tmp / "a.log");
    expect_says(o, 1, "ffmpeg was not found on PATH");
    EXPECT_NE(o.out.find("the run itself is complete"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("`aerofrac movie " + dir.string() + " --fps 20`"), std::string::npos)
        << o.out;
  }
  EXPECT_FALSE(summary_value(dir, "state_hash").empty());
  // A bad frame (a stray file in the series): the movie check refuses it, the run says so.
  write_file(dir / "frames" / "density_final.png", "");
  const Outcome b = run_bounded(args, tmp / "b.log");
  expect_says(b, 1, (dir / "frames" / "density_final.png").string() + ": not a frame name");
  EXPECT_NE(b.out.find("only its movies failed"), std::string::npos) << b.out;
  EXPECT_FALSE(fs::exists(dir / "density.mp4"));
  EXPECT_FALSE(summary_value(dir, "state_hash").empty());
  // Once the cause is gone, the movie command the message gives makes them.
  if (have_ffmpeg()) {
    fs::remove(dir / "frames" / "density_final.png");
    const Outcome m = run_bounded({"movie", dir.string(), "--fps", "20"}, tmp / "m.log");
    EXPECT_EQ(m.code, 0) << m.out;
    EXPECT_TRUE(fs::is_regular_file(dir / "density.mp4"));
  }
}

}  // namespace
}  // namespace af::test
