#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gas/pressure_solver.hpp"

namespace af {
namespace {

// Theta scheme with the diffusion coefficients D_f lagged from the start of the step:
//   phi P' - theta dt L(P') = q + (1 - theta) dt L(P*) - dt A(q),   P* = q / phi,
// L the diffusion operator, A the advection (explicit: grain velocities are far below the grid
// CFL limit at the grain step). With D_f lagged and advection explicit the matrix
// diag(phi) - theta dt L is symmetric positive definite, and with theta = 1 an M-matrix (no
// new extrema): conjugate gradients with an incomplete Cholesky preconditioner (natural
// ordering, so its sweeps are in a fixed order), which cuts the iterations several-fold on the
// stiff operator the h^2/12 cap makes inside fractures. Row-major storage lets Eigen run the
// matrix-vector products on all threads, row by row, with the same bits for any thread count.
class ImplicitSolver final : public PressureField {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  ImplicitSolver(int nx, int ny, double dx, double dy, GasParams p, GasBoundary bc, double theta,
                 double tol, FaceTable faces)
      : PressureField(nx, ny, dx, dy, p, bc, std::move(faces)),
        theta_(theta),
        tol_(tol),
        a_(static_cast<Eigen::Index>(nx) * ny, static_cast<Eigen::Index>(nx) * ny) {}

  // Crank-Nicolson (theta < 1) is not L-stable: a step far beyond the diffusion time of a cell
  // overshoots (a long gas step gave 5e5 Pa against a 3e5 Pa inlet). Its explicit half keeps
  // every coefficient non-negative, and so the scheme free of new extrema, while
  // (1 - theta) dt <= the explicit limit; the update is cut into that many theta steps. At
  // theta = 1 (the default) this is one step, as before.
  GasStepStats advance(const MediumFields& m, double t, double dt) override {
    take_medium(m.rho_s);
    long parts = 1;
    if (theta_ < 1.0) {
      // explicit_limit is the smaller of the diffusive and advective limits, cell by cell; the
      // advective part is far below the diffusive one at grain speeds.
      const double limit = explicit_limit(m);
      const double need = (1.0 - theta_) * dt / limit;
      constexpr double kMaxParts = 1e6;
      if (need > kMaxParts)
        throw std::runtime_error(
            "gas.theta = " + std::to_string(theta_) + " would need " + std::to_string(need) +
            " Crank-Nicolson steps for one gas update of " + std::to_string(dt) +
            " s to stay within the pressure bounds (at most 1e6); use gas.theta = 1 or a "
            "shorter gas.update_interval");
      if (need > 1.0) parts = static_cast<long>(std::ceil(need));
    }
    GasStepStats total;
    for (long k = 0; k < parts; ++k) {
      const double t0 = t + dt * static_cast<double>(k) / static_cast<double>(parts);
      const double t1 = t + dt * static_cast<double>(k + 1) / static_cast<double>(parts);
      const GasStepStats st = theta_step(m, t0, parts == 1 ? dt : t1 - t0);
      total.substeps += st.substeps;
      total.iterations += st.iterations;
      total.residual = std::max(total.residual, st.residual);
    }
    return total;
  }

