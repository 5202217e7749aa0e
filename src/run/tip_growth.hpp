#pragma once
// run.tip_stall_fraction: how far the finger tip Y_t grew over the last stall window
// (run.stop_after_tip_stall), against the most it grew over any window before. At the paper's
// size the tips go on creeping long after the pattern has frozen (at 100 kPa, 0.3 mm a ms at
// 20 ms against 5 mm a ms at its fastest): the grain-diameter rule never fires there, and the
// run goes on to its run.end_time ceiling with nothing new to see. A rule relative to the
// tip's own growth ends it once only that creep is left.
//
// The history is the metrics table itself (every row's t and Y_t), so a resumed run, which
// rebuilds it from the checkpoint's table, stops where the uninterrupted one does.
#include <cstddef>
#include <string>
#include <vector>

namespace af::run {

class TipGrowth {
 public:
  // window: run.stop_after_tip_stall (s); slack: half a step (row times sit on whole steps,
  // within dt / 2 of the times asked for).
  TipGrowth(double window, double slack) : window_(window), slack_(slack) {}

  // One metrics row, in time order.
  void add(double t, double tip_y);
  // Every row of a metrics table (its header names the columns t and `tip`: tip_y, or a
  // radial table's tip_radius). Throws std::runtime_error on a table without them or with a
  // bad number.
  void add_table(const std::string& csv_text, const std::string& tip = "tip_y");

  // Y_t now minus Y_t one window ago (the last row at or before then); negative before a whole
  // window has passed.
  double last_growth() const { return last_; }
  // The largest last_growth() at any row so far.
  double peak_growth() const { return peak_; }
  // Whether the last window's growth is below `fraction` of the peak (never before a whole
  // window, nor while the tip has not grown at all).
  bool slowed(double fraction) const {
    return last_ >= 0.0 && peak_ > 0.0 && last_ < fraction * peak_;
  }

 private:
  double window_, slack_;
  std::vector<double> t_, y_;
  std::size_t base_ = 0;  // the row one window before the last (only moves forward)
  double last_ = -1.0, peak_ = 0.0;
};

}  // namespace af::run
