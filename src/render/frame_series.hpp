#pragma once
// render/ may include core/ and its own headers only: never grains/, gas/, coupling/ or app/.
// No GL call outside src/render/.
#include <filesystem>
#include <memory>
#include <span>

#include "core/field2d.hpp"

namespace af::render {

// Rendering settings, SI or pixels. Filled from the scene's [render] section.
struct RenderDef {
  int long_side_px = 1024;         // frame size on the long side (px); rounded to even
  bool density_from_grid = false;  // density frame from the grid's rho_s instead of the grains
  int threads = 1;                 // llvmpipe threads (LP_NUM_THREADS follows --threads)
};

// Grain positions and radii (m), structure of arrays, grain i at (x[i], y[i]).
struct GrainsView {
  std::span<const double> x, y, radius;
};

// Everything one output time draws. The cell spans [0, width_m] x [0, length_m]; y = 0 is the
// inlet. Pointers may be null when the scene has no gas.
struct FrameInput {
  double width_m = 0.0;
  double length_m = 0.0;
  double time_s = 0.0;
  double rho_s0 = 0.42;             // initial solid fraction (sets the density colour scale)
  double injection_pressure = 0.0;  // P_I (Pa), for labels
  GrainsView grains;
  const Field2D* solid_fraction = nullptr;  // rho_s on the gas grid
  const Field2D* pressure_norm = nullptr;   // (P - P0) / P_I, nominally in [0, 1]
};

// Writes RUN/frames/density_NNNNN.png and RUN/frames/pressure_NNNNN.png (the latter only when
// pressure_norm is given), NNNNN = output index. Files are written to a temporary name and
// renamed. The constructor makes the OSMesa context and throws std::runtime_error with a
// clear message when it cannot.
class FrameSeries {
 public:
  FrameSeries(const RenderDef& def, std::filesystem::path frames_dir);
  ~FrameSeries();
  FrameSeries(const FrameSeries&) = delete;
  FrameSeries& operator=(const FrameSeries&) = delete;

  void write(int output_index, const FrameInput& in);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Encodes RUN/frames/{density,pressure}_*.png into RUN/density.mp4 and RUN/pressure.mp4 with
// ffmpeg (H.264, yuv420p). Returns false and prints a clear message when ffmpeg is missing or
// fails; never throws for that.
bool encode_movies(const std::filesystem::path& run_dir, double fps);

}  // namespace af::render
