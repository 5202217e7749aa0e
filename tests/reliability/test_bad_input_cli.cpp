// Bad input through the command line: each case its own message, exit code 2, nothing written.
// The scene cases are the list; the resume cases refuse every checkpoint that cannot be
// continued (corrupt, truncated, foreign, another version, another scene's) and every command
// line that would not continue the same run.
#include <gtest/gtest.h>

#include "cli_util.hpp"
#include "io/checkpoint.hpp"

namespace af::test {
namespace {

struct BadScene {
  const char* name;
  const char* toml;  // nullptr: no scene file; "missing": a file that does not exist
  std::vector<std::string> sets;
  const char* message;
};

class BadSceneCli : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneCli, ExitsTwoWithItsMessageAndWritesNothing) {
  const BadScene& c = GetParam();
  TempDir tmp;
  std::vector<std::string> args = {"run"};
  const fs::path scene = tmp / "bad.toml";
  if (c.toml && std::string(c.toml) == "missing") {
    args.push_back((tmp / "missing.toml").string());
  } else if (c.toml) {
    write_file(scene, c.toml);
    args.push_back(scene.string());
  }
  for (const auto& s : c.sets) args.push_back("--set"), args.push_back(s);
  const fs::path out = tmp / "out";
  args.push_back("--out"), args.push_back(out.string());
  const Outcome o = run(args, tmp / "log");
  EXPECT_EQ(o.code, 2) << o.out;
  std::string want = c.message;
  const auto at = want.find("$TMP");
  if (at != std::string::npos) want.replace(at, 4, tmp.path.string());
  EXPECT_NE(o.out.find(want), std::string::npos) << "want: " << want << "\ngot: " << o.out;
  EXPECT_FALSE(fs::exists(out)) << "a bad scene wrote " << out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSceneCli,
    ::testing::Values(
        BadScene{"malformed_toml",
                 "[gas\n",
                 {},
                 "bad.toml:1: malformed TOML: Error while parsing table header"},
        BadScene{"duplicate_key",
                 "[cell]\nwidth = 0.01\nwidth = 0.02\n",
                 {},
                 "bad.toml:3: malformed TOML: Error while parsing key-value pair: cannot redefine"},
        BadScene{"unknown_key",
                 "[gas]\nviscosty = 1\n",
                 {},
                 "bad.toml:2: unknown key 'gas.viscosty' (see `aerofrac keys` for every key)"},
        BadScene{"unknown_section", "[solver]\nx = 1\n", {}, "unknown key 'solver.x'"},
        BadScene{"not_a_section",
                 "cell = 3\n",
                 {},
                 "bad.toml:1: key 'cell': expected a section such as [cell]"},
        BadScene{"wrong_type_number",
                 "[cell]\nwidth = \"wide\"\n",
                 {},
                 "bad.toml:2: key 'cell.width': wrong type, expected a number"},
        BadScene{"wrong_type_integer",
                 "[gas]\nupdate_interval = 1.5\n",
                 {},
                 "key 'gas.update_interval': wrong type, expected an integer"},
        BadScene{"wrong_type_bool",
                 "[plates]\nfriction = 1\n",
                 {},
                 "key 'plates.friction': wrong type, expected a boolean"},
        BadScene{"wrong_type_string",
                 "[grains]\nmode = true\n",
                 {},
                 "key 'grains.mode': wrong type, expected a string"},
        BadScene{"wrong_type_seed",
                 "[run]\nseed = 1.5\n",
                 {},
                 "key 'run.seed': wrong type or negative; allowed: a non-negative integer"},
        BadScene{"choice",
                 "[gas]\nsolver = \"magic\"\n",
                 {},
                 "key 'gas.solver': value \"magic\" not allowed; allowed: one of \"explicit\" "
                 "\"implicit\""},
        BadScene{"zero_gap",
                 "[cell]\ngap = 0\n",
                 {},
                 "bad.toml:2: key 'cell.gap': value 0 out of range; allowed: a number in (0, "
                 "0.1] m"},
        BadScene{"zero_viscosity",
                 "[gas]\nviscosity = 0.0\n",
                 {},
                 "key 'gas.viscosity': value 0 out of range; allowed: a number in (0, 1000] "
                 "Pa s"},
        BadScene{"negative_diameter",
                 "[grains]\ndiameter = -1e-4\n",
                 {},
                 "key 'grains.diameter': value -0.0001 out of range"},
        BadScene{"negative_pressure",
                 "[gas]\ninjection_pressure = -5e4\n",
                 {},
                 "key 'gas.injection_pressure': value -50000 out of range"},
        BadScene{"negative_end_time",
                 "[run]\nend_time = -1\n",
                 {},
                 "key 'run.end_time': value -1 out of range; allowed: a number in (0, 1000] s"},
        BadScene{"negative_checkpoint_interval",
                 "[run]\ncheckpoint_interval = -1\n",
                 {},
                 "key 'run.checkpoint_interval': value -1 out of range"},
        BadScene{"nan", "[gas]\np0 = nan\n", {}, "key 'gas.p0': value nan out of range"},
        BadScene{"rho_s0_at_rho_s_max",
                 "[grains]\nrho_s0 = 0.6\n",
                 {},
                 "key 'grains.rho_s0': value 0.6 out of range; allowed: a number in (0, 0.55]"},
        BadScene{"rho_s0_above_rho_s_max",
                 "[grains]\nrho_s0 = 0.7\n",
                 {},
                 "key 'grains.rho_s0': value 0.7 out of range"},
        BadScene{"rho_s0_above_packing_limit",
                 "[grains]\nrho_s0 = 0.56\n",
                 {},
                 "key 'grains.rho_s0': value 0.56 out of range; allowed: a number in (0, 0.55]"},
        BadScene{"cell_too_small_for_a_grain",
                 "[cell]\nwidth = 1e-4\n",
                 {},
                 "bad.toml:2: key 'cell.width': the cell (0.0001 x 0.02 m) is too small for "
                 "two of the largest grains"},
        BadScene{"too_many_grains",
                 "[cell]\nwidth = 10\nlength = 10\n",
                 {},
                 "key 'cell.width': the scene would hold 4092555679 grains; grain ids count to "
                 "4e9"},
        BadScene{"kernel_narrower_than_a_grain",
                 "[gas]\nkernel_width = 1e-5\n",
                 {},
                 "key 'gas.kernel_width': the averaging kernel (1e-05 m) must be at least one "
                 "mean grain diameter"},
        BadScene{"grid_wider_than_the_kernel",
                 "[gas]\ndx = 1e-3\n",
                 {},
                 "key 'gas.dx': is 0.001 m, wider than gas.kernel_width (0.00042 m)"},
        BadScene{"set_not_numeric",
                 nullptr,
                 {"gas.p0=abc"},
                 "--set gas.p0=abc: key 'gas.p0': 'abc' is not a valid value"},
        BadScene{"set_not_numeric_time",
                 nullptr,
                 {"run.end_time=soon"},
                 "--set run.end_time=soon: key 'run.end_time': 'soon' is not a valid value"},
        BadScene{"set_without_value", nullptr, {"gas.p0"}, "--set gas.p0: expected key=value"},
        BadScene{"set_unknown_key",
                 nullptr,
                 {"gas.nothing=1"},
                 "--set gas.nothing=1: unknown key 'gas.nothing'"},
        BadScene{"set_out_of_range",
                 nullptr,
                 {"cell.gap=-1"},
                 "--set cell.gap=-1: key 'cell.gap': value -1 out of range"},
        BadScene{
            "missing_scene_file", "missing", {}, "$TMP/missing.toml: cannot open the scene file"}),
    [](const auto& info) { return std::string(info.param.name); });

// A tiny finished run to refuse things against.
class ResumeRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    run_dir = tmp / "run";
    const Outcome o = run(cat(tiny("1.5e-5"), {"--out", run_dir.string()}), tmp / "setup.log");
    ASSERT_EQ(o.code, 0) << o.out;
    ck = read_file(run_dir / "checkpoint.bin");
  }
  // Expects exit 2 with `message` and the run folder exactly as it was.
  void expect_refused(const std::vector<std::string>& args, const std::string& message) {
    const auto before = folder_snapshot(run_dir);
    const Outcome o = run(args, tmp / "log");
    EXPECT_EQ(o.code, 2) << o.out;
    EXPECT_NE(o.out.find(message), std::string::npos) << "want: " << message << "\ngot: " << o.out;
    EXPECT_EQ(folder_snapshot(run_dir), before) << "a refused command changed the run folder";
  }
  std::vector<std::string> resume() { return {"run", "--resume", run_dir.string()}; }
  TempDir tmp;
  fs::path run_dir;
  std::string ck;
};

