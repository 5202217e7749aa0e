#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "gas/permeability.hpp"
#include "gas/pressure_solver.hpp"

namespace af {

FaceTable channel_faces(int nx, int ny, bool inlet_open, bool outlet_open) {
  FaceTable t;
  t.nx = nx, t.ny = ny;
  t.inside.assign(static_cast<std::size_t>(nx) * ny, 1);
  t.x.assign(static_cast<std::size_t>(nx + 1) * ny, FaceKind::interior);
  t.y.assign(static_cast<std::size_t>(nx) * (ny + 1), FaceKind::interior);
  for (int j = 0; j < ny; ++j) {
    t.x[static_cast<std::size_t>(j) * (nx + 1)] = FaceKind::wall;
    t.x[static_cast<std::size_t>(j) * (nx + 1) + nx] = FaceKind::wall;
  }
  for (int i = 0; i < nx; ++i) {
    t.y[static_cast<std::size_t>(i)] = inlet_open ? FaceKind::inlet : FaceKind::wall;
    t.y[static_cast<std::size_t>(ny) * nx + i] = outlet_open ? FaceKind::outlet : FaceKind::wall;
  }
  return t;
}

PressureField::PressureField(int nx, int ny, double dx, double dy, GasParams params, GasBoundary bc,
                             FaceTable faces)
    : nx_(nx),
      ny_(ny),
      dx_(dx),
      dy_(dy),
      par_(params),
      bc_(bc),
      faces_(faces.nx == 0 ? channel_faces(nx, ny, bc.inlet_open, bc.outlet_open)
                           : std::move(faces)),
      p_(nx, ny, dx, dy, bc.p0),
      phi_(nx, ny, dx, dy, 1.0),
      kappa_(nx, ny, dx, dy, params.kappa_cap) {
  if (faces_.nx != nx || faces_.ny != ny ||
      faces_.inside.size() != static_cast<std::size_t>(nx) * ny ||
      faces_.x.size() != static_cast<std::size_t>(nx + 1) * ny ||
      faces_.y.size() != static_cast<std::size_t>(nx) * (ny + 1))
    throw std::invalid_argument("the gas grid's face table is not of its " + std::to_string(nx) +
                                " x " + std::to_string(ny) + " cells");
  plain_x_.assign(static_cast<std::size_t>(ny), 1);
  plain_y_.assign(static_cast<std::size_t>(ny) + 1, 1);
  for (int j = 0; j < ny; ++j) {
    bool plain = faces_.x_face(0, j) == FaceKind::wall && faces_.x_face(nx, j) == FaceKind::wall;
    for (int i = 1; i < nx; ++i) plain = plain && faces_.x_face(i, j) == FaceKind::interior;
    for (int i = 0; i < nx; ++i) plain = plain && faces_.in(i, j);
    plain_x_[static_cast<std::size_t>(j)] = plain;
    for (int i = 0; i <= nx; ++i) {
      const FaceKind k = faces_.x_face(i, j);
      if (k != FaceKind::inlet && k != FaceKind::outlet) continue;
      const bool high = faces_.in(i, j);
      boundary_.push_back({static_cast<std::size_t>(j) * (nx + 1) + i,
                           p_.index(high ? i : i - 1, j), true, k == FaceKind::inlet, high,
                           faces_.gaps() ? faces_.x_gap_at(i, j) : 0.5 * dx});
      x_boundary_ = true;
    }
  }
  for (int j = 0; j <= ny; ++j) {
    bool plain = true;
    for (int i = 0; i < nx; ++i) {
      const FaceKind k = faces_.y_face(i, j);
      plain = plain && k == FaceKind::interior;
      if (k != FaceKind::inlet && k != FaceKind::outlet) continue;
      const bool high = faces_.in(i, j);
      boundary_.push_back({static_cast<std::size_t>(j) * nx + i, p_.index(i, high ? j : j - 1),
                           false, k == FaceKind::inlet, high,
                           faces_.gaps() ? faces_.y_gap_at(i, j) : 0.5 * dy});
    }
    plain_y_[static_cast<std::size_t>(j)] = plain;
  }
  for (std::uint8_t c : faces_.inside) all_inside_ = all_inside_ && c != 0;
}

void PressureField::set_medium(const Field2D& rho_s) {
  take_medium(rho_s);
  std::fill(p_.data.begin(), p_.data.end(), bc_.p0);
}

void PressureField::restore_state(const Field2D& p, const Field2D& phi, const Field2D& kappa,
                                  double mass_in, double mass_out) {
  for (const Field2D* f : {&p, &phi, &kappa})
    if (f->nx != nx_ || f->ny != ny_ || f->size() != p_.size())
      throw std::invalid_argument("gas state of " + std::to_string(f->nx) + " x " +
                                  std::to_string(f->ny) + " cells for a grid of " +
                                  std::to_string(nx_) + " x " + std::to_string(ny_));
  p_.data = p.data;
  phi_.data = phi.data;
  kappa_.data = kappa.data;
  mass_in_ = mass_in;
  mass_out_ = mass_out;
}

void PressureField::take_medium(const Field2D& rho_s) {
  const std::size_t n = p_.size();
  // A cell outside the domain keeps its pressure and its medium: no gas enters it.
  const std::uint8_t* inside = all_inside_ ? nullptr : faces_.inside.data();
#pragma omp parallel for schedule(static) if (nx_ * ny_ >= kParallelCells)
  for (std::size_t c = 0; c < n; ++c) {
    if (inside && !inside[c]) continue;
    // The cell keeps its gas content q = phi P; the pressure follows the new pore volume. phi
    // is floored at 0.05 so that a transiently overfilled cell cannot divide by zero.
    const double q = phi_.data[c] * p_.data[c];
    const double rs = std::clamp(rho_s.data[c], 0.0, 0.95);
    phi_.data[c] = 1.0 - rs;
    kappa_.data[c] = carman_kozeny(rs, par_.grain_a, par_.kappa_cap);
    p_.data[c] = q / phi_.data[c];
  }
}

double PressureField::face_d(std::size_t a, std::size_t b) const {
  const double ka = kappa_.data[a], kb = kappa_.data[b];
  const double kf = 2.0 * ka * kb / (ka + kb);
  const double pf = par_.linear ? bc_.p0 : 0.5 * (p_.data[a] + p_.data[b]);
  return kf * pf / par_.viscosity;
}

double PressureField::boundary_d(std::size_t a, double p_b) const {
  const double pf = par_.linear ? bc_.p0 : 0.5 * (p_.data[a] + p_b);
  return kappa_.data[a] * pf / par_.viscosity;
}

double PressureField::gas_mass() const {
  // Summed row by row in a fixed order: the same bits for any thread count.
  double m = 0.0;
  if (all_inside_)
    for (std::size_t c = 0; c < p_.size(); ++c) m += phi_.data[c] * p_.data[c];
  else
    for (std::size_t c = 0; c < p_.size(); ++c)
      if (cell_in(c)) m += phi_.data[c] * p_.data[c];
  return m * dx_ * dy_ * par_.gap;
}

void PressureField::gradient(Field2D& gx, Field2D& gy, double t) const {
  gx = Field2D(nx_, ny_, dx_, dy_);
  gy = Field2D(nx_, ny_, dx_, dy_);
  const double p_in = bc_.inlet_pressure(t), p_out = bc_.p0;
  const int nx = nx_, ny = ny_;
  const double dx = dx_, dy = dy_;
  const double* __restrict p = p_.data.data();
  double* __restrict gxa = gx.data.data();
  double* __restrict gya = gy.data.data();
  const FaceTable& ft = faces_;
  // A face's value: the mean of its two cells, the boundary's pressure, or at a wall the
  // cell's own. A boundary value at a gap other than half a cell (`half_over_gap` != 1) is
  // carried to the face along the line from the cell.
  auto face_value = [=, &ft](FaceKind k, double pc, std::size_t nb, double half_over_gap) {
    switch (k) {
      case FaceKind::interior:
        return 0.5 * (pc + p[nb]);
      case FaceKind::inlet:
        return ft.gaps() ? pc + (p_in - pc) * half_over_gap : p_in;
      case FaceKind::outlet:
        return ft.gaps() ? pc + (p_out - pc) * half_over_gap : p_out;
      default:
        return pc;
    }
  };
  auto x_ratio = [=, &ft](int i, int j) { return ft.gaps() ? 0.5 * dx / ft.x_gap_at(i, j) : 1.0; };
  auto y_ratio = [=, &ft](int i, int j) { return ft.gaps() ? 0.5 * dy / ft.y_gap_at(i, j) : 1.0; };
  // Cell (i, j) from its four face values, the same expressions for every cell; the interior of
  // a plain row runs without the face tests, so that it vectorises (the same bits, lane by lane).
  auto cell = [=, &ft](int i, int j) {
    const std::size_t c = static_cast<std::size_t>(j) * nx + i;
    const double pc = p[c];
    const double w = face_value(ft.x_face(i, j), pc, c - 1, x_ratio(i, j));
    const double e = face_value(ft.x_face(i + 1, j), pc, c + 1, x_ratio(i + 1, j));
    const double s = face_value(ft.y_face(i, j), pc, c - nx, y_ratio(i, j));
    const double n = face_value(ft.y_face(i, j + 1), pc, c + nx, y_ratio(i, j + 1));
    gxa[c] = (e - w) / dx;
    gya[c] = (n - s) / dy;
  };
#pragma omp parallel for schedule(static) if (nx_ * ny_ >= kParallelCells)
  for (int j = 0; j < ny; ++j) {
    if (!x_row_plain(j) || !y_row_plain(j) || !y_row_plain(j + 1) || nx < 3) {
      for (int i = 0; i < nx; ++i) cell(i, j);
      continue;
    }
    cell(0, j);
    const std::size_t r = static_cast<std::size_t>(j) * nx;
    for (int i = 1; i < nx - 1; ++i) {
      const std::size_t c = r + i;
      const double pc = p[c];
      const double w = 0.5 * (pc + p[c - 1]), e = 0.5 * (pc + p[c + 1]);
      const double s = 0.5 * (pc + p[c - nx]), n = 0.5 * (pc + p[c + nx]);
      gxa[c] = (e - w) / dx;
      gya[c] = (n - s) / dy;
    }
    cell(nx - 1, j);
  }
}

double PressureField::explicit_limit(const MediumFields& medium) const {
  // D_f grows with the face pressure, and within one call's sub-steps the pressure can rise up
  // to the largest value in the field or at the inlet (a step of P_I at t = 0 reaches the first
  // cells within one sub-step). The limit is therefore taken with every face at that bound:
  // exact where it binds in a run (the open fractures, which hold nearly the inlet pressure),
  // conservative elsewhere.
  double p_bound = bc_.p0 + bc_.p_injection;
  for (double p : p_.data) p_bound = std::max(p_bound, p);
  const double pf = par_.linear ? bc_.p0 : p_bound;
  const int nx = nx_, ny = ny_;
  const double dx = dx_, dy = dy_, visc = par_.viscosity;
  const double* __restrict kap = kappa_.data.data();
  const FaceTable& ft = faces_;
  const double* __restrict phi = phi_.data.data();
  const double* __restrict ux = medium.ux.data.data();
  const double* __restrict uy = medium.uy.data.data();
  // Each cell's two bounds, the diffusive one and the advective one (HUGE_VAL where a cell
  // sets none), in a row buffer, the interior without the edge tests so that it vectorises; the
  // row's minimum is then taken in cell order with std::min, as one loop over the cells would.
  auto diffusive = [=](int i, int j, double sum) {
    const std::size_t c = static_cast<std::size_t>(j) * nx + i;
    const double d = sum * (pf / visc);
    return d > 0.0 ? phi[c] / d : HUGE_VAL;
  };
  auto advective = [=](std::size_t c) {
    const double u = std::abs(ux[c]) / dx + std::abs(uy[c]) / dy;
    return u > 0.0 ? 1.0 / u : HUGE_VAL;
  };
  auto kf = [=](std::size_t c, std::size_t b) { return 2.0 * kap[c] * kap[b] / (kap[c] + kap[b]); };
  // A cell outside the domain sets no bound (its faces are walls: the sum stays 0).
  auto edge_sum = [=, &ft](int i, int j) {
    const std::size_t c = static_cast<std::size_t>(j) * nx + i;
    const FaceKind w = ft.x_face(i, j), e = ft.x_face(i + 1, j);
    const FaceKind s = ft.y_face(i, j), n = ft.y_face(i, j + 1);
    auto open = [](FaceKind k) { return k == FaceKind::inlet || k == FaceKind::outlet; };
    double sum = 0.0;
    if (!ft.in(i, j)) return sum;
    if (w == FaceKind::interior) sum += kf(c, c - 1) / (dx * dx);
    if (e == FaceKind::interior) sum += kf(c, c + 1) / (dx * dx);
    if (s == FaceKind::interior) sum += kf(c, c - nx) / (dy * dy);
    if (n == FaceKind::interior) sum += kf(c, c + nx) / (dy * dy);
    // Boundary values sit half a cell away, or at the table's gap.
    const bool g = ft.gaps();
    if (open(w)) sum += kap[c] / ((g ? ft.x_gap_at(i, j) : 0.5 * dx) * dx);
    if (open(e)) sum += kap[c] / ((g ? ft.x_gap_at(i + 1, j) : 0.5 * dx) * dx);
    if (open(s)) sum += kap[c] / ((g ? ft.y_gap_at(i, j) : 0.5 * dy) * dy);
    if (open(n)) sum += kap[c] / ((g ? ft.y_gap_at(i, j + 1) : 0.5 * dy) * dy);
    return sum;
  };
  double limit = HUGE_VAL;
#pragma omp parallel if (nx_ * ny_ >= kParallelCells)
  {
    std::vector<double> bd(static_cast<std::size_t>(nx)), ba(static_cast<std::size_t>(nx));
    double* __restrict bdp = bd.data();
    double* __restrict bap = ba.data();
#pragma omp for schedule(static) reduction(min : limit)
    for (int j = 0; j < ny; ++j) {
      const std::size_t r = static_cast<std::size_t>(j) * nx;
      if (!x_row_plain(j) || !y_row_plain(j) || !y_row_plain(j + 1) || nx < 3) {
        for (int i = 0; i < nx; ++i) bdp[i] = diffusive(i, j, edge_sum(i, j));
      } else {
        bdp[0] = diffusive(0, j, edge_sum(0, j));
#pragma omp simd
        for (int i = 1; i < nx - 1; ++i) {
          const std::size_t c = r + i;
          double sum = 0.0;
          sum += kf(c, c - 1) / (dx * dx);
          sum += kf(c, c + 1) / (dx * dx);
          sum += kf(c, c - nx) / (dy * dy);
          sum += kf(c, c + nx) / (dy * dy);
          bdp[i] = diffusive(i, j, sum);
        }
        bdp[nx - 1] = diffusive(nx - 1, j, edge_sum(nx - 1, j));
      }
#pragma omp simd
      for (int i = 0; i < nx; ++i) bap[i] = advective(r + i);
      double l = limit;
      for (int i = 0; i < nx; ++i) l = std::min(std::min(l, bdp[i]), bap[i]);
      limit = l;
    }
  }
  return limit;
}

}  // namespace af
