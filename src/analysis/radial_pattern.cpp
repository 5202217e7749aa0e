#include "analysis/radial_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/power_law_fit.hpp"

namespace af::analysis {

double RadialFrame::r(const Field2D& f, int i, int j) const {
  return std::hypot((i + 0.5) * f.dx - cx, (j + 0.5) * f.dy - cy);
}

RadialRegion hole_region(const Field2D& solid_fraction, const RadialFrame& frame,
                         double threshold) {
  const Field2D& f = solid_fraction;
  RadialRegion reg;
  reg.in.assign(f.size(), 0);
  const double diag = std::hypot(f.dx, f.dy);
  auto open = [&](int i, int j) {
    const double r = frame.r(f, i, j);
    const double s = f(i, j);
    return r > frame.hole_radius && r < frame.outer_radius && s < threshold;
  };
  std::vector<std::size_t> stack;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i)
      if (open(i, j) && frame.r(f, i, j) <= frame.hole_radius + diag) {
        reg.in[f.index(i, j)] = 1;
        stack.push_back(f.index(i, j));
      }
  double r_max = frame.hole_radius;
  while (!stack.empty()) {
    const std::size_t c = stack.back();
    stack.pop_back();
    ++reg.cells;
    const int i = static_cast<int>(c % f.nx), j = static_cast<int>(c / f.nx);
    r_max = std::max(r_max, frame.r(f, i, j));
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int a = i + di[k], b = j + dj[k];
      if (a < 0 || b < 0 || a >= f.nx || b >= f.ny) continue;
      const std::size_t n = f.index(a, b);
      if (reg.in[n] || !open(a, b)) continue;
      reg.in[n] = 1;
      stack.push_back(n);
    }
  }
  reg.tip_radius = reg.cells ? r_max - frame.hole_radius : 0.0;
  return reg;
}

CircleCrossing fingers_on_circle(const RadialRegion& region, const Field2D& field,
                                 const RadialFrame& frame, double r) {
  CircleCrossing out;
  if (!(r > 0.0)) return out;
  const double h = std::min(field.dx, field.dy);
  const int n = std::max(16, static_cast<int>(std::ceil(2.0 * M_PI * r / (0.25 * h))));
  std::vector<std::uint8_t> on(static_cast<std::size_t>(n), 0);
  int set = 0;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * (k + 0.5) / n;
    const int i = static_cast<int>(std::floor((frame.cx + r * std::cos(a)) / field.dx));
    const int j = static_cast<int>(std::floor((frame.cy + r * std::sin(a)) / field.dy));
    if (i < 0 || j < 0 || i >= field.nx || j >= field.ny) continue;
    on[static_cast<std::size_t>(k)] = region.in[field.index(i, j)];
    set += on[static_cast<std::size_t>(k)];
  }
  if (set == 0) return out;
  if (set == n) {
    out.width = 2.0 * M_PI * r;
    return out;
  }
  // Runs on the closed circle: a run starts where a set sample follows an unset one.
  int runs = 0;
  for (int k = 0; k < n; ++k) runs += on[static_cast<std::size_t>(k)] && !on[(k + n - 1) % n];
  out.count = runs;
  out.width = 2.0 * M_PI * r * set / n / runs;
  return out;
}

double compacted_radius(const Field2D& solid_fraction, const RadialFrame& frame,
                        const RadialRegion& region, double compacted) {
  const Field2D& f = solid_fraction;
  const double ring = std::min(f.dx, f.dy);
  const double r_tip = frame.hole_radius + region.tip_radius;
  const int rings = static_cast<int>(std::ceil((frame.outer_radius - r_tip) / ring));
  if (rings <= 0) return r_tip;
  std::vector<double> sum(static_cast<std::size_t>(rings), 0.0), count(sum.size(), 0.0);
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const double r = frame.r(f, i, j);
      if (r <= r_tip || r >= frame.outer_radius) continue;
      const auto k = static_cast<std::size_t>((r - r_tip) / ring);
      if (k >= sum.size()) continue;
      sum[k] += f(i, j);
      count[k] += 1.0;
    }
  // The annulus is the rings from the tip out to the first that is not compacted: one noisy
  // ring far ahead of an uncompacted gap is not the pattern's.
  double out = r_tip;
  for (std::size_t k = 0; k < sum.size(); ++k) {
    if (count[k] <= 0.0) continue;
    if (sum[k] / count[k] <= compacted) break;
    out = r_tip + (static_cast<double>(k) + 1.0) * ring;
  }
  return out;
}

namespace {

Dimension slope_of(const std::vector<double>& x, const std::vector<double>& y) {
  Dimension d;
  if (x.size() < 2) return d;
  const LineFit fit = fit_line(x, y, "fractal dimension");
  d.value = fit.slope;
  d.stderr_ = fit.slope_stderr;
  d.points = fit.points;
  return d;
}

}  // namespace

