#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "grains/grain_store.hpp"
#include "grains/plate_friction.hpp"

namespace af {

// Leapfrog (kick, then drift): v(n+1/2) = v(n-1/2) + dt F(n)/m, x(n+1) = x(n) + dt v(n+1/2).
// It is velocity Verlet for the positions: symplectic, second order, one force evaluation a
// step, and the kick is the single place where a velocity is set, which is where the plate
// friction's stick/slip rule belongs. Velocity-dependent forces (dashpots) use v(n-1/2), as
// LAMMPS' nve does.
//
// Plate friction, per grain, with F_o all other forces: the trial velocity v* = v + dt F_o/m is
// what the grain would reach without friction. If the friction impulse dt F_max can absorb it
// (|v*| <= dt F_max/m) the grain stops or stays at rest: at rest this is exactly |F_o| <= F_max,
// and for a moving grain it is "friction would reverse v within the step". Otherwise friction
// takes dt F_max/m off |v*| along -v*/|v*|: at rest that is F_a = -F_max F_o/|F_o|, and while
// moving it is F_a = -F_max v/|v| with the direction taken at the end of the step (implicit),
// which cannot overshoot. The rule of docs/model.md section 2, discretised; the difference is
// O(dt). Returns the largest squared displacement since the last neighbour-list build, measured
// here where the positions are written anyway. `quiet`, when given, receives 1 for each grain at
// rest before and after this kick (it did not move and kept v = 0), for sleeping.
//
// The loop runs in chunks of grains, each a vector loop with no branch (the stick/slip choice is
// a select: both sides are computed, the lanes take theirs, the same bits as the branch) that
// leaves each grain's squared displacement in a buffer; the largest is then taken over the
// buffer in grain order with std::max, as a scalar loop would (a NaN is passed over, as before).
template <bool Friction, bool Ext, bool Quiet>
double kick_drift_chunks(GrainStore& g, double dt, const double* __restrict ext_fx,
                         const double* __restrict ext_fy, const PlateFriction pf,
                         std::uint8_t* __restrict quiet) {
  const std::size_t n = g.size();
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict fel = g.f_el.data();
  const double* __restrict r = g.radius.data();
  const double* __restrict m = g.mass.data();
  const double* __restrict xr = g.x_ref.data();
  const double* __restrict yr = g.y_ref.data();
  constexpr std::size_t kChunk = 256;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t i0 = c * kChunk, len = std::min(kChunk, n - i0);
    double e2[kChunk];
#pragma omp simd
    for (std::size_t k = 0; k < len; ++k) {
      const std::size_t i = i0 + k;
      double ftx = fx[i], fty = fy[i];
      if constexpr (Ext) {
        ftx += ext_fx[i];
        fty += ext_fy[i];
      }
      const double h = dt / m[i];
      double ux = vx[i] + h * ftx, uy = vy[i] + h * fty;
      if constexpr (Friction) {
        const double lim = h * pf.f_max(r[i], fel[i]);
        const double s2 = ux * ux + uy * uy;
        const bool stick = s2 <= lim * lim;
        const double scale = 1.0 - lim / std::sqrt(s2);
        ux = stick ? 0.0 : ux * scale;
        uy = stick ? 0.0 : uy * scale;
      }
      if constexpr (Quiet) quiet[i] = vx[i] == 0.0 && vy[i] == 0.0 && ux == 0.0 && uy == 0.0;
      vx[i] = ux;
      vy[i] = uy;
      const double xn = x[i] + dt * ux, yn = y[i] + dt * uy;
      x[i] = xn;
      y[i] = yn;
      const double ex = xn - xr[i], ey = yn - yr[i];
      e2[k] = ex * ex + ey * ey;
    }
    double w = worst;
    for (std::size_t k = 0; k < len; ++k) w = std::max(w, e2[k]);
    worst = w;
  }
  return worst;
}

template <bool Friction>
double kick_drift(GrainStore& g, double dt, const double* __restrict ext_fx,
                  const double* __restrict ext_fy, const PlateFriction& pf,
                  std::uint8_t* __restrict quiet = nullptr) {
  if (ext_fx)
    return quiet ? kick_drift_chunks<Friction, true, true>(g, dt, ext_fx, ext_fy, pf, quiet)
                 : kick_drift_chunks<Friction, true, false>(g, dt, ext_fx, ext_fy, pf, quiet);
  return quiet ? kick_drift_chunks<Friction, false, true>(g, dt, ext_fx, ext_fy, pf, quiet)
               : kick_drift_chunks<Friction, false, false>(g, dt, ext_fx, ext_fy, pf, quiet);
}

}  // namespace af
