#pragma once
// render/ may include core/ and its own headers only: never grains/, gas/, coupling/ or app/.
// No GL call outside src/render/.
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/field2d.hpp"
#include "render/layout.hpp"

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
  // A radial cell: axes centred on its hole, what lies outside the rim drawn as background, the
  // hole and the rim as circles (render/frame_decor.hpp's paint_disk).
  std::optional<PlotDisk> disk;
};

// Milliseconds spent in the last write(), both frame kinds together.
struct FrameTiming {
  double draw_ms = 0.0;      // GL passes, up to glFinish
  double readback_ms = 0.0;  // glReadPixels and the row flip into the frame
  double decorate_ms = 0.0;  // axes, text and colour bar (CPU)
  double png_ms = 0.0;       // encoding and writing the PNGs
};

// Writes RUN/frames/density_NNNNN.png and RUN/frames/pressure_NNNNN.png (the latter only when
// pressure_norm is given), NNNNN = output index. Files are written to a temporary name and
// renamed. The constructor makes the OSMesa context and throws std::runtime_error with a
// clear message when it cannot.
//
// Frames: inlet (y = 0) along the top edge of the plot, y growing downward. Density, as
// rho_s / rho_s0: white = empty, black = a pixel fully covered by grain (rho_s = 2/3, i.e.
// 1.59 rho_s0 at rho_s0 = 0.42), the initial packing a mid grey. Grains are drawn at frame
// resolution (each pixel's area coverage), so a gap one grain wide stays visible. With
// density_from_grid but no solid_fraction given, the grains are drawn. One thread at a time per
// FrameSeries; LP_NUM_THREADS is read by llvmpipe once per process, so the first FrameSeries's
// `threads` holds for the process. Each PNG records its layout in tEXt chunks ("aerofrac:plot",
// ...), which make_montage reads.
class FrameSeries {
 public:
  FrameSeries(const RenderDef& def, std::filesystem::path frames_dir);
  ~FrameSeries();
  FrameSeries(const FrameSeries&) = delete;
  FrameSeries& operator=(const FrameSeries&) = delete;

  // Throws std::invalid_argument for a bad FrameInput (non-positive cell, spans of different
  // lengths) and std::runtime_error for GL or file errors.
  void write(int output_index, const FrameInput& in);

  const FrameTiming& last_timing() const;
  std::string renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core...)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// FRAMES_DIR/KIND_NNNNN.png, KIND "density" or "pressure".
std::filesystem::path frame_path(const std::filesystem::path& frames_dir, std::string_view kind,
                                 int output_index);

// What encode_movies_checked did, and the exit code a command reports for it.
struct MovieOutcome {
  int movies = 0;          // movies written
  int stop_signal = 0;     // SIGINT or SIGTERM that stopped the encoding, else 0
  bool bad_input = false;  // frames (named in the message) or the frame rate refused
  bool failed = false;     // ffmpeg missing or failed, or a movie could not be written
  // 128 + the signal, 2 for bad frames, 1 for a failure or no movie at all, else 0: as `run`.
  int exit_code() const;
};

// Encodes RUN/frames/{density,pressure}_*.png into RUN/density.mp4 and RUN/pressure.mp4 with
// ffmpeg (H.264, yuv420p). Never throws for a missing ffmpeg, bad frames or a failed encoding:
// the message goes to `log`.
//
// Each series is checked before ffmpeg sees it: names KIND_NNNNN.png numbered 0, 1, 2, ...
// without gaps, each a readable PNG of the first one's size; otherwise nothing of that run is
// encoded and the message names the file. Then both targets: a NAME.mp4 that exists and is not a
// regular file is refused (bad_input), a stale NAME.mp4.tmp or NAME.mp4.progress (which ffmpeg
// would open following links) is removed. ffmpeg is looked up on PATH; each movie is written to
// NAME.mp4.tmp and renamed once ffmpeg exited 0 having encoded every frame. SIGINT or SIGTERM
// while encoding stops ffmpeg, removes the temporary movie and returns (stop_signal set); a
// previously installed handler of that signal (the run loop's) is called too. An empty series
// (no pressure frames in a run without gas) is skipped with a note.
MovieOutcome encode_movies_checked(const std::filesystem::path& run_dir, double fps,
                                   std::ostream& log);
// The stop_signal of the last encode_movies* call of this process, or 0: for a caller that only
// gets encode_movies' bool (the run loop), so that its command can still exit 128 + the signal.
int last_movie_stop_signal();
// True when at least one movie was made and nothing failed.
bool encode_movies(const std::filesystem::path& run_dir, double fps, std::ostream& log);
bool encode_movies(const std::filesystem::path& run_dir, double fps);  // log = std::cerr

}  // namespace af::render
