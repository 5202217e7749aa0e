#pragma once
#include <cmath>
#include <cstddef>

#include "grains/cell_list.hpp"
#include "grains/grain_store.hpp"
#include "grains/walls.hpp"

namespace af {

// The one neighbour loop. For every grain i: the spring-dashpot force of each touching
// neighbour j and of each touching wall, summed in list order into i's own force, plus the sum
// of the elastic force magnitudes that sets the plate friction (P_par). A pair is evaluated from
// both sides (full list): each grain writes only its own entries, so the result is bitwise the
// same for any thread count. A constant body force (benchmark scenes) is added last.
// `skip`, when given, marks the grains whose stored force is kept (sleeping, grain_system.cpp).
template <class Law>
void compute_contact_forces(GrainStore& g, const NeighborList& nl, const Walls& walls,
                            const Law& law, double body_fx, double body_fy,
                            const std::uint8_t* __restrict skip = nullptr) {
  const std::size_t n = g.size();
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict r = g.radius.data();
  const double* __restrict m = g.mass.data();
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict fel = g.f_el.data();
  const std::uint32_t* __restrict off = nl.offset.data();
  const std::uint32_t* __restrict idx = nl.index.data();
  const double* __restrict eta = nl.damping.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (skip && skip[i]) continue;
    const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], ri = r[i], mi = m[i];
    double sx = 0.0, sy = 0.0, se = 0.0;
    for (std::uint32_t q = off[i]; q < off[i + 1]; ++q) {
      const std::uint32_t j = idx[q];
      const double dx = xi - x[j], dy = yi - y[j];
      const double rs = ri + r[j];
      const double d2 = dx * dx + dy * dy;
      if (d2 >= rs * rs) continue;
      const double dist = std::sqrt(d2);
      const double inv = 1.0 / dist;
      const double nx = dx * inv, ny = dy * inv;
      const double vn = (vxi - vx[j]) * nx + (vyi - vy[j]) * ny;
      const double fe = law.elastic(rs - dist);
      const double f = fe - eta[q] * vn;
      sx += f * nx;
      sy += f * ny;
      se += fe;
    }
    walls.for_each_contact(xi, yi, ri, [&](double ov, double nx, double ny) {
      const double fe = law.elastic(ov);
      const double f = fe + law.damping(vxi * nx + vyi * ny, mi);
      sx += f * nx;
      sy += f * ny;
      se += fe;
    });
    fx[i] = sx + body_fx;
    fy[i] = sy + body_fy;
    fel[i] = se;
  }
}

}  // namespace af
