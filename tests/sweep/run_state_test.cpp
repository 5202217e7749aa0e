// The run-folder state machine: one test per state, the refusals, the folder's preparation.
#include <gtest/gtest.h>

#include "io/checkpoint.hpp"
#include "scene/scene_parser.hpp"
#include "sweep/run_state.hpp"
#include "sweep_test_util.hpp"

namespace af::sweep {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::write_text;

// The run the sweep would make: the built-in scene with `sets`, into tmp/run.
PlannedRun planned(const TempDir& tmp, std::vector<std::string> sets = {}) {
  PlannedRun r;
  r.name = "run";
  r.scene = load_scene(std::nullopt, sets);
  r.scene_text = resolved_scene_toml(r.scene);
  r.dir = tmp.path() / "run";
  return r;
}

// A run folder as the run loop leaves it: scene.toml of `sets`, and the files asked for.
void make_folder(const PlannedRun& r, std::vector<std::string> sets, bool summary,
                 const char* checkpoint /* nullptr: none, "ok", "bad" */) {
  write_text(r.dir / "scene.toml", resolved_scene_toml(load_scene(std::nullopt, sets)));
  write_text(r.dir / "metrics.csv", "t,tip_y\n");
  if (summary) write_text(r.dir / "summary.json", "{}\n");
  if (checkpoint && std::string(checkpoint) == "ok")
    write_checkpoint(r.dir / "checkpoint.bin", CheckpointHeader{}, "payload");
  if (checkpoint && std::string(checkpoint) == "bad")
    write_text(r.dir / "checkpoint.bin", "not a checkpoint");
}

TEST(RunState, NoFolderIsFresh) {
  TempDir tmp("fresh");
  EXPECT_EQ(inspect(planned(tmp)), RunState::fresh);
}

TEST(RunState, SameSceneWithSummaryIsFinished) {
  TempDir tmp("finished");
  const PlannedRun r = planned(tmp);
  make_folder(r, {}, true, "ok");
  EXPECT_EQ(inspect(r), RunState::finished);
}

TEST(RunState, StoppedWithAReadableCheckpointResumes) {
  TempDir tmp("resume");
  const PlannedRun r = planned(tmp);
  make_folder(r, {}, false, "ok");
  EXPECT_EQ(inspect(r), RunState::resume);
  // A run stopped before an end time the sweep has since raised resumes too.
  const PlannedRun longer = planned(tmp, {"run.end_time=1"});
  EXPECT_EQ(inspect(longer), RunState::resume);
}

TEST(RunState, StoppedWithoutACheckpointRestarts) {
  TempDir tmp("restart");
  const PlannedRun r = planned(tmp);
  make_folder(r, {}, false, nullptr);
  EXPECT_EQ(inspect(r), RunState::restart);
}

TEST(RunState, StoppedWithAnUnreadableCheckpointIsUnreadable) {
  TempDir tmp("unreadable");
  const PlannedRun r = planned(tmp);
  make_folder(r, {}, false, "bad");
  EXPECT_EQ(inspect(r), RunState::unreadable);
  // When the folder's scene no longer parses, nothing proves the checkpoint is the sweep's to
  // clear: another scene's run, refused without --restart.
  write_text(r.dir / "scene.toml", "[gas]\nnot_a_key = 1\n");
  EXPECT_EQ(inspect(r), RunState::changed);
}

// Issue R 2: two sweep files that differ only in a `set` key give the same run names; the
// second must not delete the first's interrupted checkpoint or finished results. Another
// scene's folder is `changed` whatever it holds, and refused unless --restart, naming the key.
TEST(RunState, AnotherScenesRunIsRefusedUnlessRestartWhateverItHolds) {
  TempDir tmp("changed");
  const PlannedRun r = planned(tmp, {"gas.injection_pressure=3e5"});
  for (const bool summary : {true, false})
    for (const char* ck : {"ok", static_cast<const char*>(nullptr)}) {
      fs::remove_all(r.dir);
      make_folder(r, {}, summary, ck);
      EXPECT_EQ(inspect(r), RunState::changed) << summary << " " << (ck ? ck : "no checkpoint");
      const auto why = refusal({r}, {inspect(r)}, false);
      ASSERT_TRUE(why);
      EXPECT_NE(why->find(r.dir.string() + " holds the run of another scene "
                                           "(gas.injection_pressure = 200000.0 there, 300000.0 in "
                                           "this sweep)"),
                std::string::npos)
          << *why;
      EXPECT_NE(why->find("--restart"), std::string::npos) << *why;
      EXPECT_FALSE(refusal({r}, {inspect(r)}, true)) << "--restart clears it";
    }
  // A scene that no longer parses, with results: not provably the sweep's either.
  write_text(r.dir / "scene.toml", "[gas]\nnot_a_key = 1\n");
  write_text(r.dir / "summary.json", "{}\n");
  EXPECT_EQ(inspect(r), RunState::changed);
  const auto why = refusal({r}, {RunState::changed}, false);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("a scene this aerofrac cannot read"), std::string::npos) << *why;
  // Nothing but a lock and temporaries: nothing to keep, restarted.
  fs::remove_all(r.dir);
  fs::create_directories(r.dir / "frames");
  write_text(r.dir / ".lock", "");
  EXPECT_EQ(inspect(r), RunState::restart);
}

