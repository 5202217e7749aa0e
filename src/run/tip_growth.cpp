#include "run/tip_growth.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "io/csv.hpp"

namespace af::run {

void TipGrowth::add(double t, double tip_y) {
  t_.push_back(t), y_.push_back(tip_y);
  const double then = t - window_ + slack_;
  while (base_ + 1 < t_.size() && t_[base_ + 1] <= then) ++base_;
  if (window_ > 0.0 && t_[base_] <= then) {
    last_ = tip_y - y_[base_];
    peak_ = std::max(peak_, last_);
  }
}

void TipGrowth::add_table(const std::string& csv_text, const std::string& tip) {
  std::istringstream in(csv_text);
  std::string line;
  if (!std::getline(in, line)) return;
  const std::vector<std::string> head = split_csv_line(line);
  const int ct = csv_column(head, "t"), cy = csv_column(head, tip);
  if (ct < 0 || cy < 0)
    throw std::runtime_error("the metrics table has no t or " + tip + " column");
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv_line(line);
    double t = 0.0, y = 0.0;
    if (static_cast<int>(f.size()) <= std::max(ct, cy) || !parse_csv_number(f[ct], &t) ||
        !parse_csv_number(f[cy], &y))
      throw std::runtime_error("the metrics table's row " + std::to_string(row) +
                               " has no readable t and " + tip);
    add(t, y);
  }
}

}  // namespace af::run
