#pragma once
// The two colour scales of the frames, shared by the GL pass (as 256 x 1 textures), the colour
// bars and the tests, so that all three agree to the last bit.
#include <array>

#include "render/image.hpp"

namespace af::render {

enum class Scale {
  pressure,  // (P - P0) / P_I in [0, 1] through viridis: perceptually uniform, high = yellow
  density,   // rho_s / rho_s0 from white (empty) to black (solid), see density_top
};

// rho_s / rho_s0 drawn black: that of a pixel fully covered by grain, rho_s = 2/3 (a disk
// column's solid fraction). Then a splat's coverage is the colour coordinate itself, no pixel
// of a packing clips, and the initial packing (area fraction 1.5 rho_s0) sits at a mid grey:
// 1 - 1.5 rho_s0 = 0.37 of white at rho_s0 = 0.42. rho_s_max = 0.60 is 0.9 of the way to black.
inline double density_top(double rho_s0) {
  return 2.0 / (3.0 * rho_s0);
}

using ColourTable = std::array<Rgb, 256>;
const ColourTable& colour_table(Scale s);

// Colour of a scale coordinate v in [0, 1] (clamped), by linear interpolation in the table,
// as the GL pass does with a linearly filtered table.
Rgb scale_colour(Scale s, double v);
// viridis(t) for t in [0, 1] (clamped).
inline Rgb viridis(double t) {
  return scale_colour(Scale::pressure, t);
}

}  // namespace af::render
