// run.stop_after_tip_stall (issue H item 2): a run ends at the output where the finger tip has
// not grown by more than a grain diameter for that long, says so in summary.json, and a resume
// honours it (the stall is part of the checkpoint's state).
#include "cli_util.hpp"

namespace af::test {
namespace {

// Frozen grains: Y_t stays 0, so the run stalls after stop_after_tip_stall of simulated time.
std::vector<std::string> frozen(const std::string& stall, const fs::path& out) {
  return tiny("1e-4", {"--set", "grains.mode=\"frozen\"", "--set", "render.enabled=false", "--set",
                       "run.stop_after_tip_stall=" + stall, "--out", out.string()});
}

// summary.json's "stop": {"reason", "time_s", "tip_last_grew_at_s"}; {} when unreadable.
nlohmann::json stop_of(const fs::path& run) {
  const nlohmann::json j = nlohmann::json::parse(read_file(run / "summary.json"), nullptr, false);
  return j.is_object() && j.contains("stop") ? j.at("stop") : nlohmann::json::object();
}

TEST(TipStall, ARunWithoutGrowthEndsAtTheFirstOutputPastTheStall) {
  TempDir d;
  const Outcome o = run(frozen("3e-5", d / "run"), d / "log");
  ASSERT_EQ(o.code, 0) << o.out;
  // Outputs every 1e-5 s: the stall is reached at the fourth row (t = 3e-5 s of 1e-4).
  EXPECT_EQ(metrics_rows(d / "run").size(), 4u + 1u);
  const nlohmann::json stop = stop_of(d / "run");
  EXPECT_EQ(stop.value("reason", ""), "tip_stall") << stop.dump();
  EXPECT_NEAR(std::stod(summary_value(d / "run", "sim_time_s")), 3e-5, 1e-7);

  // Off: the same scene runs to run.end_time.
  const Outcome full = run(frozen("0", d / "full"), d / "log2");
  ASSERT_EQ(full.code, 0) << full.out;
  EXPECT_EQ(metrics_rows(d / "full").size(), 11u + 1u);
  EXPECT_EQ(stop_of(d / "full").value("reason", ""), "end_time");
}

TEST(TipStall, AResumeOfAStalledRunEndsAtOnceAndTheStallSurvivesAnInterruption) {
  TempDir d;
  ASSERT_EQ(run(frozen("3e-5", d / "run"), d / "log").code, 0);
  const auto rows = metrics_rows(d / "run");
  const std::string hash = summary_value(d / "run", "state_hash");
  // A longer ceiling does not restart a run whose fingers have stopped.
  const Outcome r =
      run({"run", "--resume", (d / "run").string(), "--set", "run.end_time=2e-4"}, d / "log2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(metrics_rows(d / "run"), rows);
  EXPECT_EQ(summary_value(d / "run", "state_hash"), hash);
  // Turning the stall off on resume lets it go on to the ceiling.
  const Outcome off = run({"run", "--resume", (d / "run").string(), "--set",
                           "run.stop_after_tip_stall=0", "--set", "run.end_time=6e-5"},
                          d / "log3");
  ASSERT_EQ(off.code, 0) << off.out;
  EXPECT_EQ(metrics_rows(d / "run").size(), 7u + 1u);
  EXPECT_EQ(stop_of(d / "run").value("reason", ""), "end_time");
}

// A checkpoint between outputs (here the end of a shorter run, 3.6e-5 s, past the stall time
// 3.5e-5 s) must not end the resumed run at once: the stall is decided at outputs, and the
// uninterrupted run decides it at 4e-5 s.
TEST(TipStall, AResumeFromBetweenOutputsStopsWhereTheUninterruptedRunStops) {
  TempDir d;
  auto frozen_to = [&](const std::string& end, const fs::path& out) {
    return cat(frozen("3.5e-5", out), {"--set", "run.end_time=" + end});
  };
  ASSERT_EQ(run(frozen_to("1e-4", d / "whole"), d / "log").code, 0);
  ASSERT_EQ(run(frozen_to("3.6e-5", d / "parts"), d / "log2").code, 0);
  const Outcome r =
      run({"run", "--resume", (d / "parts").string(), "--set", "run.end_time=1e-4"}, d / "log3");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NEAR(std::stod(summary_value(d / "whole", "sim_time_s")), 4e-5, 1e-7);
  EXPECT_EQ(summary_value(d / "parts", "sim_time_s"), summary_value(d / "whole", "sim_time_s"));
  EXPECT_EQ(metrics_rows(d / "parts"), metrics_rows(d / "whole"));
  EXPECT_EQ(summary_value(d / "parts", "state_hash"), summary_value(d / "whole", "state_hash"));
}

// run.tip_stall_fraction: at 3e5 Pa the tiny scene's tip grows 0.437 mm in its fastest 0.1 ms
// (0.08 to 0.18 ms), then creeps: over 0.16 to 0.26 ms it grew 0.103 mm, under 0.3 of that
// peak, while the grain-diameter rule waits to 0.28 ms (no growth by 0.14 mm since 0.18 ms).
std::vector<std::string> creeping(const std::string& fraction, const std::string& end,
                                  const fs::path& out) {
  return tiny(end, {"--set", "gas.injection_pressure=3e5", "--set", "render.enabled=false", "--set",
                    "run.output_interval=2e-5", "--set", "run.stop_after_tip_stall=1e-4", "--set",
                    "run.tip_stall_fraction=" + fraction, "--out", out.string()});
}

TEST(TipStall, ACreepingTipEndsTheRunBeforeTheGrainDiameterRuleDoes) {
  TempDir d;
  const Outcome slowed = run(creeping("0.3", "6e-4", d / "slowed"), d / "log");
  ASSERT_EQ(slowed.code, 0) << slowed.out;
  const Outcome stall = run(creeping("0", "6e-4", d / "stall"), d / "log2");
  ASSERT_EQ(stall.code, 0) << stall.out;
  EXPECT_NE(read_file(d / "slowed" / "summary.json").find("\"tip_slowed\""), std::string::npos);
  EXPECT_NE(read_file(d / "stall" / "summary.json").find("\"tip_stall\""), std::string::npos);
  const double t_slowed = std::stod(summary_value(d / "slowed", "sim_time_s"));
  const double t_stall = std::stod(summary_value(d / "stall", "sim_time_s"));
  EXPECT_NEAR(t_slowed, 2.6e-4, 1e-6);
  EXPECT_NEAR(t_stall, 2.8e-4, 1e-6);
  // Up to the earlier stop the two runs are the same run.
  const auto a = metrics_rows(d / "slowed"), b = metrics_rows(d / "stall");
  ASSERT_LT(a.size(), b.size());
  EXPECT_TRUE(std::equal(a.begin(), a.end() - 1, b.begin()));

  // A resume rebuilds the tip's history from the checkpoint's metrics table, and stops where
  // the uninterrupted run stopped.
  ASSERT_EQ(run(creeping("0.3", "1.5e-4", d / "parts"), d / "log3").code, 0);
  const Outcome r =
      run({"run", "--resume", (d / "parts").string(), "--set", "run.end_time=6e-4"}, d / "log4");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(metrics_rows(d / "parts"), metrics_rows(d / "slowed"));
  EXPECT_EQ(summary_value(d / "parts", "state_hash"), summary_value(d / "slowed", "state_hash"));

  // A resume may turn the rule off: the slowed run goes on to where the grain-diameter rule
  // ends it, the same run as the one made without the fraction.
  const Outcome off =
      run({"run", "--resume", (d / "slowed").string(), "--set", "run.tip_stall_fraction=0"},
          d / "log5");
  ASSERT_EQ(off.code, 0) << off.out;
  EXPECT_EQ(metrics_rows(d / "slowed"), metrics_rows(d / "stall"));
  EXPECT_EQ(summary_value(d / "slowed", "state_hash"), summary_value(d / "stall", "state_hash"));
}

TEST(TipStall, AFractionWithoutAWindowIsRefused) {
  TempDir d;
  const Outcome o =
      run(tiny("1e-4", {"--set", "run.tip_stall_fraction=0.1", "--out", (d / "run").string()}),
          d / "log");
  EXPECT_EQ(o.code, 2) << o.out;
  EXPECT_NE(o.out.find("key 'run.tip_stall_fraction'"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("run.stop_after_tip_stall, which is 0"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(d / "run" / "metrics.csv"));
}

}  // namespace
}  // namespace af::test