 private:
  GasStepStats theta_step(const MediumFields& m, double t, double dt) {
    const int nx = nx_, ny = ny_;
    const std::size_t n = p_.size();
    const double p_in0 = bc_.inlet_pressure(t), p_in1 = bc_.inlet_pressure(t + dt);
    const double p_out = bc_.p0;
    const double cx = 1.0 / (dx_ * dx_), cy = 1.0 / (dy_ * dy_), cb = 2.0 / (dy_ * dy_);
    const double cbx = 2.0 / (dx_ * dx_);
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(n)), guess(static_cast<Eigen::Index>(n));
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(5 * n);
    const FaceTable& ft = faces_;
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = p_.index(i, j);
        const double pc = p_.data[c];
        double diag = phi_.data[c], lp = 0.0, adv = 0.0;
        if (!all_inside_ && !cell_in(c)) {  // outside the domain: P' = P
          trip.emplace_back(c, c, diag);
          rhs[c] = diag * pc;
          guess[c] = pc;
          continue;
        }
        // w = 1 / h^2 for the diffusive flux, 1 / h for the advective one (h the cell size
        // across the face): both turn a face flux density into a change of the cell content.
        auto link = [&](std::size_t b, double w, double w_adv, double u_face, bool c_is_left) {
          const double d = face_d(c, b) * w;
          diag += theta_ * dt * d;
          trip.emplace_back(c, b, -theta_ * dt * d);
          lp += d * (p_.data[b] - pc);
          // Advective flux from c into b (u_face > 0 points from left/below to right/above).
          const double un = c_is_left ? u_face : -u_face;
          adv += w_adv * un * (un > 0.0 ? phi_.data[c] * pc : phi_.data[b] * p_.data[b]);
        };
        const double ax = 1.0 / dx_, ay = 1.0 / dy_;
        const FaceKind fw = ft.x_face(i, j), fe = ft.x_face(i + 1, j);
        const FaceKind fs = ft.y_face(i, j), fn = ft.y_face(i, j + 1);
        constexpr FaceKind inner = FaceKind::interior;
        if (fw == inner) link(c - 1, cx, ax, 0.5 * (m.ux.data[c] + m.ux.data[c - 1]), false);
        if (fe == inner) link(c + 1, cx, ax, 0.5 * (m.ux.data[c] + m.ux.data[c + 1]), true);
        if (fs == inner) link(c - nx, cy, ay, 0.5 * (m.uy.data[c] + m.uy.data[c - nx]), false);
        if (fn == inner) link(c + nx, cy, ay, 0.5 * (m.uy.data[c] + m.uy.data[c + nx]), true);
        // Open faces, half a cell away, with D lagged from the step's start (shared by both
        // halves of the theta step); the boundary value at the step's end on the implicit half.
        double bnd = 0.0;
        auto open = [&](FaceKind k, double w) {
          if (k != FaceKind::inlet && k != FaceKind::outlet) return;
          const bool in = k == FaceKind::inlet;
          const double d = boundary_d(c, in ? p_in0 : p_out);
          diag += theta_ * dt * d * w;
          bnd += theta_ * dt * d * w * (in ? p_in1 : p_out);
          lp += d * w * ((in ? p_in0 : p_out) - pc);
        };
        // At the table's gaps, where it has them: 1 / (gap h) in place of 2 / h^2.
        const bool g = ft.gaps();
        open(fw, g ? 1.0 / (ft.x_gap_at(i, j) * dx_) : cbx);
        open(fe, g ? 1.0 / (ft.x_gap_at(i + 1, j) * dx_) : cbx);
        open(fs, g ? 1.0 / (ft.y_gap_at(i, j) * dy_) : cb);
        open(fn, g ? 1.0 / (ft.y_gap_at(i, j + 1) * dy_) : cb);
        trip.emplace_back(c, c, diag);
        rhs[c] = phi_.data[c] * pc + (1.0 - theta_) * dt * lp - dt * adv + bnd;
        guess[c] = pc;
      }
    }
    a_.setFromTriplets(trip.begin(), trip.end());
    cg_.setTolerance(tol_);
    cg_.setMaxIterations(std::max<int>(1000, static_cast<int>(2 * n)));
    cg_.compute(a_);
    Eigen::VectorXd x = cg_.solveWithGuess(rhs, guess);
    // Boundary fluxes of the theta step, for the mass balance: into the domain at the inlet,
    // out of it at the outlet, face by face in the table's order.
    double in_x = 0.0, out_x = 0.0, in_y = 0.0, out_y = 0.0;
    for (const BoundaryFace& f : boundary_) {
      const std::size_t b = f.cell;
      const double half = f.gap;
      if (f.inlet)
        (f.x ? in_x : in_y) += boundary_d(b, p_in0) *
                               (theta_ * (p_in1 - x[b]) + (1 - theta_) * (p_in0 - p_.data[b])) /
                               half;
      else
        (f.x ? out_x : out_y) += boundary_d(b, p_out) *
                                 (theta_ * (x[b] - p_out) + (1 - theta_) * (p_.data[b] - p_out)) /
                                 half;
    }
    mass_in_ += in_y * dx_ * par_.gap * dt;
    mass_out_ += out_y * dx_ * par_.gap * dt;
    if (x_boundary_) {
      mass_in_ += in_x * dy_ * par_.gap * dt;
      mass_out_ += out_x * dy_ * par_.gap * dt;
    }
    for (std::size_t c = 0; c < n; ++c)
      if (all_inside_ || cell_in(c)) p_.data[c] = x[static_cast<Eigen::Index>(c)];
    return {1, static_cast<int>(cg_.iterations()), cg_.error()};
  }

  double theta_, tol_;
  Matrix a_;
  Eigen::ConjugateGradient<
      Matrix, Eigen::Lower | Eigen::Upper,
      Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>
      cg_;
};

}  // namespace

std::unique_ptr<PressureField> make_implicit_solver(int nx, int ny, double dx, double dy,
                                                    GasParams params, GasBoundary bc, double theta,
                                                    double tolerance, FaceTable faces) {
  return std::make_unique<ImplicitSolver>(nx, ny, dx, dy, params, bc, theta, tolerance,
                                          std::move(faces));
}

}  // namespace af
