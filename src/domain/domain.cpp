#include "domain/domain.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace af {

double Domain::distance_from_source(double x, double y) const {
  if (shape == DomainShape::channel) return y;
  return std::hypot(x - cx, y - cy) - hole_radius;
}

double Domain::area() const {
  if (shape == DomainShape::channel) return walls.width * walls.length;
  return M_PI * (outer_radius * outer_radius - hole_radius * hole_radius);
}

namespace {

// The face between cells a and b (either may lie off the grid): interior when both are the
// domain's, wall when neither is, else what the outside cell is (`outside_kind(i, j)`).
template <class Kind>
FaceKind face_between(const FaceTable& t, int ia, int ja, int ib, int jb, Kind&& outside_kind) {
  const bool a = t.in(ia, ja), b = t.in(ib, jb);
  if (a && b) return FaceKind::interior;
  if (!a && !b) return FaceKind::wall;
  return a ? outside_kind(ib, jb) : outside_kind(ia, ja);
}

template <class Kind>
void fill_faces(FaceTable& t, Kind&& outside_kind) {
  const int nx = t.nx, ny = t.ny;
  t.x.assign(static_cast<std::size_t>(nx + 1) * ny, FaceKind::wall);
  t.y.assign(static_cast<std::size_t>(nx) * (ny + 1), FaceKind::wall);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i <= nx; ++i)
      t.x[static_cast<std::size_t>(j) * (nx + 1) + i] =
          face_between(t, i - 1, j, i, j, outside_kind);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i)
      t.y[static_cast<std::size_t>(j) * nx + i] = face_between(t, i, j - 1, i, j, outside_kind);
}

}  // namespace

Domain channel_domain(double width, double length, bool inlet_open, bool outlet_open) {
  Domain d;
  d.shape = DomainShape::channel;
  d.walls = Walls(width, length);
  d.inlet_open = inlet_open, d.outlet_open = outlet_open;
  return d;
}

Domain radial_domain(double outer_radius, double hole_radius, bool rim_open) {
  if (!(hole_radius > 0.0 && hole_radius < outer_radius))
    throw std::invalid_argument("radial_domain: the hole must lie inside the rim");
  Domain d;
  d.shape = DomainShape::radial;
  const double side = 2.0 * outer_radius;
  d.walls = Walls(side, side);
  d.walls.box = false;
  d.cx = d.cy = outer_radius;
  d.hole_radius = hole_radius, d.outer_radius = outer_radius;
  d.inlet_open = true, d.outlet_open = rim_open;
  d.walls.circles.push_back({d.cx, d.cy, outer_radius, true});
  d.walls.circles.push_back({d.cx, d.cy, hole_radius, false});
  return d;
}

FaceTable face_table(const Domain& d, int nx, int ny) {
  if (nx < 1 || ny < 1) throw std::invalid_argument("face_table: an empty grid");
  if (d.shape == DomainShape::channel) return channel_faces(nx, ny, d.inlet_open, d.outlet_open);
  const double dx = d.walls.width / nx, dy = d.walls.length / ny;
  auto radius_of = [&](int i, int j) {
    return std::hypot((i + 0.5) * dx - d.cx, (j + 0.5) * dy - d.cy);
  };
  FaceTable t = make_face_table(
      nx, ny,
      [&](int i, int j) {
        const double r = radius_of(i, j);
        return r > d.hole_radius && r < d.outer_radius;
      },
      // An outside cell nearer the centre than the domain is the hole's: the inlet.
      [&](int i, int j) {
        if (radius_of(i, j) <= d.hole_radius) return FaceKind::inlet;
        return d.outlet_open ? FaceKind::outlet : FaceKind::wall;
      });
  if (d.boundary_at_distance) set_circle_gaps(t, d, dx, dy);
  return t;
}

void set_circle_gaps(FaceTable& t, const Domain& d, double dx, double dy) {
  t.x_gap.assign(t.x.size(), 0.5 * dx);
  t.y_gap.assign(t.y.size(), 0.5 * dy);
  // From the domain cell's centre (px, py) along (ex, ey), the first crossing of the circle of
  // radius rc about the centre, at least a quarter and at most a whole cell away: a boundary
  // nearer than that would make the face's conductance, and the explicit step's bound, large.
  auto gap = [&](double px, double py, double ex, double ey, double rc, double h) {
    const double ox = px - d.cx, oy = py - d.cy;
    const double b = ox * ex + oy * ey, c = ox * ox + oy * oy - rc * rc;
    const double disc = std::sqrt(std::max(0.0, b * b - c));
    // Inside the rim (c < 0) the crossing ahead is -b + disc; outside the hole (c > 0) the
    // nearer one, -b - disc.
    const double s = c < 0.0 ? -b + disc : -b - disc;
    return std::clamp(s, 0.25 * h, h);
  };
  auto circle_of = [&](FaceKind k) {
    return k == FaceKind::inlet ? d.hole_radius : d.outer_radius;
  };
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i <= t.nx; ++i) {
      const FaceKind k = t.x_face(i, j);
      if (k != FaceKind::inlet && k != FaceKind::outlet) continue;
      const bool high = t.in(i, j);  // the domain's cell right of the face
      const int ci = high ? i : i - 1;
      t.x_gap[static_cast<std::size_t>(j) * (t.nx + 1) + i] =
          gap((ci + 0.5) * dx, (j + 0.5) * dy, high ? -1.0 : 1.0, 0.0, circle_of(k), dx);
    }
  for (int j = 0; j <= t.ny; ++j)
    for (int i = 0; i < t.nx; ++i) {
      const FaceKind k = t.y_face(i, j);
      if (k != FaceKind::inlet && k != FaceKind::outlet) continue;
      const bool high = t.in(i, j);  // the domain's cell above the face
      const int cj = high ? j : j - 1;
      t.y_gap[static_cast<std::size_t>(j) * t.nx + i] =
          gap((i + 0.5) * dx, (cj + 0.5) * dy, 0.0, high ? -1.0 : 1.0, circle_of(k), dy);
    }
}

FaceTable make_face_table(int nx, int ny, const std::function<bool(int, int)>& inside,
                          const std::function<FaceKind(int, int)>& outside_kind) {
  if (nx < 1 || ny < 1) throw std::invalid_argument("make_face_table: an empty grid");
  FaceTable t;
  t.nx = nx, t.ny = ny;
  t.inside.assign(static_cast<std::size_t>(nx) * ny, 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) t.inside[static_cast<std::size_t>(j) * nx + i] = inside(i, j);
  fill_faces(t, outside_kind);
  return t;
}

double cell_area(const Domain& d, const FaceTable& t) {
  std::size_t n = 0;
  for (std::uint8_t c : t.inside) n += c;
  return static_cast<double>(n) * (d.walls.width / t.nx) * (d.walls.length / t.ny);
}

}  // namespace af
