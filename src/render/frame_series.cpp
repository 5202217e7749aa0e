#include "render/frame_series.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "render/colormap.hpp"
#include "render/font.hpp"
#include "render/frame_decor.hpp"
#include "render/gl_renderer.hpp"
#include "render/layout.hpp"
#include "render/png_io.hpp"

namespace af::render {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

std::string fmt_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void check_input(const FrameInput& in) {
  if (!(in.width_m > 0.0) || !(in.length_m > 0.0))
    throw std::invalid_argument("FrameSeries::write: the cell needs a positive width and length");
  if (!(in.rho_s0 > 0.0))
    throw std::invalid_argument("FrameSeries::write: rho_s0 must be positive");
  const auto n = in.grains.x.size();
  if (in.grains.y.size() != n || in.grains.radius.size() != n)
    throw std::invalid_argument("FrameSeries::write: grains x, y and radius differ in length");
}

}  // namespace

std::filesystem::path frame_path(const std::filesystem::path& frames_dir, std::string_view kind,
                                 int output_index) {
  char name[64];
  std::snprintf(name, sizeof name, "%.*s_%05d.png", static_cast<int>(kind.size()), kind.data(),
                output_index);
  return frames_dir / name;
}

struct FrameSeries::Impl {
  RenderDef def;
  std::filesystem::path dir;
  GlRenderer gl;
  Font font;
  FrameTiming timing;

  Impl(const RenderDef& d, std::filesystem::path frames_dir)
      : def(d), dir(std::move(frames_dir)), gl(d.threads), font(default_font_path()) {}

  // One frame: GL into the plot area, read back, decorate on the CPU, write the PNG.
  void one(int index, const FrameInput& in, Scale s, const FrameLayout& l) {
    Image frame(l.width, l.height, k_white);
    auto t = Clock::now();
    const bool grid = s == Scale::density && def.density_from_grid && in.solid_fraction;
    if (s == Scale::pressure)
      gl.draw_field(*in.pressure_norm, Scale::pressure, 1.0, l.plot.w, l.plot.h);
    else if (grid)
      gl.draw_field(*in.solid_fraction, Scale::density, 1.5, l.plot.w, l.plot.h);  // 1/(2/3)
    else
      gl.draw_grains(in.grains, in.width_m, in.length_m, l.plot.w, l.plot.h);
    timing.draw_ms += ms_since(t);
    gl.read_into(frame, l.plot.x, l.plot.y);
    timing.readback_ms += ms_since(t);
    if (in.disk)
      paint_disk(frame, l.plot, in.width_m, in.length_m, *in.disk,
                 s == Scale::pressure ? scale_colour(Scale::pressure, 1.0) : k_white, l.line_px);
    decorate_frame(frame, font, l, bar_scale(s, !grid, in.rho_s0), in.width_m, in.length_m,
                   in.time_s, in.injection_pressure);
    timing.decorate_ms += ms_since(t);

    const char* kind = s == Scale::pressure ? "pressure" : "density";
    const Rect& p = l.plot;
    const PngText text = {
        {"Software", "aerofrac"},
        {"aerofrac:kind", kind},
        {"aerofrac:output_index", std::to_string(index)},
        {"aerofrac:time_s", fmt_g(in.time_s)},
        {"aerofrac:cell_m", fmt_g(in.width_m) + " " + fmt_g(in.length_m)},
        {"aerofrac:plot", std::to_string(p.x) + " " + std::to_string(p.y) + " " +
                              std::to_string(p.w) + " " + std::to_string(p.h)},
        {"aerofrac:inlet", in.disk ? "centre" : "top"},
        {"aerofrac:injection_pressure_pa", fmt_g(in.injection_pressure)},
        {"aerofrac:rho_s0", fmt_g(in.rho_s0)},
        {"aerofrac:density_source", s == Scale::pressure ? ""
                                    : grid               ? "grid"
                                                         : "grains"},
    };
    write_png(frame_path(dir, kind, index), frame, text);
    timing.png_ms += ms_since(t);
  }
};

FrameSeries::FrameSeries(const RenderDef& def, std::filesystem::path frames_dir) {
  std::filesystem::create_directories(frames_dir);
  impl_ = std::make_unique<Impl>(def, std::move(frames_dir));
}

FrameSeries::~FrameSeries() = default;

void FrameSeries::write(int output_index, const FrameInput& in) {
  if (output_index < 0) throw std::invalid_argument("FrameSeries::write: negative output index");
  check_input(in);
  impl_->timing = {};
  const FrameLayout l =
      frame_layout(in.width_m, in.length_m, impl_->def.long_side_px, in.disk.has_value());
  impl_->one(output_index, in, Scale::density, l);
  if (in.pressure_norm) impl_->one(output_index, in, Scale::pressure, l);
}

const FrameTiming& FrameSeries::last_timing() const {
  return impl_->timing;
}

std::string FrameSeries::renderer() const {
  return impl_->gl.renderer();
}

}  // namespace af::render