Dimension box_counting(const std::vector<std::uint8_t>& set, int nx, int ny,
                       const std::vector<int>& sizes) {
  if (set.size() != static_cast<std::size_t>(nx) * ny)
    throw std::invalid_argument("box_counting: the image is not nx x ny");
  std::vector<double> x, y;
  for (int s : sizes) {
    if (s < 1) throw std::invalid_argument("box_counting: a box of less than a cell");
    const int bx = (nx + s - 1) / s, by = (ny + s - 1) / s;
    std::vector<std::uint8_t> hit(static_cast<std::size_t>(bx) * by, 0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (set[static_cast<std::size_t>(j) * nx + i])
          hit[static_cast<std::size_t>(j / s) * bx + i / s] = 1;
    double n = 0.0;
    for (std::uint8_t h : hit) n += h;
    if (n <= 0.0) continue;
    x.push_back(std::log(1.0 / s));
    y.push_back(std::log(n));
  }
  return slope_of(x, y);
}

Dimension mass_radius(const std::vector<std::uint8_t>& set, int nx, int ny, double ci, double cj,
                      const std::vector<double>& radii) {
  if (set.size() != static_cast<std::size_t>(nx) * ny)
    throw std::invalid_argument("mass_radius: the image is not nx x ny");
  std::vector<double> dist;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (set[static_cast<std::size_t>(j) * nx + i])
        dist.push_back(std::hypot(i + 0.5 - ci, j + 0.5 - cj));
  std::sort(dist.begin(), dist.end());
  std::vector<double> x, y;
  for (double r : radii) {
    const auto m =
        static_cast<double>(std::upper_bound(dist.begin(), dist.end(), r) - dist.begin());
    if (m <= 0.0 || !(r > 0.0)) continue;
    x.push_back(std::log(r));
    y.push_back(std::log(m));
  }
  return slope_of(x, y);
}

RadialMeasures measure_radial(const Field2D& solid_fraction, const RadialFrame& frame,
                              double threshold, double compacted) {
  const Field2D& f = solid_fraction;
  const double nan = std::nan("");
  const RadialRegion reg = hole_region(f, frame, threshold);
  RadialMeasures m;
  m.tip_radius = reg.tip_radius;
  m.invaded_area = static_cast<double>(reg.cells) * f.dx * f.dy;
  m.compacted_radius = compacted_radius(f, frame, reg, compacted);
  const double h = std::min(f.dx, f.dy);
  const double r_tip = frame.hole_radius + reg.tip_radius;
  m.finger_count = m.finger_width = nan;
  if (reg.tip_radius >= 4.0 * h) {
    // Circles a cell apart through the outer half: the count over those the region touches (a
    // circle inside it all round has none: a compact pattern counts 0), the width over those
    // with fingers.
    double count = 0.0, width = 0.0;
    int touched = 0, fingered = 0;
    for (double r = frame.hole_radius + 0.5 * reg.tip_radius; r <= r_tip; r += h) {
      const CircleCrossing c = fingers_on_circle(reg, f, frame, r);
      if (c.width <= 0.0) continue;
      count += c.count, ++touched;
      if (c.count > 0.0) width += c.width, ++fingered;
    }
    if (touched > 0) m.finger_count = count / touched;
    if (fingered > 0) m.finger_width = width / fingered;
  }
  // The pattern: the region and the hole it grew from.
  std::vector<std::uint8_t> set = reg.in;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i)
      if (frame.r(f, i, j) <= frame.hole_radius) set[f.index(i, j)] = 1;
  // Boxes up to an eighth of the pattern's radius: larger ones see its outline, not its fill
  // (a disk 140 cells across counts 1.95 on boxes of 1 to 16 cells, 1.83 on 1 to 128).
  std::vector<int> sizes;
  for (int s = 1; s <= r_tip / (8.0 * h); s *= 2) sizes.push_back(s);
  m.dimension_box = m.dimension_mass = nan;
  if (reg.tip_radius < 4.0 * h) return m;
  if (sizes.size() >= 3) m.dimension_box = box_counting(set, f.nx, f.ny, sizes).value;
  const double r0 = std::max(frame.hole_radius, 2.0 * h) / h, r1 = r_tip / h;
  if (r1 >= 2.0 * r0) {
    std::vector<double> radii;
    for (int k = 0; k < 8; ++k) radii.push_back(r0 * std::pow(r1 / r0, k / 7.0));
    m.dimension_mass = mass_radius(set, f.nx, f.ny, frame.cx / f.dx, frame.cy / f.dy, radii).value;
  }
  return m;
}

}  // namespace af::analysis
