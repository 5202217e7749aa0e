#pragma once
// analysis/ may include core/ and its own headers only.
//
// The pattern of a radial run in its own coordinate, the distance from the injection hole
// (issue P, item 3): the invaded region is the low-density region (solid fraction below a
// threshold) connected to the hole, as the channel's is connected to its inlet row. From it:
// the tip radius R_t (the most advanced finger, measured from the hole's edge), the number of
// fingers and their width on circles of growing radius, the outer radius of the compacted
// annulus ahead of the pattern, and the pattern's fractal dimension by box counting and by
// mass-radius. Johnsen et al. (2006) report the last from their experiments.
#include <cstdint>
#include <vector>

#include "core/field2d.hpp"

namespace af::analysis {

// Where the hole is and how far the domain reaches (m).
struct RadialFrame {
  double cx = 0.0, cy = 0.0;
  double hole_radius = 0.0, outer_radius = 0.0;
  double r(const Field2D& f, int i, int j) const;  // the cell centre's distance from (cx, cy)
};

struct RadialRegion {
  std::vector<std::uint8_t> in;  // per cell, row-major as the field: 1 in the invaded region
  std::size_t cells = 0;
  double tip_radius = 0.0;  // m, R_t: the farthest cell centre's r minus the hole radius
};

// Flood fill (4-connected) over the domain's cells with solid_fraction < threshold, from those
// within a cell diagonal of the hole's edge. Cells outside the domain (r <= r_h or r >= R)
// never count.
RadialRegion hole_region(const Field2D& solid_fraction, const RadialFrame& frame, double threshold);

// The fingers the circle of radius r crosses: the runs of the region along it, sampled every
// quarter cell; their number and mean width (m, arc length). A circle inside the region all
// round is one run of width 2 pi r and count 0 fingers (no gap between fingers).
struct CircleCrossing {
  double count = 0.0;
  double width = 0.0;
};
CircleCrossing fingers_on_circle(const RadialRegion& region, const Field2D& field,
                                 const RadialFrame& frame, double r);

// The outer radius (m) of the compacted annulus: scanning out from the pattern's tip in rings
// one cell wide, the outer edge of the last ring before the first whose mean solid fraction is
// not over `compacted` (a value above the packing's rho_s0); the tip's radius when the ring
// ahead of it is not compacted.
double compacted_radius(const Field2D& solid_fraction, const RadialFrame& frame,
                        const RadialRegion& region, double compacted);

// A fractal dimension and the points it was fitted on.
struct Dimension {
  double value = 0.0;
  double stderr_ = 0.0;
  int points = 0;
};
// Box counting on a binary image (nx x ny, row-major): boxes of `sizes` cells (each at least
// 1), the count of boxes holding any set cell; the slope of log N against log (1 / size).
Dimension box_counting(const std::vector<std::uint8_t>& set, int nx, int ny,
                       const std::vector<int>& sizes);
// Mass-radius about (ci, cj) in cells: M(r) the set cells within r, over the radii given (in
// cells); the slope of log M against log r.
Dimension mass_radius(const std::vector<std::uint8_t>& set, int nx, int ny, double ci, double cj,
                      const std::vector<double>& radii);

// What a radial run's metrics table reports of one state (run/metrics_row.hpp's radial columns),
// from the solid fraction on the gas grid: the region under `threshold` connected to the hole
// (the channel's 0.5 rho_s0), the fingers on circles through its outer half (their mean count
// and width, as the channel counts them on the rows of its outer half), the compacted annulus
// (rings over `compacted`), and both dimensions of the pattern, the region with the hole: boxes
// of 1, 2, 4, ... cells up to an eighth of its radius and eight radii from the larger of the
// hole and two cells out to its tip. Before the region is four cells deep everything but R_t,
// the area and the annulus is NaN; box counting needs three sizes (a pattern 32 cells in
// radius), mass-radius a range of 2 in radius, the fingers' width a circle with fingers (a
// compact pattern has none: count 0).
struct RadialMeasures {
  double tip_radius = 0.0;                           // m, R_t from the hole's edge
  double invaded_area = 0.0;                         // m^2, the region's cells
  double finger_count = 0.0;                         // 1, on circles through the outer half
  double finger_width = 0.0;                         // m, arc length
  double compacted_radius = 0.0;                     // m, from the centre
  double dimension_box = 0.0, dimension_mass = 0.0;  // 1
};
RadialMeasures measure_radial(const Field2D& solid_fraction, const RadialFrame& frame,
                              double threshold, double compacted);

}  // namespace af::analysis
