// The tradeoff's comparisons on hand-made fields and series with known norms, the one .npy
// reader, the summary.json reader and the gnuplot launcher.
#include "analysis/field_compare.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "analysis/gnuplot.hpp"
#include "analysis/run_summary.hpp"
#include "analysis_test_util.hpp"
#include "core/json_text.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/npy.hpp"

namespace af::analysis {
namespace {

namespace fs = std::filesystem;

NpyArray grid(int ny, int nx, std::vector<double> v) {
  NpyArray g;
  g.ny = ny;
  g.nx = nx;
  g.values = std::move(v);
  return g;
}

TEST(ErrorNorms, KnownL1L2AndMaxOfHandMadeArrays) {
  // a - ref = (1, -2, 2, 0): L1 5, L2 3, max 2; ref: L1 10, L2 sqrt(30).
  const std::vector<double> ref = {1, 2, 3, 4}, a = {2, 0, 5, 4};
  const ErrorNorms n = difference_norms(a, ref);
  EXPECT_EQ(n.l1, 5.0);
  EXPECT_EQ(n.l2_squared, 9.0);
  EXPECT_EQ(n.l2(), 3.0);
  EXPECT_EQ(n.max, 2.0);
  EXPECT_EQ(n.count, 4u);
  EXPECT_DOUBLE_EQ(n.rel_l1(), 0.5);
  EXPECT_DOUBLE_EQ(n.rel_l2(), 3.0 / std::sqrt(30.0));
  EXPECT_DOUBLE_EQ(relative_l2(a, ref), 3.0 / std::sqrt(30.0));
  // A zero reference: NaN for the field norms; 0 or infinity for a series.
  const std::vector<double> zero = {0, 0};
  EXPECT_TRUE(std::isnan(difference_norms({1, 0}, zero).rel_l2()));
  EXPECT_TRUE(std::isnan(difference_norms({1, 0}, zero).rel_l1()));
  EXPECT_EQ(relative_l2({1, 0}, zero), std::numeric_limits<double>::infinity());
  EXPECT_EQ(relative_l2(zero, zero), 0.0);
}

TEST(SampleBilinear, CellCentresExactLinearBetweenHeldAtEdges) {
  // f(i, j) = i + 10 j on a 3 x 2 grid (nx = 3, ny = 2).
  const NpyArray g = grid(2, 3, {0, 1, 2, 10, 11, 12});
  EXPECT_EQ(sample_bilinear(g, 0.5 / 3, 0.25), 0.0);
  EXPECT_EQ(sample_bilinear(g, 2.5 / 3, 0.75), 12.0);
  EXPECT_DOUBLE_EQ(sample_bilinear(g, 0.5, 0.5), 6.0);  // between all four centres
  EXPECT_EQ(sample_bilinear(g, 0.0, 0.0), 0.0);         // held at the corner cell
  EXPECT_EQ(sample_bilinear(g, 1.0, 1.0), 12.0);
}

RunFields run_with(std::vector<double> t, std::vector<double> tip, std::vector<NpyArray> p,
                   std::vector<NpyArray> rho, std::vector<double> balance = {}) {
  RunFields f;
  f.metrics.t = std::move(t);
  f.metrics.tip_y = std::move(tip);
  f.metrics.mass_balance = std::move(balance);
  f.pressure = std::move(p);
  f.solid_fraction = std::move(rho);
  return f;
}

TEST(CompareRuns, ErrorsOfSyntheticRunsAgainstAReference) {
  // Reference pressure on 1 x 2 cells, outlet row (the last) at P0 = 1: P - P0 = (2, 0).
  const RunFields ref = run_with({0, 1}, {1, 2}, {grid(2, 1, {3, 1})}, {grid(2, 1, {0.5, 0.5})});
  // Same grid: P - P0 = (3, 0) -> relative L2 1/2; solid fraction (0.25, 0.5) -> relative L1 1/4;
  // Y_t (1, 3) against (1, 2) -> relative L2 1/sqrt(5).
  const RunFields a =
      run_with({0, 1}, {1, 3}, {grid(2, 1, {4, 1})}, {grid(2, 1, {0.25, 0.5})}, {0.01, -0.03});
  const RunErrors e = compare_runs(a, ref);
  EXPECT_DOUBLE_EQ(e.tip, 1.0 / std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(e.pressure, 0.5);
  EXPECT_DOUBLE_EQ(e.solid_fraction, 0.25);
  EXPECT_EQ(e.balance, 0.03);
  // The reference against itself: zero errors; the width-averaged profile is P - P0 per row.
  const RunErrors self = compare_runs(ref, ref);
  EXPECT_EQ(self.tip, 0.0);
  EXPECT_EQ(self.pressure, 0.0);
  EXPECT_EQ(self.solid_fraction, 0.0);
  EXPECT_EQ(profile_on(ref, ref), (std::vector<double>{2, 0}));
  EXPECT_EQ(profile_on(a, ref), (std::vector<double>{3, 0}));
  // Another run's times: Y_t interpolated onto the reference's.
  const RunFields b = run_with({0, 2}, {0, 4}, {NpyArray{}}, {NpyArray{}});
  EXPECT_EQ(tip_on(b, ref), (std::vector<double>{0, 2}));
  // Before its first output a run's Y_t is held at its first value.
  const RunFields c = run_with({0.5, 1.5}, {1, 3}, {}, {});
  EXPECT_EQ(tip_on(c, ref), (std::vector<double>{1, 2}));
  // No fields at an output: no field errors (NaN), the tip error still there: (0, 2) against
  // (1, 2).
  const RunErrors nb = compare_runs(b, ref);
  EXPECT_TRUE(std::isnan(nb.pressure));
  EXPECT_TRUE(std::isnan(nb.solid_fraction));
  EXPECT_DOUBLE_EQ(nb.tip, 1.0 / std::sqrt(5.0));
}

// A radial run (the tradeoff's radial case): the tip is R_t, the profile the averages over rings
// a cell wide from the hole to the rim, P(r) - P0 of a field that depends on r alone.
TEST(CompareRuns, ARadialRunsTipIsRtAndItsProfileIsOverRings) {
  const int n = 60;
  const double R = 0.006, hole = 0.001, h = 2 * R / n, p0 = 1e5;
  auto field = [&](double scale) {
    NpyArray g = grid(n, n, std::vector<double>(static_cast<std::size_t>(n) * n, p0));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double r = std::hypot((i + 0.5) * h - R, (j + 0.5) * h - R);
        if (r > hole && r < R) g.values[static_cast<std::size_t>(j) * n + i] += scale * (R - r);
      }
    return g;
  };
  RunFields ref = run_with({0, 1}, {}, {field(1e7)}, {grid(n, n, std::vector<double>(n * n, 0.4))});
  ref.metrics.radial = true, ref.metrics.outer_radius = R, ref.metrics.hole_radius = hole;
  ref.metrics.tip_radius = {0.001, 0.002};
  RunFields a = ref;
  a.metrics.tip_radius = {0.001, 0.003};
  EXPECT_DOUBLE_EQ(compare_runs(a, ref).tip, std::hypot(0.0, 0.001) / std::hypot(0.001, 0.002));
  EXPECT_EQ(tip_on(a, ref), a.metrics.tip_radius);
  // The rings' means of 1e7 (R - r): within a cell's spread of the value at their mid radius,
  // falling outward; (R - hole) / h rings.
  const std::vector<double> prof = profile_on(ref, ref);
  ASSERT_EQ(prof.size(), static_cast<std::size_t>((R - hole) / h));
  for (std::size_t k = 0; k < prof.size(); ++k) {
    const double r_mid = hole + (k + 0.5) * h;
    EXPECT_NEAR(prof[k], 1e7 * (R - r_mid), 1e7 * h) << "ring " << k;
    if (k > 0) {
      EXPECT_LT(prof[k], prof[k - 1]);
    }
  }
  // Twice the field: twice the profile.
  a.pressure = {field(2e7)};
  const std::vector<double> twice = profile_on(a, ref);
  for (std::size_t k = 0; k < prof.size(); ++k) EXPECT_NEAR(twice[k], 2 * prof[k], 1e-6 * prof[0]);
}

TEST(Npy, ReadsWhatNpyBytesWritesAndRefusesOtherFiles) {
  const std::vector<double> v = {1.5, -2, 3, 4, 5, 6e-300};
  const NpyArray g = parse_npy(npy_bytes(v.data(), 2, 3), "a.npy");
  EXPECT_EQ(g.ny, 2);
  EXPECT_EQ(g.nx, 3);
  EXPECT_EQ(g.values, v);
  EXPECT_EQ(g(2, 1), 6e-300);
  auto error_of = [](const std::string& bytes) {
    try {
      (void)parse_npy(bytes, "b.npy");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string bytes = npy_bytes(v.data(), 2, 3);
  EXPECT_EQ(error_of("hello"), "b.npy: not a 2-D float64 .npy file: no NumPy magic");
  EXPECT_EQ(error_of(bytes.substr(0, bytes.size() - 8)),
            "b.npy: not a 2-D float64 .npy file: 40 data bytes for shape (2, 3)");
  std::string f4 = bytes;
  f4.replace(f4.find("<f8"), 3, "<f4");
  EXPECT_EQ(error_of(f4), "b.npy: not a 2-D float64 .npy file: dtype is not '<f8'");
  TempDir tmp("npy");
  EXPECT_THROW((void)read_npy(tmp.path() / "missing.npy"), IoError);
}

// What the writers write (json_file_text), the reader (both nlohmann-json) gives back: quotes,
// backslashes, control characters and UTF-8 in a path or a warning, nested keys under dotted
// names; invalid UTF-8 comes back as U+FFFD and a number that is not finite as null (not kept).
TEST(RunSummary, EscapedStringsAndNestedKeysRoundTrip) {
  const std::string odd = "runs/a \"b\"\\c\n\t\x01 \xc3\xa9t\xc3\xa9";
  const nlohmann::ordered_json j = {{"from", {{"path", odd}, {"kind", "csv"}}},
                                    {"warnings", nlohmann::ordered_json::array({"w"})},
                                    {"steps", 3e2},
                                    {"neg", -1.5e-3},
                                    {"bad", "\xff"},
                                    {"nan", std::numeric_limits<double>::quiet_NaN()}};
  const std::string text = json_file_text(j);
  std::string error;
  auto s = parse_summary(text, "x.json", &error);
  ASSERT_TRUE(s) << error << "\n" << text;
  EXPECT_EQ(s->text("from.path"), odd);
  EXPECT_EQ(s->text("from.kind"), "csv");
  EXPECT_EQ(s->number("steps"), 300.0);
  EXPECT_EQ(s->number("neg"), -1.5e-3);
  EXPECT_FALSE(s->text("warnings"));          // arrays are not kept
  EXPECT_EQ(s->text("bad"), "\xef\xbf\xbd");  // invalid UTF-8: U+FFFD, valid JSON
  EXPECT_FALSE(s->number("nan"));             // null: not a number
  EXPECT_NE(text.find("\"nan\": null"), std::string::npos) << text;
  EXPECT_EQ(json_line({{"a", "a\x1f"}}), "{\"a\":\"a\\u001f\"}");
  EXPECT_FALSE(parse_summary("{\"a\": 1} trailing", "t.json", &error));
  EXPECT_FALSE(parse_summary("[1, 2]", "arr.json", &error));
  EXPECT_EQ(error, "arr.json: not a JSON object (malformed or cut short)");
}

// The one CSV reader's rules: trimmed fields, strict numbers (a bad number is an error, never
// a silent 0), columns by name.
TEST(Csv, FieldsAreTrimmedAndNumbersStrict) {
  EXPECT_EQ(split_csv_line(" t , \"x\",,3\r"), (std::vector<std::string>{"t", "x", "", "3"}));
  EXPECT_EQ(split_csv_line(""), std::vector<std::string>{""});
  double v = 7.0;
  for (const char* bad : {"", "1.5abc", "abc", "1,5", " 2", "--1", "0x10"}) {
    EXPECT_FALSE(parse_csv_number(bad, &v)) << bad;
    EXPECT_EQ(v, 7.0) << bad;  // untouched
  }
  ASSERT_TRUE(parse_csv_number("+1.25e-3", &v));
  EXPECT_EQ(v, 1.25e-3);
  ASSERT_TRUE(parse_csv_number("nan", &v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_EQ(csv_column({"t", "step", "k_peak"}, "k_peak"), 2);
  EXPECT_EQ(csv_column({"t", "step"}, "k_peak"), -1);
}

TEST(RunSummary, TopLevelNumbersOnly) {
  std::string error;
  auto s = parse_summary(
      "{\n  \"steps\": 120,\n  \"wall_s\": 1.5,\n  \"state_hash\": \"1a05\",\n"
      "  \"stop\": {\"reason\": \"end_time\", \"time_s\": 9},\n  \"grid\": {\"origin\": [0.0, "
      "0.0], \"nx\": 4},\n  \"grains\": 370,\n  \"ok\": true\n}\n",
      "summary.json", &error);
  ASSERT_TRUE(s) << error;
  EXPECT_EQ(s->number("steps"), 120.0);
  EXPECT_EQ(s->number("wall_s"), 1.5);
  EXPECT_EQ(s->number("grains"), 370.0);
  EXPECT_FALSE(s->number("time_s"));  // inside "stop"
  EXPECT_FALSE(s->number("nx"));      // inside "grid"
  EXPECT_FALSE(s->number("state_hash"));
  EXPECT_FALSE(parse_summary("{\"steps\": 1,", "cut.json", &error));
  EXPECT_EQ(error, "cut.json: not a JSON object (malformed or cut short)");
  TempDir tmp("summary");
  EXPECT_FALSE(read_summary(tmp.path(), &error));
  EXPECT_EQ(error, (tmp.path() / "summary.json").string() + ": cannot open");
}

TEST(Gnuplot, ArgumentsReachTheProgramAsTheyAre) {
  // A folder and a script whose names hold a space and a quote: with a shell between, these
  // would break the command (or run another one).
  TempDir tmp("gnuplot");
  const fs::path dir = tmp.path() / "it's a folder";
  fs::create_directories(dir);
  EXPECT_EQ(run_gnuplot("/bin/false", dir, {}), 1);
  // A program that is not there cannot be started (posix_spawn says so): -1, not its exit.
  EXPECT_EQ(run_gnuplot((tmp.path() / "no such program").string(), dir, {}), -1);
  const std::string gnuplot = find_program("gnuplot");
  if (gnuplot.empty()) GTEST_SKIP() << "no gnuplot here";
  const std::string script = "the 'plot'; rm -rf x.gp";
  std::ofstream(dir / script) << "set terminal pngcairo size 64,64\nset output outfile\nplot x\n";
  EXPECT_EQ(run_gnuplot(gnuplot, dir, {"-e", "outfile='out put.png'", script}), 0);
  EXPECT_GT(fs::file_size(dir / "out put.png"), 0u);
  EXPECT_NE(run_gnuplot(gnuplot, dir, {"missing script.gp"}), 0);
}

// core/process.hpp, the one launcher of ffmpeg and gnuplot: an empty PATH entry is never the
// working folder; a stop request ends the child (a 30 s sleep returns at once, killed: -1; were
// it not stopped it would return 0 after 30 s); the child runs in the folder it is given.
TEST(Process, ThePathSearchAndTheStopAndTheFolder) {
  TempDir tmp("process");
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  ::setenv("PATH", "", 1);
  EXPECT_EQ(find_program("sh"), "");
  ::setenv("PATH", ":/bin", 1);
  EXPECT_EQ(find_program("sh"), "/bin/sh");
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(find_program("/bin/sh"), "/bin/sh");
  EXPECT_EQ(find_program("/no/such/program"), "");
  SpawnOptions stop;
  stop.stop = [] { return true; };
  EXPECT_EQ(run_program("/bin/sleep", {"30"}, stop), -1);
  SpawnOptions in;
  in.cwd = tmp.path();
  EXPECT_EQ(run_program("/bin/sh", {"-c", "pwd > here.txt"}, in), 0);
  std::ifstream f(tmp.path() / "here.txt");
  std::string here;
  std::getline(f, here);
  EXPECT_EQ(fs::path(here), fs::canonical(tmp.path()));
  EXPECT_EQ(run_program("/bin/sh", {"-c", "exit 3"}), 3);
}

// The sweep's pool starts each run with spawn_program: the output appended to the log (never
// through a link), the environment entry added, a process group of the child's own, SIGTERM at
// its default action even where this process ignores it; a waitpid gets the status.
TEST(Process, SpawnedChildsLogEnvironmentGroupAndSignals) {
  TempDir tmp("spawn");
  const fs::path log = tmp.path() / "run.log";
  { std::ofstream(log) << "before\n"; }
  SpawnOptions o;
  o.output = log;
  o.own_group = true;
  o.env = {"AF_SPAWN_TEST=seen"};
  const pid_t pid = spawn_program(
      "/bin/sh",
      {"-c",
       "echo out $AF_SPAWN_TEST; echo err >&2; read -r a b c d g r < /proc/$$/stat; [ $g -eq $$ ]"},
      o);
  ASSERT_GT(pid, 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "not the leader of its own process group";
  std::ifstream f(log);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "before\nout seen\nerr\n");
  // A log that is a link: nothing started, nothing written where it points.
  const fs::path target = tmp.path() / "elsewhere.txt";
  { std::ofstream(target) << ""; }
  fs::create_symlink(target, tmp.path() / "link.log");
  o.output = tmp.path() / "link.log";
  EXPECT_EQ(spawn_program("/bin/sh", {"-c", "echo x"}, o), -1);
  EXPECT_EQ(fs::file_size(target), 0u);
  // SIGTERM ignored here, default in the child: a kill ends its sleep.
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGTERM, &ignore, &old);
  const pid_t sleeper = spawn_program("/bin/sleep", {"30"});
  ::sigaction(SIGTERM, &old, nullptr);
  ASSERT_GT(sleeper, 0);
  ::kill(sleeper, SIGTERM);
  ASSERT_EQ(::waitpid(sleeper, &status, 0), sleeper);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  EXPECT_FALSE(this_program().empty());
}

}  // namespace
}  // namespace af::analysis
