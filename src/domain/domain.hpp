#pragma once
// domain/ may include core/, grains/ (its wall primitives) and gas/ (its face table); grains/
// and gas/ still know nothing of each other, nor of the shape: the domain gives each what it
// reads.
//
// The geometry of a scene as data: the shape resolved once into the grains' walls (a list of
// primitives), the gas grid's face table (interior, wall, inlet, outlet; cells outside the
// domain masked), the distance from the source, and the area the packing fills. The channel is
// the paper's cell: inlet along y = 0, outlet net at y = L, sides sealed. The radial cell is
// the group's other experiment (Johnsen et al., Phys. Rev. E 74, 011301, 2006): a disk of
// radius R with gas injected through a hole of radius r_h at its centre, its rim an open net
// or a closed wall. On the Cartesian gas grid a circle is a staircase: a cell belongs to the
// domain when its centre does.
#include <functional>
#include <string>

#include "gas/gas_grid.hpp"
#include "grains/walls.hpp"

namespace af {

enum class DomainShape { channel, radial };

struct Domain {
  DomainShape shape = DomainShape::channel;
  Walls walls;  // the grains' walls; walls.width x walls.length is the bounding box
  // Channel: the ends' gas boundaries (a sealed end is a wall). Radial: the rim's (an open net
  // or a closed wall); the hole is always the inlet.
  bool inlet_open = true, outlet_open = true;
  // Radial: the hole's centre and radius, and the rim's radius (m).
  double cx = 0.0, cy = 0.0, hole_radius = 0.0, outer_radius = 0.0;
  // Radial: the gas's open faces hold their boundary value at the circle's distance from the
  // cell's centre along the face's normal (FaceTable's x_gap, y_gap) instead of half a cell.
  bool boundary_at_distance = false;

  // m: from the source to (x, y) in the domain's own coordinate: y in the channel (from the
  // inlet), the distance from the hole's edge in the radial cell.
  double distance_from_source(double x, double y) const;
  // m^2: the area grains fill (the channel W L; the annulus pi (R^2 - r_h^2)).
  double area() const;
};

// The channel of width W and length L.
Domain channel_domain(double width, double length, bool inlet_open, bool outlet_open);
// The radial cell: rim radius R, hole radius r_h > 0, centred in a box of 2R x 2R.
Domain radial_domain(double outer_radius, double hole_radius, bool rim_open);

// The domain on an nx x ny gas grid over its bounding box: a cell is the domain's when its
// centre is; built where the grid is allocated (after the preflight has weighed its size).
FaceTable face_table(const Domain& d, int nx, int ny);
// The radial domain's open faces at the circles' own distance (Domain::boundary_at_distance):
// each open face's gap from its cell's centre to the hole or the rim along the face's normal,
// clamped to [h / 4, h]; other faces keep half a cell.
void set_circle_gaps(FaceTable& t, const Domain& d, double dx, double dy);
// Any domain's table on an nx x ny grid from two answers: whether cell (i, j) is the domain's,
// and what an outside cell (i, j) is (FaceKind::inlet, outlet or wall; the cell may lie off the
// grid: i or j out of range). A face between two domain cells is interior, between two outside
// cells a wall, else what the outside cell is. A third geometry is these two functions and its
// walls (tests/physics/test_domain.cpp builds a channel with an obstacle this way).
FaceTable make_face_table(int nx, int ny, const std::function<bool(int, int)>& inside,
                          const std::function<FaceKind(int, int)>& outside_kind);
// m^2: the area of the table's domain cells, for the staircase's error.
double cell_area(const Domain& d, const FaceTable& t);

}  // namespace af
