#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/signal_guard.hpp"
#include "gas/pressure_solver.hpp"

namespace af {
namespace {

// Forward Euler on the gas content, sub-stepped below the stability limit times a safety
// factor. Face fluxes are computed once per face, then each cell sums its own four: the update
// conserves the content to round-off and gives the same bits for any thread count.
class ExplicitSolver final : public PressureField {
 public:
  ExplicitSolver(int nx, int ny, double dx, double dy, GasParams p, GasBoundary bc, double safety,
                 FaceTable faces)
      : PressureField(nx, ny, dx, dy, p, bc, std::move(faces)),
        safety_(safety),
        fx_(static_cast<std::size_t>(nx + 1) * ny),
        fy_(static_cast<std::size_t>(nx) * (ny + 1)) {}

  GasStepStats advance(const MediumFields& medium, double t, double dt) override {
    take_medium(medium.rho_s);
    const double limit = safety_ * explicit_limit(medium);
    // A NaN limit (a state gone bad: the watchdog reports it at the next output) takes one
    // sub-step instead of converting NaN to int.
    const double k = std::ceil(dt / limit);
    if (k > kMaxExplicitSubsteps)
      throw GasStepError("the explicit gas update of " + std::to_string(dt) + " s needs " +
                         std::to_string(k) + " sub-steps of its stability limit x gas.safety (" +
                         std::to_string(limit) + " s), more than the limit of " +
                         std::to_string(static_cast<long>(kMaxExplicitSubsteps)) +
                         ": the gas is too stiff (gas.viscosity, gas.safety) or a grain too fast");
    const int n = !(k >= 1.0) ? 1 : static_cast<int>(k);
    const double h = dt / n;
    face_kappa();
    for (int s = 0; s < n; ++s) {
      if (s >= kInterruptibleSubsteps && stop_requested()) throw StepInterrupted();
      substep(medium, t + s * h, h);
    }
    return {n, 0, 0.0};
  }

 private:
  // The harmonic mean of kappa on every interior face, as face_d forms it: kappa is fixed over
  // an advance(), so its sub-steps read it instead of dividing again.
  void face_kappa() {
    const int nx = nx_, ny = ny_;
    kfx_.resize(fx_.size()), kfy_.resize(fy_.size());
    const double* kap = kappa_.data.data();
#pragma omp parallel for schedule(static) if (nx_ * ny_ >= kParallelCells)
    for (int j = 0; j < ny; ++j) {
      for (int i = 1; i < nx; ++i) {
        const std::size_t a = p_.index(i - 1, j), b = a + 1;
        kfx_[static_cast<std::size_t>(j) * (nx + 1) + i] =
            2.0 * kap[a] * kap[b] / (kap[a] + kap[b]);
      }
      if (j == 0) continue;
      for (int i = 0; i < nx; ++i) {
        const std::size_t a = p_.index(i, j - 1), b = p_.index(i, j);
        kfy_[static_cast<std::size_t>(j) * nx + i] = 2.0 * kap[a] * kap[b] / (kap[a] + kap[b]);
      }
    }
  }

