#pragma once
// The GL side of the renderer: an OSMesa (llvmpipe) core-profile context and the two passes
// that fill a plot area. Every GL call of the program is in gl_renderer.cpp.
//
// llvmpipe reads LP_NUM_THREADS once per process, when the first context is made (OSMesa
// keeps one screen for the process), so the first GlRenderer's thread count holds for all.
#include <memory>
#include <string>

#include "core/field2d.hpp"
#include "render/colormap.hpp"
#include "render/frame_series.hpp"
#include "render/image.hpp"

namespace af::render {

class GlRenderer {
 public:
  // Sets LP_NUM_THREADS (threads >= 1), asks OSMesa for a 3.3 core profile, falls back to its
  // default context (with a note on stderr) and throws std::runtime_error, saying why, when no
  // context offers OpenGL 3.3 or the shaders do not build.
  explicit GlRenderer(int threads);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Density from the grains: each grain's area coverage of each pixel, summed, through the
  // grey scale (0 white, full cover black, i.e. rho_s / rho_s0 over density_top). Plot area
  // w x h px.
  void draw_grains(const GrainsView& grains, double width_m, double length_m, int w, int h);
  // A cell-centred field (row 0 at the inlet) times `factor`, bilinearly smoothed, through the
  // scale's colour table (clamped to [0, 1]).
  void draw_field(const Field2D& field, Scale s, double factor, int w, int h);
  // The last draw into dst with its top-left corner at (x, y), rows flipped to top-first.
  void read_into(Image& dst, int x, int y);

  std::string renderer() const;  // GL_RENDERER and GL_VERSION, for logs

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace af::render
