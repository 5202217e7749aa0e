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

// For each run: P_I and the output interval from RUN/scene.toml (gas.injection_pressure, Pa,
// run.output_interval, s; else the frames' own record of P_I and their median spacing), the
// frame times from RUN/metrics.csv (column t, in s, one row per output index 0, 1, 2, ...; else
// the times the frames record), then RUN/frames/KIND_NNNNN.png. kind is "density" or
// "pressure". Each column shows, for each run, the frame nearest its time; a time with no frame
// within half an output interval (past the end of the run, before its start, or in a gap) is
// refused, as are two times that would show one frame. Every label is the time of the frame
// shown (a note on stderr when it is not the time asked for); the times shown, top row, go to
// *shown if given. No times: five frames of the first run evenly spread up to the end of the
// shortest. Writes out_png (via a temporary name; its tEXt "aerofrac:panels" lists the panel
// rectangles "x y w h;...", row-major from the top left, and "aerofrac:rows" the runs top to
// bottom). Returns false with a message in *error (if given) when an input is missing, a time
// is refused or the runs do not share one cell size.
bool make_montage(const std::vector<std::filesystem::path>& runs, const std::vector<double>& times,
                  const std::string& kind, const std::filesystem::path& out_png, std::string* error,
                  const MontageDef& def = {}, std::vector<double>* shown = nullptr);

}  // namespace af::render
