#pragma once
// grains/ may include core/ only.
#include <cmath>
#include <vector>

namespace af {

// A circular wall: the rim of a circular cell (grains inside it) or an obstacle, such as the
// injection hole of a radial cell, whose net keeps grains out (grains outside it).
struct CircleWall {
  double cx = 0.0, cy = 0.0;  // m
  double radius = 0.0;        // m
  bool grains_inside = true;
};

// The walls of a domain as a list of primitives (domain/ builds them from the scene's shape). A
// wall acts on a grain as a grain of infinite mass would. The channel is the box alone: its
// inlet (y = 0) and sides are walls, and the outlet net (y = L) is a wall for grains too.
struct Walls {
  Walls() = default;
  Walls(double w, double l) : width(w), length(l) {}
  double width = 0.0;   // m, the domain's bounding box: x in [0, W], y in [0, L]
  double length = 0.0;  // m
  bool box = true;      // the box's four sides are walls
  std::vector<CircleWall> circles;

  // Calls f(overlap, nx, ny) for every wall the disk (x, y, r) overlaps; n points into the
  // domain. The box's sides first, in the order x = 0, x = W, y = 0, y = L, then the circles.
  template <class F>
  void for_each_contact(double x, double y, double r, F&& f) const {
    if (box) {
      if (x < r) f(r - x, 1.0, 0.0);
      if (x > width - r) f(r - (width - x), -1.0, 0.0);
      if (y < r) f(r - y, 0.0, 1.0);
      if (y > length - r) f(r - (length - y), 0.0, -1.0);
    }
    for (const CircleWall& c : circles) {
      const double ex = x - c.cx, ey = y - c.cy;
      const double d = std::sqrt(ex * ex + ey * ey);
      // Distance from the disk's centre to the wall, on the grains' side.
      const double gap = c.grains_inside ? c.radius - d : d - c.radius;
      if (gap >= r || !(d > 0.0)) continue;
      const double s = c.grains_inside ? -1.0 / d : 1.0 / d;
      f(r - gap, s * ex, s * ey);
    }
  }
  // The disk touches no wall and its centre is on the grains' side of each (a grain placed or
  // read there starts free).
  bool holds(double x, double y, double r) const {
    bool free = true;
    for_each_contact(x, y, r, [&](double, double, double) { free = false; });
    if (!free) return false;
    if (box && (x < 0.0 || x > width || y < 0.0 || y > length)) return false;
    for (const CircleWall& c : circles) {
      const double d = std::hypot(x - c.cx, y - c.cy);
      if (c.grains_inside ? d > c.radius : d < c.radius) return false;
    }
    return true;
  }
};

}  // namespace af
