#pragma once
// Axes, ticks, colour bars and titles, drawn on the CPU around a plot area that is already in
// the image. Shared by the frames and the montage, so both read the same.
#include <string>
#include <vector>

#include "render/colormap.hpp"
#include "render/font.hpp"
#include "render/image.hpp"
#include "render/layout.hpp"

namespace af::render {

struct AxisStyle {
  int font_px = 12, label_px = 13, line_px = 1, tick_px = 5, gap_px = 3;
};
AxisStyle axis_style(const FrameLayout& l);

// The colour bar's label, with Font markup.
std::string scale_label(Scale s);
// Values that get a tick on a colour bar running from 0 to top (the value drawn at the
// scale's end: 1 for pressure, density_top(rho_s0) for density), and their step.
std::vector<double> scale_ticks(double top, double* step);

// Ticks below `plot` (x from origin_cm at its left edge to origin_cm + extent_cm at its right),
// labels if asked. label_far_end = false leaves the tick at the right edge unlabelled, where a
// neighbouring panel's "0" would collide with it.
void draw_x_ticks(Image& img, Font& font, Rect plot, double extent_cm,
                  const std::vector<double>& ticks, double step, const AxisStyle& st, bool labels,
                  bool label_far_end = true, double origin_cm = 0.0);
// Ticks left of `plot`, origin_cm (0: the inlet) at its top edge, origin_cm + extent_cm at its
// bottom.
void draw_y_ticks(Image& img, Font& font, Rect plot, double extent_cm,
                  const std::vector<double>& ticks, double step, const AxisStyle& st, bool labels,
                  bool label_far_end = true, double origin_cm = 0.0);
// What a colour bar shows: the scale's colours from 0 at the bottom to `top`, under `label`.
struct BarScale {
  Scale scale = Scale::pressure;
  double top = 1.0;
  std::string label;  // Font markup
};
// Pressure: (P - P0) / P_I from 0 to 1. Density drawn from the gas grid's rho_s: rho_s / rho_s0
// up to density_top(rho_s0). Density drawn from the grains: the share of each pixel the grains'
// disks cover, 0 to 1; that is what the grey of such a frame is, not the model's averaged rho_s,
// so the bar says so.
BarScale bar_scale(Scale s, bool from_grains, double rho_s0);
// Gradient, box, ticks and numbers to the right; the label is centred on x = label_cx.
void draw_colour_bar(Image& img, Font& font, Rect bar, const BarScale& b, const AxisStyle& st,
                     int label_cx);

// A radial cell in the plot (m, in the cell's coordinates; y from the plot's top edge): what is
// outside its rim is not the model's and is painted k_outside, the injection hole `hole` (the
// pressure frame's P_I; the density frame's empty white), and both circles drawn in black,
// line_px wide and antialiased.
inline constexpr Rgb k_outside{232, 226, 212};  // in neither colour map: not grains, not gas
void paint_disk(Image& img, Rect plot, double width_m, double length_m, const PlotDisk& d, Rgb hole,
                int line_px);

// Everything but the plot's pixels: box, ticks, axis labels, colour bar, time and P_I.
void decorate_frame(Image& frame, Font& font, const FrameLayout& l, const BarScale& b,
                    double width_m, double length_m, double time_s, double injection_pressure);

}  // namespace af::render