  // One sub-step in one pass over the rows. Row j's update needs its x faces and the y faces
  // below and above it, and every face must see the pressures before the update: a thread
  // computes the face above a row before it updates the row, and the face below its first row
  // (whose lower row is the previous thread's) before the barrier. Each face and cell is
  // computed as by three separate sweeps (the same expressions), so the bits do not change.
  void substep(const MediumFields& m, double t, double h) {
    const int nx = nx_, ny = ny_;
    const std::size_t sx = static_cast<std::size_t>(nx);
    const double p_in = bc_.inlet_pressure(t), p_out = bc_.p0;
    // Locals and restrict pointers, not members: a store into a face or a cell could otherwise
    // alias dx_ or the grid's row length for the compiler, which then reloads them in every
    // iteration and leaves the face loops scalar. The same expressions, lane by lane: the same
    // bits (correctly rounded vector divisions, no contraction).
    double* __restrict p = p_.data.data();
    const double* __restrict phi = phi_.data.data();
    const double* __restrict ux = m.ux.data.data();
    const double* __restrict uy = m.uy.data.data();
    double* __restrict fxa = fx_.data();
    double* __restrict fya = fy_.data();
    const double* __restrict kfxa = kfx_.data();
    const double* __restrict kfya = kfy_.data();
    const double dx = dx_, dy = dy_;
    const double visc = par_.viscosity;
    const bool linear = par_.linear;
    const double p0 = bc_.p0;
    // D_f with the cached kappa_f (face_d's expression).
    auto d_face = [=](double kf, double pa, double pb) {
      const double pf = linear ? p0 : 0.5 * (pa + pb);
      return kf * pf / visc;
    };
    // An open face's flux in +x or +y: D between the domain's cell and the boundary value, half
    // a cell away (or at the table's gap), positive from the low side to the high side.
    auto open_flux = [=, this](FaceKind k, std::size_t cell, bool cell_high, double half) {
      const double pb = k == FaceKind::inlet ? p_in : p_out;
      return cell_high ? boundary_d(cell, pb) * (pb - p[cell]) / half
                       : boundary_d(cell, pb) * (p[cell] - pb) / half;
    };
    // The faces of a row that is not plain, one by one: interior ones as the plain loop forms
    // them, walls none, open ones by open_flux.
    auto x_faces_general = [=, this](int j) {
      double* __restrict f = fxa + static_cast<std::size_t>(j) * (sx + 1);
      const double* __restrict kf = kfxa + static_cast<std::size_t>(j) * (sx + 1);
      const double* __restrict pr = p + static_cast<std::size_t>(j) * sx;
      const double* __restrict phr = phi + static_cast<std::size_t>(j) * sx;
      const double* __restrict ur = ux + static_cast<std::size_t>(j) * sx;
      for (int i = 0; i <= nx; ++i) {
        const FaceKind k = faces_.x_face(i, j);
        if (k == FaceKind::interior) {
          const double pa = pr[i - 1], pb = pr[i];
          const double u = 0.5 * (ur[i - 1] + ur[i]);
          const double adv = u * (u > 0.0 ? phr[i - 1] * pa : phr[i] * pb);
          f[i] = d_face(kf[i], pa, pb) * (pa - pb) / dx + adv;
        } else if (k == FaceKind::wall) {
          f[i] = 0.0;
        } else {
          const bool high = faces_.in(i, j);
          f[i] = open_flux(k, p_.index(high ? i : i - 1, j), high,
                           faces_.gaps() ? faces_.x_gap_at(i, j) : 0.5 * dx);
        }
      }
    };
    // x faces of row j: face i sits left of cell i; faces 0 and nx are the sealed sides.
    auto x_faces = [=](int j) {
      double* __restrict f = fxa + static_cast<std::size_t>(j) * (sx + 1);
      const double* __restrict kf = kfxa + static_cast<std::size_t>(j) * (sx + 1);
      const double* __restrict pr = p + static_cast<std::size_t>(j) * sx;
      const double* __restrict phr = phi + static_cast<std::size_t>(j) * sx;
      const double* __restrict ur = ux + static_cast<std::size_t>(j) * sx;
      f[0] = 0.0;
      f[nx] = 0.0;
      for (int i = 1; i < nx; ++i) {
        const double pa = pr[i - 1], pb = pr[i];
        const double u = 0.5 * (ur[i - 1] + ur[i]);
        const double adv = u * (u > 0.0 ? phr[i - 1] * pa : phr[i] * pb);
        f[i] = d_face(kf[i], pa, pb) * (pa - pb) / dx + adv;
      }
    };
    // y faces of row j: face j sits below row j; face 0 is the inlet, face ny the outlet.
    auto y_faces = [=, this](int j) {
      double* __restrict f = fya + static_cast<std::size_t>(j) * sx;
      if (!y_row_plain(j)) {
        const double* __restrict kf = kfya + static_cast<std::size_t>(j) * sx;
        for (int i = 0; i < nx; ++i) {
          const FaceKind k = faces_.y_face(i, j);
          if (k == FaceKind::interior) {
            const std::size_t a = p_.index(i, j - 1), b = a + sx;
            const double pa = p[a], pb = p[b];
            const double u = 0.5 * (uy[a] + uy[b]);
            const double adv = u * (u > 0.0 ? phi[a] * pa : phi[b] * pb);
            f[i] = d_face(kf[i], pa, pb) * (pa - pb) / dy + adv;
          } else if (k == FaceKind::wall) {
            f[i] = 0.0;
          } else {
            const bool high = faces_.in(i, j);
            f[i] = open_flux(k, p_.index(i, high ? j : j - 1), high,
                             faces_.gaps() ? faces_.y_gap_at(i, j) : 0.5 * dy);
          }
        }
      } else {
        const double* __restrict kf = kfya + static_cast<std::size_t>(j) * sx;
        const double* __restrict pa_r = p + static_cast<std::size_t>(j - 1) * sx;
        const double* __restrict pb_r = pa_r + sx;
        const double* __restrict pha = phi + static_cast<std::size_t>(j - 1) * sx;
        const double* __restrict phb = pha + sx;
        const double* __restrict ua = uy + static_cast<std::size_t>(j - 1) * sx;
        const double* __restrict ub = ua + sx;
        for (int i = 0; i < nx; ++i) {
          const double pa = pa_r[i], pb = pb_r[i];
          const double u = 0.5 * (ua[i] + ub[i]);
          const double adv = u * (u > 0.0 ? pha[i] * pa : phb[i] * pb);
          f[i] = d_face(kf[i], pa, pb) * (pa - pb) / dy + adv;
        }
      }
    };
    // `inside`: the row's cells of the domain (null: all of them, the loop vectorises); a cell
    // outside keeps its pressure.
    auto update_row = [=](int j, const std::uint8_t* inside) {
      const double* __restrict fxr = fxa + static_cast<std::size_t>(j) * (sx + 1);
      const double* __restrict fyl = fya + static_cast<std::size_t>(j) * sx;
      const double* __restrict fyu = fyl + sx;
      double* __restrict pr = p + static_cast<std::size_t>(j) * sx;
      const double* __restrict phr = phi + static_cast<std::size_t>(j) * sx;
      for (int i = 0; i < nx; ++i) {
        if (inside && !inside[i]) continue;
        const double dq = (fxr[i] - fxr[i + 1]) / dx + (fyl[i] - fyu[i]) / dy;
        pr[i] = (phr[i] * pr[i] + h * dq) / phr[i];
      }
    };
#pragma omp parallel if (nx_ * ny_ >= kParallelCells)
    {
      const int nt = omp_get_num_threads(), th = omp_get_thread_num();
      const int j_lo = ny * th / nt, j_hi = ny * (th + 1) / nt;
      if (j_lo < j_hi) y_faces(j_lo);
      if (th + 1 == nt) y_faces(ny);
#pragma omp barrier
      for (int j = j_lo; j < j_hi; ++j) {
        if (x_row_plain(j))
          x_faces(j);
        else
          x_faces_general(j);
        if (j + 1 < j_hi) y_faces(j + 1);
        update_row(j, x_row_plain(j) ? nullptr : faces_.inside.data() + j * sx);
      }
    }
    // What crossed the open faces, into the domain at the inlet and out of it at the outlet,
    // face by face in the table's order (the channel's: the inlet row, then the outlet row).
    double in_x = 0.0, out_x = 0.0, in_y = 0.0, out_y = 0.0;
    for (const BoundaryFace& b : boundary_) {
      const double f = b.x ? fx_[b.face] : fy_[b.face];
      const double into = b.cell_high ? f : -f;
      if (b.x)
        (b.inlet ? in_x : out_x) += b.inlet ? into : -into;
      else
        (b.inlet ? in_y : out_y) += b.inlet ? into : -into;
    }
    mass_in_ += in_y * dx_ * par_.gap * h;
    mass_out_ += out_y * dx_ * par_.gap * h;
    if (x_boundary_) {
      mass_in_ += in_x * dy_ * par_.gap * h;
      mass_out_ += out_x * dy_ * par_.gap * h;
    }
  }

  double safety_;
  std::vector<double> fx_, fy_;
  std::vector<double> kfx_, kfy_;  // kappa_f of the interior faces (face_kappa)
};

}  // namespace

std::unique_ptr<PressureField> make_explicit_solver(int nx, int ny, double dx, double dy,
                                                    GasParams params, GasBoundary bc, double safety,
                                                    FaceTable faces) {
  return std::make_unique<ExplicitSolver>(nx, ny, dx, dy, params, bc, safety, std::move(faces));
}

}  // namespace af
