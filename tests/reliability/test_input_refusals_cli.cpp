// Input an adversarial user gave the command line (issue M): scene paths that are not scene
// files, --set values with control characters or of megabytes, tradeoff options out of range,
// movie frames that do not make a movie and signals while encoding, a montage onto a folder. Each
// is refused with a message naming what was wrong (exit 2 for bad input), within seconds, nothing
// is written, and none reaches std::terminate.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <csignal>
#include <cstdlib>

#include "cli_util.hpp"

namespace af::test {
namespace {

// What used to hang (a FIFO) or run a whole default scene is given this long before it fails.
constexpr double kTimeoutS = 30;
// What used to read /dev/zero without bound stops at this much address space.
constexpr std::uint64_t kMemoryCap = 4ull << 30;

// The tiny scene T of the issue, for the cases that would run something if not refused.
std::vector<std::string> tiny_sets() {
  return {"--set", "cell.width=0.004",   "--set",     "cell.length=0.004",
          "--set", "run.end_time=1e-3",  "--set",     "run.output_interval=1e-4",
          "--set", "render.movie=false", "--threads", "1"};
}

Outcome run_bounded(const std::vector<std::string>& args, const fs::path& log) {
  return wait_at_most(spawn(args, log, kMemoryCap), kTimeoutS);
}

// Exit 2, `message` in the output, `out` not created.
void expect_refused(const Outcome& o, const std::string& message, const fs::path& out) {
  EXPECT_EQ(o.code, 2) << "signal " << o.signal << ": " << o.out.substr(0, 2000);
  EXPECT_NE(o.out.find(message), std::string::npos)
      << "want: " << message << "\ngot: " << o.out.substr(0, 2000);
  EXPECT_FALSE(fs::exists(out)) << "a refused command wrote " << out;
}

struct BadPath {
  const char* name;
  const char* what;  // the message's description of the path
};

class SceneNotAFile : public ::testing::TestWithParam<BadPath> {
 protected:
  // The path of case `name`, made in tmp.
  fs::path make(const std::string& name) {
    if (name == "directory") {
      fs::create_directories(tmp / "scene_dir");
      return tmp / "scene_dir";
    }
    if (name == "fifo") {
      const fs::path p = tmp / "scene.fifo";
      EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
      return p;
    }
    if (name == "oversize") {
      // Valid TOML (comments) just over the cap: the size alone is refused.
      const fs::path p = tmp / "big.toml";
      write_file(p, std::string((1 << 20) + 1, '#'));
      return p;
    }
    if (name == "missing") return tmp / "missing.toml";
    return "/dev/zero";
  }
  TempDir tmp;
};

TEST_P(SceneNotAFile, RunRefusesItNamingThePath) {
  const fs::path scene = make(GetParam().name);
  const fs::path out = tmp / "out";
  const Outcome o =
      run_bounded(cat({"run", scene.string(), "--out", out.string()}, tiny_sets()), tmp / "log");
  expect_refused(o, scene.string() + ": " + GetParam().what, out);
}

TEST_P(SceneNotAFile, TradeoffRefusesItNamingThePath) {
  const fs::path scene = make(GetParam().name);
  const fs::path out = tmp / "out";
  const Outcome o = run_bounded(
      cat({"tradeoff", scene.string(), "--out", out.string(), "--only", "n20"}, tiny_sets()),
      tmp / "log");
  expect_refused(o, scene.string() + ": " + GetParam().what, out);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SceneNotAFile,
    ::testing::Values(
        BadPath{"directory", "the scene must be a regular TOML file, this is a directory"},
        BadPath{"dev_zero", "the scene must be a regular TOML file, this is a character device"},
        BadPath{"fifo", "the scene must be a regular TOML file, this is a FIFO"},
        BadPath{"oversize", "the scene file is larger than 1048576 bytes (1 MiB)"},
        BadPath{"missing", "cannot open the scene file: No such file or directory"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SetValues, ANewlineInAValueIsRefusedNamingTheKey) {
  TempDir tmp;
  const Outcome o = run_bounded(cat(cat({"run", "--out", (tmp / "out").string()}, tiny_sets()),
                                    {"--set", "run.end_time=1e-3\nfoo"}),
                                tmp / "log");
  expect_refused(o,
                 "--set run.end_time: key 'run.end_time': the value holds a control character "
                 "(byte 5 of the value: 1e-3\\x0afoo)",
                 tmp / "out");
}

TEST(SetValues, AControlCharacterInAKeyIsRefused) {
  TempDir tmp;
  const Outcome o = run_bounded(
      cat(cat({"run", "--out", (tmp / "out").string()}, tiny_sets()), {"--set", "run.end\ttime=1"}),
      tmp / "log");
  expect_refused(o, "--set run.end\\x09time: the key holds a control character (byte 8)",
                 tmp / "out");
}

TEST(SetValues, AHugeValueIsEchoedCutShort) {
  TempDir tmp;
  // 100 kB: one argument may hold at most 128 KiB on Linux.
  const std::string value(100000, '7');
  const Outcome o = run_bounded(
      {"run", "--out", (tmp / "out").string(), "--set", "gas.p0=x" + value}, tmp / "log");
  expect_refused(o, "is not a valid value", tmp / "out");
  EXPECT_LT(o.out.size(), 1000u) << o.out.substr(0, 2000);
  EXPECT_NE(o.out.find("x777777"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("..."), std::string::npos) << o.out;
}

TEST(SetValues, NumbersInMessagesAreShort) {
  TempDir tmp;
  const Outcome o =
      run_bounded({"run", "--out", (tmp / "out").string(), "--set", "cell.gap=1e308"}, tmp / "log");
  expect_refused(o, "--set cell.gap=1e308: key 'cell.gap': value 1e+308 out of range", tmp / "out");
  EXPECT_LT(o.out.size(), 300u) << o.out;
}

struct BadTradeoff {
  const char* name;
  std::vector<std::string> args;
  const char* message;
};

class TradeoffOptions : public ::testing::TestWithParam<BadTradeoff> {};

TEST_P(TradeoffOptions, AreRefusedNamingTheOption) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  const Outcome o = run_bounded(
      cat(cat({"tradeoff", "--out", out.string()}, tiny_sets()), GetParam().args), tmp / "log");
  expect_refused(o, GetParam().message, out);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TradeoffOptions,
    ::testing::Values(
        BadTradeoff{"negative_size",
                    {"--size", "-1"},
                    "--size: '-1' is not allowed: a positive finite number"},
        BadTradeoff{"nan_size", {"--size", "nan"}, "--size: 'nan' is not allowed"},
        BadTradeoff{"zero_end_time", {"--end-time", "0"}, "--end-time: '0' is not allowed"},
        BadTradeoff{"nan_end_time", {"--end-time", "nan"}, "--end-time: 'nan' is not allowed"},
        BadTradeoff{"inf_end_time", {"--end-time", "inf"}, "--end-time: 'inf' is not allowed"},
        BadTradeoff{"unknown_rung", {"--only", "n20", "n7"}, "--only: n7 not in {reference,"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(TradeoffOut, AnExistingFileIsRefused) {
  TempDir tmp;
  const fs::path file = tmp / "file";
  write_file(file, "keep me\n");
  const Outcome o = run_bounded(
      cat({"tradeoff", "--out", file.string(), "--only", "n20"}, tiny_sets()), tmp / "log");
  EXPECT_EQ(o.code, 2) << "signal " << o.signal << ": " << o.out;
  EXPECT_NE(o.out.find("--out " + file.string() + ": exists and is not a folder"),
            std::string::npos)
      << o.out;
  EXPECT_EQ(read_file(file), "keep me\n");
}

// A filesystem error no command checks for ends at the command boundary in main: a message and
// exit 1, not std::terminate (SIGABRT).
TEST(TradeoffOut, AFilesystemErrorIsAMessageNotAnAbort) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  fs::create_directories(out);
  write_file(out / "runs", "a file where the runs folder goes\n");
  const Outcome o = run_bounded(
      cat({"tradeoff", "--out", out.string(), "--only", "n20"}, tiny_sets()), tmp / "log");
  EXPECT_EQ(o.signal, 0) << o.out;
  EXPECT_EQ(o.code, 1) << o.out;
  EXPECT_NE(o.out.find("aerofrac: filesystem error"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find((out / "runs").string()), std::string::npos) << o.out;
}

// The plot is drawn by gnuplot in --out; the folder's name must reach it as a name, never through
// a shell (it was `cd '--out' && gnuplot`).
TEST(TradeoffOut, AQuoteInTheFolderNameIsNoCommand) {
  TempDir tmp;
  const fs::path out = tmp.path / ("a'; touch " + (tmp / "injected").string() + "; '");
  const Outcome o = run_bounded({"tradeoff", "--out", out.string(), "--size", "0.003", "--end-time",
                                 "2e-5", "--only", "n20", "--threads", "1"},
                                tmp / "log");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_FALSE(fs::exists(tmp / "injected")) << "the folder name ran as a command";
  EXPECT_TRUE(fs::exists(out / "tradeoff.csv")) << o.out;
  if (fs::exists("/usr/bin/gnuplot")) {
    EXPECT_TRUE(fs::exists(out / "tradeoff.png")) << o.out;
    EXPECT_TRUE(fs::exists(out / "tradeoff.pdf")) << o.out;
  }
}

// ---- movie: frames checked before ffmpeg, ffmpeg's result checked, signals while encoding ----

// The movie command on a copy of a tiny rendered run.
class MovieCli : public RenderedRunTest {
 protected:
  // `aerofrac movie RUN` refused with exit 2, `message`, and no movie or temporary movie.
  void expect_refused(const std::string& message) {
    const Outcome o = run_bounded({"movie", run_dir.string()}, tmp / "log");
    EXPECT_EQ(o.code, 2) << o.out;
    EXPECT_NE(o.out.find(message), std::string::npos) << "want: " << message << "\ngot: " << o.out;
    expect_no_movie();
  }
  void expect_no_movie() {
    for (const char* f : {"density.mp4", "pressure.mp4", "density.mp4.tmp", "pressure.mp4.tmp"})
      EXPECT_FALSE(fs::exists(run_dir / f)) << f;
  }
  fs::path frame(const std::string& name) { return run_dir / "frames" / name; }
};

TEST_F(MovieCli, AZeroByteFrameIsRefusedNamingIt) {
  write_file(frame("density_00002.png"), "");
  expect_refused(frame("density_00002.png").string() + ": not a readable PNG");
}

TEST_F(MovieCli, AGapInTheNumbersIsRefused) {
  fs::remove(frame("pressure_00001.png"));
  expect_refused(frame("pressure_00002.png").string() +
                 ": frame pressure_00001.png is missing before it");
}

TEST_F(MovieCli, AFrameOfAnotherSizeIsRefused) {
  fs::copy_file(fs::path(AF_SOURCE_DIR) / "gallery" / "default_pressure_2ms.png",
                frame("pressure_00003.png"), fs::copy_options::overwrite_existing);
  expect_refused(frame("pressure_00003.png").string() + ": ");
  expect_refused("px (a movie's frames share one size)");
}

TEST_F(MovieCli, AStrayFileInTheSeriesIsRefused) {
  write_file(frame("density_final.png"), "");
  expect_refused(frame("density_final.png").string() + ": not a frame name (density_NNNNN.png)");
}

TEST_F(MovieCli, AFifoAsAFrameIsRefusedNotWaitedFor) {
  fs::remove(frame("density_00001.png"));
  ASSERT_EQ(::mkfifo(frame("density_00001.png").c_str(), 0600), 0);
  expect_refused(frame("density_00001.png").string() + ": not a regular file");
}

TEST_F(MovieCli, AFrameRateOrTimeThatIsNotFiniteIsRefused) {
  for (const char* fps : {"inf", "nan"}) {
    const Outcome o = run_bounded({"movie", run_dir.string(), "--fps", fps}, tmp / "log");
    EXPECT_EQ(o.code, 2) << o.out;
    EXPECT_NE(o.out.find("--fps"), std::string::npos) << o.out;
    expect_no_movie();
  }
  const Outcome o = run_bounded(
      {"montage", run_dir.string(), "--times", "inf", "--out", (tmp / "m.png").string()},
      tmp / "log");
  EXPECT_EQ(o.code, 2) << o.out;
  EXPECT_NE(o.out.find("--times: \"inf\" is not a time"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(tmp / "m.png"));
}

TEST_F(MovieCli, EncodesEveryFrameAndSaysHowMany) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  // The run's render.movie_fps (its default, 20), not a fixed rate of the command.
  const Outcome o = run_bounded({"movie", run_dir.string()}, tmp / "log");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("density.mp4 (4 frames at 20 fps)"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("pressure.mp4 (4 frames at 20 fps)"), std::string::npos) << o.out;
  EXPECT_GT(fs::file_size(run_dir / "density.mp4"), 500u);
}

// A stand-in ffmpeg on PATH that starts a movie, says so and takes its time: a signal can land
// while it encodes. Restores PATH on the way out.
struct SlowFfmpeg {
  explicit SlowFfmpeg(const fs::path& dir) : started(dir / "ffmpeg-started") {
    fs::create_directories(dir / "bin");
    write_file(dir / "bin" / "ffmpeg",
               "#!/bin/sh\nfor a; do last=$a; done\necho partial > \"$last\"\ntouch '" +
                   started.string() + "'\nexec sleep 60\n");
    fs::permissions(dir / "bin" / "ffmpeg", fs::perms::owner_all);
    ::setenv("PATH", ((dir / "bin").string() + ":" + saved).c_str(), 1);
  }
  ~SlowFfmpeg() { ::setenv("PATH", saved.c_str(), 1); }
  bool wait_started(const Proc& p) const {
    for (int i = 0; i < 3000 && !fs::exists(started); ++i) {
      int status;
      if (::waitpid(p.pid, &status, WNOHANG) == p.pid) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return fs::exists(started);
  }
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  fs::path started;
};

TEST_F(MovieCli, ASignalWhileEncodingStopsItWithoutAMovie) {
  for (const int sig : {SIGTERM, SIGINT}) {
    SlowFfmpeg ffmpeg(tmp / ("fake" + std::to_string(sig)));
    const Proc p = spawn({"movie", run_dir.string()}, tmp / "log", kMemoryCap);
    ASSERT_TRUE(ffmpeg.wait_started(p)) << read_file(tmp / "log");
    ::kill(p.pid, sig);
    const Outcome o = wait_at_most(p, 10);
    EXPECT_EQ(o.code, 128 + sig) << "signal " << o.signal << ": " << o.out;
    EXPECT_NE(
        o.out.find("while encoding " + (run_dir / "density.mp4").string() + "; it was not written"),
        std::string::npos)
        << o.out;
    expect_no_movie();
  }
}

TEST_F(MovieCli, ASignalWhileRunEncodesExitsWithTheSignalsCode) {
  SlowFfmpeg ffmpeg(tmp / "fake");
  const fs::path out = tmp / "run2";
  const Proc p = spawn(cat(tiny("2e-5"), {"--set", "render.movie=true", "--out", out.string()}),
                       tmp / "log", kMemoryCap);
  ASSERT_TRUE(ffmpeg.wait_started(p)) << read_file(tmp / "log");
  ::kill(p.pid, SIGINT);
  const Outcome o = wait_at_most(p, 10);
  EXPECT_EQ(o.code, 130) << "signal " << o.signal << ": " << o.out;
  for (const char* f : {"density.mp4", "density.mp4.tmp"}) EXPECT_FALSE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::exists(out / "summary.json")) << "the run itself was complete";
}

// ---- montage: a failed write says what failed ----

TEST_F(MovieCli, MontageOntoAFolderSaysWhy) {
  fs::create_directories(tmp / "folder.png");
  const Outcome o = run_bounded(
      {"montage", run_dir.string(), "--times", "1e-5", "--out", (tmp / "folder.png").string()},
      tmp / "log");
  EXPECT_NE(o.code, 0) << o.out;
  EXPECT_EQ(o.out.find("Success"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find((tmp / "folder.png").string() + " exists and is not a regular file"),
            std::string::npos)
      << o.out;
  EXPECT_TRUE(fs::is_directory(tmp / "folder.png"));
}

}  // namespace
}  // namespace af::test