TEST_F(ResumeRefusals, ACorruptCheckpoint) {
  std::string bad = ck;
  bad[bad.size() / 2] ^= 0x10;
  write_file(run_dir / "checkpoint.bin", bad);
  expect_refused(resume(), "aerofrac: cannot resume: " + (run_dir / "checkpoint.bin").string() +
                               ": corrupt: payload checksum");
}

TEST_F(ResumeRefusals, ATruncatedCheckpoint) {
  write_file(run_dir / "checkpoint.bin", ck.substr(0, ck.size() / 2));
  expect_refused(resume(), "checkpoint.bin: truncated: the payload has");
  write_file(run_dir / "checkpoint.bin", ck.substr(0, 40));
  expect_refused(resume(), "checkpoint.bin: truncated: 40 bytes, shorter than the 88-byte header");
}

TEST_F(ResumeRefusals, AForeignFile) {
  write_file(run_dir / "checkpoint.bin", read_file(run_dir / "frames" / "density_00000.png"));
  expect_refused(resume(), "checkpoint.bin: not an aerofrac checkpoint");
}

TEST_F(ResumeRefusals, AnotherFormatVersion) {
  std::string bad = ck;
  bad[8] = 99, bad[9] = bad[10] = bad[11] = 0;
  write_file(run_dir / "checkpoint.bin", bad);
  expect_refused(
      resume(),
      "checkpoint.bin: checkpoint format version 99, this aerofrac reads versions 3 to 4");
}