TEST(RunState, ALongerEndTimeOrAnotherStallRuleExtends) {
  TempDir tmp("extend");
  // The folder ran the built-in scene to its end time, 0.003 s.
  const PlannedRun longer = planned(tmp, {"run.end_time=0.006"});
  make_folder(longer, {}, true, "ok");
  EXPECT_EQ(inspect(longer), RunState::extend);
  const PlannedRun stall = planned(tmp, {"run.stop_after_tip_stall=1e-3"});
  EXPECT_EQ(inspect(stall), RunState::extend);
  // The relative rule too (a run the creep would have ended early goes on, or ends at once).
  const PlannedRun slowed =
      planned(tmp, {"run.stop_after_tip_stall=1e-3", "run.tip_stall_fraction=0.05"});
  EXPECT_EQ(inspect(slowed), RunState::extend);
  // A shorter end time cannot be continued to: the finished run is kept unless --restart.
  const PlannedRun shorter = planned(tmp, {"run.end_time=0.0015"});
  EXPECT_EQ(inspect(shorter), RunState::changed);
  const auto why = refusal({shorter}, {RunState::changed}, false);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("(run.end_time = 0.003 there, 0.0015 in this sweep)"), std::string::npos)
      << *why;
  // Without a checkpoint there is nothing to continue from.
  fs::remove(longer.dir / "checkpoint.bin");
  EXPECT_EQ(inspect(longer), RunState::changed);
}

TEST(RunState, RefusesAnUnreadableCheckpointUnlessRestartAndForeignFiles) {
  TempDir tmp("refusal");
  const PlannedRun r = planned(tmp);
  make_folder(r, {}, false, "bad");
  const std::vector<PlannedRun> runs = {r};
  const std::vector<RunState> states = {inspect(r)};
  auto why = refusal(runs, states, false);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find(r.dir.string() + ": this checkpoint cannot be read"), std::string::npos)
      << *why;
  EXPECT_NE(why->find("--restart"), std::string::npos) << *why;
  EXPECT_FALSE(refusal(runs, states, true));
  write_text(r.dir / "notes.txt", "mine");
  why = refusal(runs, states, true);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, r.dir.string() +
                      " holds files a run does not write (notes.txt); not deleting it (move it "
                      "away or choose another --out)");
  // A finished run is never cleared, so its foreign files are no reason to refuse.
  EXPECT_FALSE(refusal(runs, {RunState::finished}, false));
}

TEST(RunState, PrepareClearsOrUnfinishesUnderTheLock) {
  TempDir tmp("prepare");
  const PlannedRun r = planned(tmp);
  make_folder(r, {"gas.injection_pressure=2e5"}, true, "ok");
  {
    std::optional<RunFolderLock> lock;
    EXPECT_TRUE(prepare_folder(r, RunState::extend, lock).empty());
    EXPECT_TRUE(lock);
    EXPECT_FALSE(fs::exists(r.dir / "summary.json"));
    EXPECT_TRUE(fs::exists(r.dir / "checkpoint.bin"));
  }
  {
    std::optional<RunFolderLock> lock;
    EXPECT_TRUE(prepare_folder(r, RunState::changed, lock).empty());
    EXPECT_TRUE(lock);
    EXPECT_FALSE(fs::exists(r.dir / "scene.toml"));
    EXPECT_FALSE(fs::exists(r.dir / "checkpoint.bin"));
  }
  {
    // A resumed run keeps its files; run_scene takes the lock itself.
    make_folder(r, {}, false, "ok");
    std::optional<RunFolderLock> lock;
    EXPECT_TRUE(prepare_folder(r, RunState::resume, lock).empty());
    EXPECT_FALSE(lock);
    EXPECT_TRUE(fs::exists(r.dir / "checkpoint.bin"));
  }
  EXPECT_TRUE(resumes(RunState::extend) && resumes(RunState::resume));
  EXPECT_FALSE(resumes(RunState::restart) || resumes(RunState::fresh));
  EXPECT_TRUE(clears(RunState::restart) && clears(RunState::changed) &&
              clears(RunState::unreadable));
  EXPECT_FALSE(clears(RunState::extend) || clears(RunState::finished));
  EXPECT_STREQ(state_text(RunState::fresh), "new");
}

}  // namespace
}  // namespace af::sweep
