#include "render/frame_decor.hpp"

#include <cmath>

namespace af::render {
namespace {

int px(double v) {
  return static_cast<int>(std::lround(v));
}

}  // namespace

AxisStyle axis_style(const FrameLayout& l) {
  return {l.font_px, l.label_px, l.line_px, l.tick_px, l.gap_px};
}

std::string scale_label(Scale s) {
  return s == Scale::pressure ? "(P \u2212 P_{0}) / P_{I}" : "\u03c1_{s} / \u03c1_{s0}";
}

std::vector<double> scale_ticks(double top, double* step) {
  return nice_ticks(top, 6, step);
}

void draw_x_ticks(Image& img, Font& font, Rect plot, double extent_cm,
                  const std::vector<double>& ticks, double step, const AxisStyle& st, bool labels,
                  bool label_far_end, double origin_cm) {
  const int y0 = plot.bottom() + st.line_px;
  for (double t : ticks) {
    const int x = plot.x + px((t - origin_cm) / extent_cm * plot.w);
    fill_rect(img, {x - st.line_px / 2, y0, st.line_px, st.tick_px}, k_black);
    const bool far_end = t - origin_cm >= extent_cm * (1.0 - 1e-9);
    if (labels && (label_far_end || !far_end))
      font.draw(img, tick_text(t, step), st.font_px, x, y0 + st.tick_px + st.gap_px, HAlign::centre,
                VAlign::top);
  }
}

void draw_y_ticks(Image& img, Font& font, Rect plot, double extent_cm,
                  const std::vector<double>& ticks, double step, const AxisStyle& st, bool labels,
                  bool label_far_end, double origin_cm) {
  const int x1 = plot.x - st.line_px;
  for (double t : ticks) {
    const int y = plot.y + px((t - origin_cm) / extent_cm * plot.h);
    fill_rect(img, {x1 - st.tick_px, y - st.line_px / 2, st.tick_px, st.line_px}, k_black);
    const bool far_end = t - origin_cm >= extent_cm * (1.0 - 1e-9);
    if (labels && (label_far_end || !far_end))
      font.draw(img, tick_text(t, step), st.font_px, x1 - st.tick_px - st.gap_px, y, HAlign::right,
                VAlign::centre);
  }
}

BarScale bar_scale(Scale s, bool from_grains, double rho_s0) {
  if (s == Scale::pressure) return {s, 1.0, scale_label(s)};
  if (from_grains) return {s, 1.0, "grain cover of a pixel"};
  return {s, density_top(rho_s0), scale_label(s)};
}

void draw_colour_bar(Image& img, Font& font, Rect bar, const BarScale& b, const AxisStyle& st,
                     int label_cx) {
  const Scale s = b.scale;
  const double top = b.top;
  // Value 0 at the bottom; each row shows the colour at its centre.
  for (int y = 0; y < bar.h; ++y) {
    const Rgb c = scale_colour(s, 1.0 - (y + 0.5) / bar.h);
    fill_rect(img, {bar.x, bar.y + y, bar.w, 1}, c);
  }
  frame_rect(img, bar, st.line_px, k_black);
  double step = 0.0;
  const int x0 = bar.right() + st.line_px;
  for (double t : scale_ticks(top, &step)) {
    const int y = bar.bottom() - px(t / top * bar.h);
    fill_rect(img, {x0, y - st.line_px / 2, st.tick_px, st.line_px}, k_black);
    font.draw(img, tick_text(t, step), st.font_px, x0 + st.tick_px + st.gap_px, y, HAlign::left,
              VAlign::centre);
  }
  font.draw_vertical(img, b.label, st.label_px, label_cx, bar.y + bar.h / 2);
}

void paint_disk(Image& img, Rect plot, double width_m, double length_m, const PlotDisk& d, Rgb hole,
                int line_px) {
  const double mx = width_m / plot.w, my = length_m / plot.h;  // m a pixel
  const double m_px = 0.5 * (mx + my);
  for (int py = 0; py < plot.h; ++py)
    for (int qx = 0; qx < plot.w; ++qx) {
      const double r = std::hypot((qx + 0.5) * mx - d.cx, (py + 0.5) * my - d.cy);
      const int x = plot.x + qx, y = plot.y + py;
      if (r > d.outer_radius)
        img.set(x, y, k_outside);
      else if (r < d.hole_radius)
        img.set(x, y, hole);
      // The circles: black within line_px / 2 of each radius, fading out over the next pixel.
      for (double ring : {d.hole_radius, d.outer_radius}) {
        const double cover = 0.5 * line_px + 1.0 - std::abs(r - ring) / m_px;
        if (cover > 0.0) blend(img, x, y, k_black, px(255.0 * std::min(1.0, cover)));
      }
    }
}

void decorate_frame(Image& frame, Font& font, const FrameLayout& l, const BarScale& b,
                    double width_m, double length_m, double time_s, double injection_pressure) {
  const AxisStyle st = axis_style(l);
  const Rect& p = l.plot;

  // Box and ticks; the inlet is the top edge.
  frame_rect(frame, p, l.line_px, k_black);
  draw_x_ticks(frame, font, p, width_m * 100.0, l.x_ticks_cm, l.x_step_cm, st, true, true, l.x0_cm);
  draw_y_ticks(frame, font, p, length_m * 100.0, l.y_ticks_cm, l.y_step_cm, st, true, true,
               l.y0_cm);

  // Axis labels: x centred under the plot, y turned and centred on it.
  font.draw(frame, "x (cm)", l.label_px, p.x + p.w / 2, l.height - l.margin_px, HAlign::centre,
            VAlign::bottom);
  const int text_line = px(1.2 * l.label_px);
  font.draw_vertical(frame, l.centred ? "y (cm)" : "distance from inlet (cm)", l.label_px,
                     l.margin_px + text_line / 2, p.y + p.h / 2);

  // Colour bar, its label against the right margin.
  draw_colour_bar(frame, font, l.bar, b, st, l.width - l.margin_px - text_line / 2);

  // Title line: simulated time on the left, the injection pressure on the right.
  const int title_y = p.y - l.line_px - l.gap_px;
  font.draw(frame, time_text(time_s), l.label_px, p.x, title_y, HAlign::left, VAlign::bottom);
  if (injection_pressure > 0.0)
    font.draw(frame, injection_text(injection_pressure), l.label_px, p.right(), title_y,
              HAlign::right, VAlign::bottom);
}

}  // namespace af::render
