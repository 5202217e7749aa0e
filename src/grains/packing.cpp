#include "grains/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/rng.hpp"
#include "core/signal_guard.hpp"
#include "grains/cell_list.hpp"
#include "grains/walls.hpp"

namespace af {

namespace {

// The radii, uniform in r0 (1 +- p), as many as fill the area fraction at the mean r^2; returns
// their area and the largest radius.
std::pair<double, double> draw_radii(const PackingDef& def, Rng& rng, GrainStore& g) {
  const double r0 = 0.5 * def.diameter, p = def.polydispersity;
  const double mean_r2 = r0 * r0 * (1.0 + p * p / 3.0);
  const auto n = static_cast<std::size_t>(
      std::llround(def.area > 0.0 ? def.area_fraction * def.area / (M_PI * mean_r2)
                                  : def.area_fraction * def.width * def.length / (M_PI * mean_r2)));
  g.resize(n);
  double area = 0.0, r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    g.radius[i] = r0 * (1.0 + p * (2.0 * rng.uniform() - 1.0));
    area += M_PI * g.radius[i] * g.radius[i];
    r_max = std::max(r_max, g.radius[i]);
  }
  return {area, r_max};
}

// The strata of a domain: a grid over the box with about 1.2 n cells in the domain, in random
// order; the first n whose centre the domain holds get a grain each, at a random point of the
// stratum, or at its centre where that point falls outside the domain.
void place_in_domain(const PackingDef& def, Rng& rng, GrainStore& g) {
  const std::size_t n = g.size();
  const double box = def.width * def.length;
  const double want = 1.2 * static_cast<double>(n) * box / def.area;
  const int sx = std::max(1, static_cast<int>(std::ceil(std::sqrt(want * def.width / def.length))));
  const int sy = std::max(1, static_cast<int>(std::ceil(want / sx)));
  std::vector<std::uint32_t> strata(static_cast<std::size_t>(sx) * sy);
  std::iota(strata.begin(), strata.end(), 0u);
  for (std::size_t i = strata.size() - 1; i > 0; --i)
    std::swap(strata[i], strata[rng.below(i + 1)]);
  const double cw = def.width / sx, ch = def.length / sy;
  std::size_t placed = 0;
  for (std::size_t k = 0; k < strata.size() && placed < n; ++k) {
    const std::uint32_t s = strata[k];
    const double x0 = (s % sx + 0.5) * cw, y0 = (s / sx + 0.5) * ch;
    if (!def.walls.holds(x0, y0, 0.0)) continue;
    double x = (s % sx + rng.uniform()) * cw, y = (s / sx + rng.uniform()) * ch;
    if (!def.walls.holds(x, y, 0.0)) x = x0, y = y0;
    g.x[placed] = x, g.y[placed] = y;
    ++placed;
  }
  if (placed < n)
    throw std::runtime_error("make_packing: the domain holds " + std::to_string(placed) +
                             " strata for " + std::to_string(n) + " grains");
}

// Strata: a grid of at least n cells with the cell's aspect ratio, visited in random order, one
// grain at a random point of each (kept a radius from the walls).
void place_stratified(const PackingDef& def, Rng& rng, GrainStore& g) {
  if (def.area > 0.0) return place_in_domain(def, rng, g);
  const std::size_t n = g.size();
  int sx = std::max(1, static_cast<int>(std::ceil(std::sqrt(n * def.width / def.length))));
  int sy = std::max(1, static_cast<int>(std::ceil(static_cast<double>(n) / sx)));
  std::vector<std::uint32_t> strata(static_cast<std::size_t>(sx) * sy);
  std::iota(strata.begin(), strata.end(), 0u);
  for (std::size_t i = strata.size() - 1; i > 0; --i)
    std::swap(strata[i], strata[rng.below(i + 1)]);
  const double cw = def.width / sx, ch = def.length / sy;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t s = strata[i];
    const double r = g.radius[i];
    g.x[i] = std::clamp((s % sx + rng.uniform()) * cw, r, def.width - r);
    g.y[i] = std::clamp((s / sx + rng.uniform()) * ch, r, def.length - r);
  }
}

// Relaxation: each grain moved by 0.55 of each of its overlaps (grains and walls) at once, until
// the worst overlap is below the tolerance. The neighbour list (skin 0.3 d) is rebuilt when a
// grain has moved half of it. One piece: the sweep and the move share the list and its
// reference positions.
void relax(const PackingDef& def, double r_max, GrainStore& g, PackingReport& rep) {
  const std::size_t n = g.size();
  const Walls walls = def.area > 0.0 ? def.walls : Walls(def.width, def.length);
  const double skin = 0.3 * def.diameter;
  CellList cells;
  NeighborList nl;
  std::vector<double> dx(n), dy(n), xr, yr;
  bool need_build = true;
  for (int it = 0; it < def.max_iterations; ++it) {
    // A large packing relaxes for minutes: a stop signal ends it (nothing is written yet).
    if (stop_requested()) throw StepInterrupted();
    if (need_build) {
      cells.build(g.x.data(), g.y.data(), n, def.width, def.length, 2.0 * r_max + skin);
      nl.build(cells, g.x.data(), g.y.data(), g.radius.data(), n, skin);
      xr = g.x;
      yr = g.y;
      need_build = false;
    }
    double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::size_t i = 0; i < n; ++i) {
      double sx_ = 0.0, sy_ = 0.0;
      const double xi = g.x[i], yi = g.y[i], ri = g.radius[i];
      for (std::uint32_t q = nl.offset[i]; q < nl.offset[i + 1]; ++q) {
        const std::uint32_t j = nl.index[q];
        const double ex = xi - g.x[j], ey = yi - g.y[j];
        const double rs = ri + g.radius[j];
        const double d2 = ex * ex + ey * ey;
        if (d2 >= rs * rs) continue;
        const double d = std::sqrt(d2);
        const double ov = rs - d;
        worst = std::max(worst, ov);
        // Over-relax slightly (0.55 instead of 0.5 of each overlap): converges faster here.
        const double s = d > 0 ? 0.55 * ov / d : 0.0;
        sx_ += s * ex;
        sy_ += s * ey;
      }
      walls.for_each_contact(xi, yi, ri, [&](double ov, double nx, double ny) {
        worst = std::max(worst, ov);
        sx_ += ov * nx;
        sy_ += ov * ny;
      });
      dx[i] = sx_;
      dy[i] = sy_;
    }
    rep.iterations = it;
    rep.worst_overlap_rel = worst / def.diameter;
    if (rep.worst_overlap_rel <= def.tolerance) break;
    double moved = 0.0;
#pragma omp parallel for schedule(static) reduction(max : moved)
    for (std::size_t i = 0; i < n; ++i) {
      g.x[i] += dx[i];
      g.y[i] += dy[i];
      const double ex = g.x[i] - xr[i], ey = g.y[i] - yr[i];
      moved = std::max(moved, ex * ex + ey * ey);
    }
    need_build = moved > 0.25 * skin * skin;
  }
}

}  // namespace

PackingReport make_packing(const PackingDef& def, GrainStore& g) {
  Rng rng(def.seed * 0x9E3779B97F4A7C15ULL + 17);
  const auto [area, r_max] = draw_radii(def, rng, g);
  place_stratified(def, rng, g);
  PackingReport rep;
  rep.grains = g.size();
  rep.area_fraction = area / (def.area > 0.0 ? def.area : def.width * def.length);
  relax(def, r_max, g, rep);
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  return rep;
}

}  // namespace af
