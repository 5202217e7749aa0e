#pragma once
// Montages like the paper's Figs. 2 and 3: one row per run (highest P_I on top), one column
// per requested time, shared axes and one colour bar. Built from the frames a run already
// wrote: the plot area is cropped out of each frame (its PNG records where) and shrunk.
#include <filesystem>
#include <string>
#include <vector>

namespace af::render {

struct MontageDef {
  int panel_px = 360;  // each panel's long side (px)
};

// For each run: P_I from RUN/scene.toml (gas.injection_pressure, Pa; else the frames' own
// record of it), the output index nearest each time from RUN/metrics.csv (column t, in s, one
// row per output index 0, 1, 2, ...; else the times the frames record), then
// RUN/frames/KIND_NNNNN.png. kind is "density" or "pressure". Writes out_png (via a temporary
// name; its tEXt "aerofrac:panels" lists the panel rectangles "x y w h;...", row-major from
// the top left, and "aerofrac:rows" the runs top to bottom). Returns false with a message in *error
// (if given) when an input is missing or the runs do not share one cell size; notes about times
// that had no close frame go to stderr.
bool make_montage(const std::vector<std::filesystem::path>& runs, const std::vector<double>& times,
                  const std::string& kind, const std::filesystem::path& out_png, std::string* error,
                  const MontageDef& def = {});

}  // namespace af::render
