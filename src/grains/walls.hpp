#pragma once

namespace af {

// The cell's four walls: inlet (y = 0) and sides are walls, and the outlet net (y = L) is a wall
// for grains too. A wall acts on a grain as a grain of infinite mass would.
struct Walls {
  double width = 0.0;   // m
  double length = 0.0;  // m

  // Calls f(overlap, nx, ny) for every wall the disk (x, y, r) overlaps; n points into the cell.
  template <class F>
  void for_each_contact(double x, double y, double r, F&& f) const {
    if (x < r) f(r - x, 1.0, 0.0);
    if (x > width - r) f(r - (width - x), -1.0, 0.0);
    if (y < r) f(r - y, 0.0, 1.0);
    if (y > length - r) f(r - (length - y), 0.0, -1.0);
  }
};

}  // namespace af