// Issue M 5: a plain rerun into a folder whose checkpoint cannot be read (a newer format, a
// truncated file) is refused, naming --restart, and the checkpoint is left as it is (it once
// printed a note and overwrote it); with --restart the run starts over.
TEST_F(ResumeRefusals, AnUnreadableCheckpointIsNotOverwrittenByARerunWithoutRestart) {
  const auto rerun = cat(tiny("1.5e-5"), {"--out", run_dir.string()});
  std::string newer = ck;
  newer[8] = 99, newer[9] = newer[10] = newer[11] = 0;
  for (const std::string& bad : {newer, ck.substr(0, ck.size() / 2)}) {
    write_file(run_dir / "checkpoint.bin", bad);
    expect_refused(rerun, "this checkpoint cannot be read, and aerofrac does not overwrite it");
    expect_refused(rerun, "--restart`");
    EXPECT_EQ(read_file(run_dir / "checkpoint.bin"), bad);
  }
  const Outcome o = run(cat(rerun, {"--restart"}), tmp / "restart.log");
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("--restart: removed " + (run_dir / "checkpoint.bin").string()),
            std::string::npos)
      << o.out;
  // The same scene again: a readable checkpoint of the same end state.
  EXPECT_EQ(parse_checkpoint(read_file(run_dir / "checkpoint.bin"), "new").state_hash,
            parse_checkpoint(ck, "old").state_hash);
  const Outcome both = run({"run", "--resume", run_dir.string(), "--restart"}, tmp / "both.log");
  EXPECT_EQ(both.code, 2) << both.out;
}

TEST_F(ResumeRefusals, AnotherScenesCheckpoint) {
  const fs::path other = tmp / "other";
  ASSERT_EQ(
      run(cat(tiny("1.5e-5"), {"--set", "run.seed=2", "--out", other.string()}), tmp / "o.log")
          .code,
      0);
  fs::copy_file(other / "checkpoint.bin", run_dir / "checkpoint.bin",
                fs::copy_options::overwrite_existing);
  expect_refused(resume(), "checkpoint.bin: the checkpoint is of another scene than");
}

TEST_F(ResumeRefusals, NoCheckpointOrNoRunFolder) {
  fs::remove(run_dir / "checkpoint.bin");
  expect_refused(resume(), "no checkpoint.bin to resume from");
  fs::create_directories(tmp / "empty");
  expect_refused({"run", "--resume", (tmp / "empty").string()}, "not a run folder (no scene.toml)");
  expect_refused({"run", "--resume", (tmp / "nowhere").string()}, "no such run folder");
  EXPECT_FALSE(fs::exists(tmp / "nowhere"));
}

TEST_F(ResumeRefusals, CommandLinesThatWouldNotContinueTheSameRun) {
  expect_refused(cat(resume(), {"--set", "grains.diameter=1e-4"}),
                 "--set grains.diameter=1e-4: with --resume only run.end_time, "
                 "run.checkpoint_interval, run.checkpoint_wall_minutes, "
                 "run.stop_after_tip_stall, run.tip_stall_fraction and numerics.path may change");
  // Every key the refusal names is accepted: the stall keys too (issue R, item 14), and the
  // numerics path (an old run continued on the fast path, or a fast one on the reference).
  for (const char* kv :
       {"run.stop_after_tip_stall=1e-3", "run.tip_stall_fraction=0.5", "numerics.path=fast"}) {
    const Outcome o = run(cat(resume(), {"--set", kv}), tmp / "stall.log");
    EXPECT_EQ(o.code, 0) << kv << ": " << o.out;
  }
  write_file(tmp / "s.toml", "[run]\nend_time = 1\n");
  expect_refused(cat(resume(), {(tmp / "s.toml").string()}), "give no SCENE file");
  expect_refused(cat(resume(), {"--out", (tmp / "elsewhere").string()}), "give no --out");
  expect_refused(
      cat(resume(), {"--set", "run.end_time=1e-5"}),
      "run.end_time = 1e-05 s ends before the checkpoint (t = 1.5025e-05 s, step 224): on --resume "
      "run.end_time may only grow");
  expect_refused(cat(resume(), {"--set", "run.end_time=later"}), "'later' is not a valid value");
}

TEST_F(ResumeRefusals, AnotherScenesRunFolder) {
  expect_refused(cat(tiny("1.5e-5"), {"--set", "gas.p0=2e5", "--out", run_dir.string()}),
                 "this folder holds the run of a different scene");
}

}  // namespace
}  // namespace af::test
