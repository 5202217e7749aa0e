// The run loop's triggers at their rounding edges. The oracle of a checkpoint's step is the
// definition itself, searched by brute force: the first lround(k interval / dt) after the step.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "run/schedule.hpp"

namespace af::run {
namespace {

long brute_force_next(double interval_steps, long step) {
  for (long k = 1;; ++k)
    if (std::lround(k * interval_steps) > step) return std::lround(k * interval_steps);
}

// The output steps of a run as run_scene makes them: output 0 at the start, each due output
// after a step, and the end's own output when the end is not an output time.
std::vector<long> output_steps(double interval, double dt, double end_time) {
  const OutputTrigger out(interval, dt);
  const EndTrigger end(end_time, dt);
  std::vector<long> steps = {0};
  long index = 1, next = out.step_of(1);
  for (long s = 1; !end.reached(s - 1); ++s)
    if (OutputTrigger::due(s, next)) steps.push_back(s), next = out.step_of(++index);
  if (steps.back() != end.step()) steps.push_back(end.step());
  return steps;
}

TEST(Schedule, EndStepRoundsToTheNearestStepAndIsAtLeastOne) {
  EXPECT_EQ(end_step(1e-4, 1e-6), 100);
  EXPECT_EQ(end_step(0.3, 0.1), 3);  // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(end_step(1e-9, 1e-6), 1);
  EXPECT_EQ(end_step(2.4e-6, 1e-6), 2);
  EXPECT_EQ(end_step(2.6e-6, 1e-6), 3);
}

TEST(Schedule, TheEndIsReachedAtItsStepAndTheGasWindowIsNotCutThere) {
  const EndTrigger end(2.5e-4, 1e-6);
  EXPECT_EQ(end.step(), 250);
  EXPECT_FALSE(end.reached(249));
  EXPECT_TRUE(end.reached(250));
  // The next output (step 300) ends the gas window even though the run ends at 250.
  const OutputTrigger out(1e-4, 1e-6);
  EXPECT_EQ(gas_sync_step(out.step_of(3)), 300);
}

TEST(Schedule, AnOutputAtKTimesTheIntervalWithinRoundingLandsOnKTimesItsSteps) {
  // 3e-4 / 1e-4 = 2.9999999999999996 and 0.7 / 0.1 = 6.999999999999999: truncation would put
  // every output one step early.
  const OutputTrigger a(3e-4, 1e-4), b(0.7, 0.1);
  for (long k = 0; k <= 100000; k += 997) {
    EXPECT_EQ(a.step_of(k), 3 * k) << k;
    EXPECT_EQ(b.step_of(k), 7 * k) << k;
  }
  EXPECT_FALSE(OutputTrigger::due(2, a.step_of(1)));
  EXPECT_TRUE(OutputTrigger::due(3, a.step_of(1)));
}

TEST(Schedule, TheLastOutputIsAtTheEndTimeWithoutAnExtraEndOutput) {
  // end_time = 10 intervals, with steps that do not divide the interval: the tenth output is the
  // end step, and the end is not written twice.
  for (double dt : {7.3e-7, 1.1e-6, 9.99e-7, 3.3333e-7}) {
    const std::vector<long> s = output_steps(1e-4, dt, 10 * 1e-4);
    ASSERT_EQ(s.size(), 11u) << dt;
    EXPECT_EQ(s.back(), end_step(1e-3, dt)) << dt;
  }
  EXPECT_EQ(output_steps(1e-4, 1e-6, 1e-3),
            (std::vector<long>{0, 100, 200, 300, 400, 500, 600, 700, 800, 900, 1000}));
  // An end off the output grid gets its own output.
  EXPECT_EQ(output_steps(1e-4, 1e-6, 2.5e-4), (std::vector<long>{0, 100, 200, 250}));
}

TEST(Schedule, AnIntervalLargerThanTheEndMakesOnlyTheStartAndTheEnd) {
  EXPECT_EQ(output_steps(1.0, 1e-4, 0.05), (std::vector<long>{0, 500}));
  SimTimeCheckpointTrigger ck(1.0, 1e-4, 0);
  EXPECT_EQ(ck.next_step(), 10000);
  for (long s = 1; s <= end_step(0.05, 1e-4); ++s) EXPECT_FALSE(ck.due(s)) << s;
}

TEST(Schedule, CheckpointStepsAreTheFirstRoundedMultipleAfterAnyStep) {
  for (double interval_steps :
       {3.0, 2.9999999999999996, 3.0000000000000004, 2.5, 0.5, 0.3, 6.999999999999999, 1234.5678}) {
    for (long step = 0; step < 4000; ++step) {
      const SimTimeCheckpointTrigger ck(interval_steps * 1e-6, 1e-6, step);
      ASSERT_EQ(ck.next_step(), brute_force_next(interval_steps * 1e-6 / 1e-6, step))
          << interval_steps << " at step " << step;
    }
  }
}

TEST(Schedule, AResumeInTheMiddleOfAnIntervalWaitsForTheNextCheckpoint) {
  SimTimeCheckpointTrigger ck(5e-4, 1e-4, 7);  // every 5 steps, resumed at step 7
  EXPECT_EQ(ck.next_step(), 10);
  EXPECT_FALSE(ck.due(8));
  EXPECT_FALSE(ck.due(9));
  EXPECT_TRUE(ck.due(10));
  EXPECT_EQ(ck.next_step(), 15);
  EXPECT_FALSE(ck.due(10));  // once per checkpoint step
  // Resumed exactly at a checkpoint's step: that one is made already.
  EXPECT_EQ(SimTimeCheckpointTrigger(5e-4, 1e-4, 10).next_step(), 15);
}

TEST(Schedule, NoIntervalMeansNoCheckpoints) {
  SimTimeCheckpointTrigger ck(0.0, 1e-4, 0);
  EXPECT_EQ(ck.next_step(), -1);
  EXPECT_FALSE(ck.due(1000000));
  const WallClockCheckpointTrigger wall(0.0, 0.0);
  EXPECT_FALSE(wall.due(1e9));
}

TEST(Schedule, WallClockCheckpointsCountFromTheLastCheckpoint) {
  WallClockCheckpointTrigger wall(2.0, 100.0);  // every 2 minutes
  EXPECT_FALSE(wall.due(219.9));
  EXPECT_TRUE(wall.due(220.0));
  wall.reset(220.0);
  EXPECT_FALSE(wall.due(339.0));
  EXPECT_TRUE(wall.due(341.0));
}

}  // namespace
}  // namespace af::run
