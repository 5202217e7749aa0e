#include "render/layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace af::render {
namespace {

int px(double v) {
  return static_cast<int>(std::lround(v));
}

int decimals_for(double step) {
  for (int d = 0; d < 4; ++d) {
    const double s = step * std::pow(10.0, d);
    if (std::abs(s - std::round(s)) < 1e-6 * std::max(1.0, s)) return d;
  }
  return 4;
}

// A budget for a tick label's width in DejaVu Sans: digits are 0.64 em; a point or minus
// counts as a digit, which overestimates a little.
int label_width(const std::vector<double>& ticks, double step, int font_px) {
  std::size_t n = 1;
  for (double t : ticks) n = std::max(n, tick_text(t, step).size());
  return px(0.64 * font_px * n);
}

}  // namespace

std::vector<double> nice_ticks(double extent, int max_ticks, double* step_out) {
  std::vector<double> ticks;
  if (!(extent > 0.0)) return ticks;
  const double mantissas[] = {1.0, 2.0, 2.5, 5.0};
  double step = 0.0;
  for (int e = static_cast<int>(std::floor(std::log10(extent))) - 2; step == 0.0; ++e) {
    for (double m : mantissas) {
      const double s = m * std::pow(10.0, e);
      if (std::floor(extent / s + 1e-9) + 1 <= max_ticks) {
        step = s;
        break;
      }
    }
  }
  for (int k = 0; k * step <= extent * (1.0 + 1e-9); ++k) ticks.push_back(k * step);
  if (step_out) *step_out = step;
  return ticks;
}

std::string tick_text(double value, double step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals_for(step), value);
  return buf;
}

std::string time_text(double t_s) {
  char buf[48];
  const double ms = t_s * 1e3;
  if (ms < 10.0)
    std::snprintf(buf, sizeof buf, "t = %.2f ms", ms);
  else if (ms < 1000.0)
    std::snprintf(buf, sizeof buf, "t = %.1f ms", ms);
  else
    std::snprintf(buf, sizeof buf, "t = %.3f s", t_s);
  return buf;
}

std::vector<std::string> time_texts(const std::vector<double>& t_s) {
  double t_max = 0.0;
  for (double t : t_s) t_max = std::max(t_max, t);
  const bool seconds = t_max >= 1.0;
  // A frame's time is a whole number of steps, a few microseconds off the output grid's round
  // value (0.499997 ms for 0.5 ms): digits below 0.1 us (0.1 ms in seconds) are not shown.
  int decimals = 0;
  for (double t : t_s) {
    const double v = seconds ? t : t * 1e3;
    while (decimals < 3 &&
           std::abs(v - std::round(v * std::pow(10.0, decimals)) / std::pow(10.0, decimals)) > 1e-4)
      ++decimals;
  }
  std::vector<std::string> out;
  for (double t : t_s) {
    char buf[48];
    std::snprintf(buf, sizeof buf, seconds ? "t = %.*f s" : "t = %.*f ms", decimals,
                  seconds ? t : t * 1e3);
    out.push_back(buf);
  }
  return out;
}

std::string injection_text(double pa) {
  char buf[48];
  const double kpa = pa / 1e3;
  if (std::abs(kpa - std::round(kpa)) < 1e-6)
    std::snprintf(buf, sizeof buf, "P_{I} = %.0f kPa", kpa);
  else
    std::snprintf(buf, sizeof buf, "P_{I} = %.1f kPa", kpa);
  return buf;
}

std::vector<double> centred_ticks(double half, int max_ticks, double* step) {
  const std::vector<double> up = nice_ticks(half, std::max(2, (max_ticks + 1) / 2), step);
  std::vector<double> out;
  for (auto it = up.rbegin(); it != up.rend(); ++it)
    if (*it > 0.0) out.push_back(-*it);
  out.insert(out.end(), up.begin(), up.end());
  return out;
}

FrameLayout frame_layout(double width_m, double length_m, int long_side_px, bool centred) {
  if (!(width_m > 0.0) || !(length_m > 0.0))
    throw std::invalid_argument("frame_layout: the cell must have a positive width and length");
  FrameLayout l;
  const int s = (std::max(long_side_px, 2) + 1) / 2 * 2;
  const double f = std::max(9.0, std::round(0.02 * s));
  l.font_px = px(f);
  l.label_px = px(1.1 * f);
  l.line_px = std::max(1, px(s / 500.0));
  l.tick_px = px(0.45 * f);
  l.gap_px = std::max(2, px(0.3 * f));
  l.margin_px = px(0.5 * f);
  l.centred = centred;
  if (centred) {
    l.x_ticks_cm = centred_ticks(width_m * 50.0, 8, &l.x_step_cm);
    l.y_ticks_cm = centred_ticks(length_m * 50.0, 8, &l.y_step_cm);
    l.x0_cm = -width_m * 50.0, l.y0_cm = -length_m * 50.0;
  } else {
    l.x_ticks_cm = nice_ticks(width_m * 100.0, 8, &l.x_step_cm);
    l.y_ticks_cm = nice_ticks(length_m * 100.0, 8, &l.y_step_cm);
  }

  // Margins from the text they hold: rotated labels take a line height (cap + descender is
  // about 0.97 em in DejaVu Sans; 1.2 em leaves air), horizontal tick labels their width.
  const int text_line = px(1.2 * l.label_px);
  const int axis_out = l.line_px + l.tick_px + l.gap_px;
  const int left = l.margin_px + text_line + l.gap_px +
                   label_width(l.y_ticks_cm, l.y_step_cm, l.font_px) + axis_out;
  const int bar_w = l.font_px;
  const int right = l.line_px + l.font_px + bar_w + axis_out + px(0.64 * f * 3) + 2 * l.gap_px +
                    text_line + l.margin_px;
  const int top = l.margin_px + text_line + l.gap_px + l.line_px;
  const int bottom = axis_out + px(1.0 * f) + 2 * l.gap_px + text_line + l.margin_px;

  // The long side is exactly s; the other follows the cell's aspect ratio, padded to even.
  int plot_w = s - left - right;
  int plot_h = px(plot_w * length_m / width_m);
  if (top + plot_h + bottom > s) {
    plot_h = s - top - bottom;
    plot_w = px(plot_h * width_m / length_m);
  }
  if (plot_w < 8 || plot_h < 8)
    throw std::invalid_argument(
        "frame_layout: at " + std::to_string(long_side_px) + " px on the long side the plot of " +
        "this cell would be " + std::to_string(plot_w) + " x " + std::to_string(plot_h) +
        " px (at least 8 x 8 needed; the axes, labels and colour bar take about 160 px, and " +
        "256 px or more reads well)");
  l.width = left + plot_w + right;
  l.height = top + plot_h + bottom;
  l.width += l.width % 2;
  l.height += l.height % 2;
  l.plot = {left, top, plot_w, plot_h};
  l.bar = {l.plot.right() + l.line_px + l.font_px, top, bar_w, plot_h};
  return l;
}

}  // namespace af::render
