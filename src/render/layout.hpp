#pragma once
// Where everything goes in a frame. Pure arithmetic, no font or GL: the renderer, the montage
// (which crops the plot area back out of written frames) and the tests all use it.
//
// Orientation, the same in frames and montages: x runs left to right; the inlet (y = 0) is at
// the TOP edge of the plot and y, the distance from the inlet, grows downward, as fingers grow
// down from the inlet in the paper's snapshots.
#include <string>
#include <vector>

#include "render/image.hpp"

namespace af::render {

// A radial cell in the plot (m, in the cell's coordinates: x from the plot's left edge, y from
// its top): its centre, its injection hole's radius and its rim's.
struct PlotDisk {
  double cx = 0.0, cy = 0.0, hole_radius = 0.0, outer_radius = 0.0;
};

struct FrameLayout {
  int width = 0, height = 0;  // frame (px), both even
  int font_px = 0;            // tick labels and colour-bar numbers
  int label_px = 0;           // axis labels, colour-bar label, time
  int line_px = 0;            // axes, ticks and box lines
  int tick_px = 0;            // tick length, outward
  int gap_px = 0;             // between a tick and its label
  int margin_px = 0;          // outer margin
  Rect plot;                  // the cell, W x L, exactly (boxes are drawn outside it)
  Rect bar;                   // colour bar gradient, value 0 at its bottom
  std::vector<double> x_ticks_cm, y_ticks_cm;
  double x_step_cm = 1.0, y_step_cm = 1.0;
  // The coordinates at the plot's left and top edges: 0 for the channel (x from its side, y from
  // the inlet); a radial cell's axes are centred on the hole, -W/2 and -L/2.
  bool centred = false;
  double x0_cm = 0.0, y0_cm = 0.0;
};

// Throws std::invalid_argument for a non-positive cell or a frame too small to hold a plot.
// long_side_px is rounded up to even and is the frame's longer side. centred: the axes' 0 at
// the plot's centre.
FrameLayout frame_layout(double width_m, double length_m, int long_side_px, bool centred = false);

// 0, step, 2 step, ... <= extent with step in {1, 2, 2.5, 5} x 10^k, at most max_ticks of them.
std::vector<double> nice_ticks(double extent, int max_ticks, double* step = nullptr);
// -n step, ..., 0, ..., n step within [-half, half], step as nice_ticks' over half.
std::vector<double> centred_ticks(double half, int max_ticks, double* step = nullptr);
// A tick value with as many decimals as the step needs ("0", "2.5", "0.2").
std::string tick_text(double value, double step);
// "t = 12.5 ms", "t = 0.25 ms", "t = 1.500 s".
std::string time_text(double t_s);
// The same for a set of times shown side by side (montage columns): one format for all, with
// the fewest decimals that show each of them exactly ("t = 5 ms", "t = 10 ms", "t = 2.5 ms"
// become 5.0, 10.0, 2.5).
std::vector<std::string> time_texts(const std::vector<double>& t_s);
// "P_{I} = 200 kPa" (markup for Font).
std::string injection_text(double pa);

}  // namespace af::render
