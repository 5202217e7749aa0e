// run.tip_stall_fraction's measure (run/tip_growth): the tip's growth over the last window
// against its largest over any window, on series whose answers are known by hand.
#include <gtest/gtest.h>

#include <stdexcept>

#include "run/metrics_row.hpp"
#include "run/tip_growth.hpp"

namespace af::run {
namespace {

// Y_t = 1 mm/ms for 4 ms, then 0.05 mm/ms: rows every 0.5 ms, window 1 ms. Returns the
// history and the first row time at which the growth is below `fraction` of its peak.
TipGrowth creeping(double fraction, double* first_slowed) {
  TipGrowth g(1e-3, 1e-9);
  *first_slowed = -1.0;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.5e-3 * i;
    const double y = t <= 4e-3 ? t : 4e-3 + 0.05 * (t - 4e-3);
    g.add(t, y);
    if (*first_slowed < 0.0 && g.slowed(fraction)) *first_slowed = t;
  }
  return g;
}

TEST(TipGrowth, GrowthOverTheWindowAgainstItsPeak) {
  TipGrowth g(1e-3, 1e-9);
  g.add(0.0, 0.0);
  EXPECT_LT(g.last_growth(), 0.0);  // no whole window yet
  EXPECT_FALSE(g.slowed(0.99));
  g.add(0.5e-3, 0.5e-3);
  EXPECT_FALSE(g.slowed(0.99));
  g.add(1e-3, 1e-3);  // the first whole window: 1 mm
  EXPECT_DOUBLE_EQ(g.last_growth(), 1e-3);
  EXPECT_DOUBLE_EQ(g.peak_growth(), 1e-3);
  EXPECT_FALSE(g.slowed(0.99));  // the peak itself
  g.add(1.5e-3, 1.2e-3);         // 1.2 - 0.5 = 0.7 mm over the window
  EXPECT_NEAR(g.last_growth(), 0.7e-3, 1e-15);
  EXPECT_DOUBLE_EQ(g.peak_growth(), 1e-3);
  EXPECT_TRUE(g.slowed(0.75));
  EXPECT_FALSE(g.slowed(0.69));
}

TEST(TipGrowth, ACreepingTipIsSlowedOnceAWholeWindowCreeps) {
  // At 4.5 ms the window (3.5 .. 4.5 ms) still holds 0.5 mm of fast growth: 0.525 mm, above
  // half the 1 mm peak. At 5 ms it holds only the creep: 0.05 mm.
  double at = 0.0;
  TipGrowth g = creeping(0.5, &at);
  EXPECT_DOUBLE_EQ(at, 5e-3);
  creeping(0.53, &at);
  EXPECT_DOUBLE_EQ(at, 4.5e-3);
  EXPECT_NEAR(g.peak_growth(), 1e-3, 1e-15);
  EXPECT_NEAR(g.last_growth(), 0.05e-3, 1e-15);
  EXPECT_TRUE(g.slowed(0.051));
  EXPECT_FALSE(g.slowed(0.05 - 1e-9));
}

TEST(TipGrowth, ATipThatNeverGrewIsNotSlowed) {
  // Frozen grains: no growth at all is the grain-diameter rule's case, not this one's.
  TipGrowth g(1e-3, 1e-9);
  for (int i = 0; i <= 10; ++i) g.add(0.5e-3 * i, 0.0);
  EXPECT_DOUBLE_EQ(g.last_growth(), 0.0);
  EXPECT_FALSE(g.slowed(0.5));
}

TEST(TipGrowth, TheTableGivesTheSameHistoryAsTheRows) {
  // A resume rebuilds the history from the checkpoint's metrics table.
  std::string table = metrics_header();
  TipGrowth rows(1e-3, 1e-9);
  for (int i = 0; i <= 8; ++i) {
    MetricsSample m;
    m.t = 0.5e-3 * i, m.step = i;
    m.tip_y = i < 5 ? 1e-3 * i : 4e-3 + 1e-4 * (i - 4);
    table += metrics_row(m);
    rows.add(m.t, m.tip_y);
  }
  TipGrowth read(1e-3, 1e-9);
  read.add_table(table);
  EXPECT_EQ(read.last_growth(), rows.last_growth());
  EXPECT_EQ(read.peak_growth(), rows.peak_growth());
  EXPECT_NEAR(read.peak_growth(), 2e-3, 1e-12);
  TipGrowth bad(1e-3, 1e-9);
  EXPECT_THROW(bad.add_table(metrics_header() + "0.1,x\n"), std::runtime_error);
  EXPECT_THROW(bad.add_table("step,kinetic_energy\n1,2\n"), std::runtime_error);
}

}  // namespace
}  // namespace af::run
