#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>
#include "core/error.hpp"

#include "core/field2d.hpp"
#include "gas/gas_grid.hpp"

namespace af {

// Grids smaller than this run their stencil loops on one thread: with the threads waiting
// passively (aerofrac's default), each parallel region or barrier costs tens of microseconds,
// and an explicit update takes a dozen of them. Measured with the vectorised loops
// (BM_ExplicitGasGrid, bench/RESULTS.md): 2 threads lose below about 240 x 240 cells (167 x 167,
// the paper cell's grid: 0.75 ms an update against 0.53 on one thread) and gain from 334 x 334.
// Either way each cell is computed alone: same bits.
inline constexpr int kParallelCells = 65536;

// The most explicit sub-steps one update may take. The default scenes take 1-4; past this a
// key has made the gas stiff (gas.viscosity, gas.safety) or a grain impossibly fast, and the
// update throws GasStepError instead of running for hours (at a millisecond a sub-step on the
// paper's grid, the limit is an update of under two minutes).
inline constexpr double kMaxExplicitSubsteps = 1e5;
// After this many sub-steps of one update, a stop signal (core/signal_guard.hpp) gives the
// update up (StepInterrupted) instead of waiting for its end. No ordinary update gets there,
// so an ordinary stop still comes after a whole step.
inline constexpr int kInterruptibleSubsteps = 64;

// An update the gas cannot make within its limits: the run stops as unstable.
class GasStepError : public Error {
 public:
  explicit GasStepError(const std::string& what) : Error(what, ExitCode::failure) {}
};

struct GasStepStats {
  int substeps = 0;     // sub-steps taken (explicit; implicit at theta < 1)
  int iterations = 0;   // implicit solver iterations
  double residual = 0;  // implicit relative residual reached
};

// The pressure field and its time stepping, in conservative form:
//   d(phi P)/dt + div(phi P u) = div(P kappa/mu grad P),   phi = 1 - rho_s,
// finite volumes on the cell-centred grid. The stored quantity is the gas content q = phi P of
// each cell; fluxes are computed once per face, so the content changes only by what crosses
// the inlet and the outlet (tracked in mass_in / mass_out).
//
// Diffusive face flux: D_f (P_a - P_b) / h with D_f = kappa_f P_f / mu, kappa_f the harmonic
// mean of the two cells and P_f their arithmetic mean. Then D_f (P_a - P_b) is exactly
// kappa_f / (2 mu) (P_a^2 - P_b^2): the steady profile with P^2 linear in y is exact on any grid.
// Advective face flux: q of the upwind cell times the face velocity (mean of the two cells);
// grains cannot cross the walls, so no advection through the boundary.
//
// The domain is the face table's (gas/gas_grid.hpp): a face is interior, a wall (no flux), or an
// open boundary at the inlet or outlet pressure half a cell beyond it; cells outside the domain
// keep their pressure and count in no sum. Rows whose faces are the channel's interior run the
// vectorised loops; the others, and the boundary faces, are taken face by face, with the same
// expressions, so the channel's bits are those of the loops written for it alone.
class PressureField {
 public:
  // An empty table (nx = 0) is the channel's of `bc` (channel_faces).
  PressureField(int nx, int ny, double dx, double dy, GasParams params, GasBoundary bc,
                FaceTable faces = {});
  virtual ~PressureField() = default;

  // Advances from t to t + dt with the medium given (its rho_s replaces the previous one: the
  // gas content of each cell is kept, its pressure follows the new pore volume).
  virtual GasStepStats advance(const MediumFields& medium, double t, double dt) = 0;

  const Field2D& pressure() const { return p_; }
  Field2D& pressure() { return p_; }
  const Field2D& phi() const { return phi_; }
  const Field2D& kappa() const { return kappa_; }
  const GasBoundary& boundary() const { return bc_; }
  const GasParams& params() const { return par_; }
  const FaceTable& faces() const { return faces_; }
  double gas_mass() const;                       // integral of phi P over the cell volume (Pa m^3)
  double mass_in() const { return mass_in_; }    // through the inlet since the start (Pa m^3)
  double mass_out() const { return mass_out_; }  // through the outlet since the start
  // Sets phi from rho_s without moving gas (the initial medium).
  void set_medium(const Field2D& rho_s);
  // grad P at cell centres from face values (boundary faces at their Dirichlet value, sealed
  // ones at the cell's value), so that its integral telescopes to the boundary integral of P.
  void gradient(Field2D& gx, Field2D& gy, double t) const;
  // The explicit stability limit dt of the current state (s).
  double explicit_limit(const MediumFields& medium) const;
  // Checkpoint restore: puts back the whole state the next advance() depends on (the gas
  // content is phi P with the phi of the last medium, so phi is state, not derived). Throws
  // std::invalid_argument when a field's size differs from the grid's.
  void restore_state(const Field2D& p, const Field2D& phi, const Field2D& kappa, double mass_in,
                     double mass_out);

 protected:
  // Updates phi and kappa from rho_s and converts the stored content to pressure.
  void take_medium(const Field2D& rho_s);
  double face_d(std::size_t a, std::size_t b) const;   // D_f between two cells
  double boundary_d(std::size_t a, double p_b) const;  // D_f between a cell and a boundary value

  // An open face of the domain: the face's index (in the x or the y face array), its cell (the
  // domain's), inlet or outlet, and whether the domain's cell lies on the face's high side
  // (right of an x face, above a y face), where a flux across it in +x or +y enters the domain.
  struct BoundaryFace {
    std::size_t face, cell;
    bool x, inlet, cell_high;
    double gap;  // m, from the cell's centre to the boundary value (half a cell, or the table's)
  };
  bool x_row_plain(int j) const { return plain_x_[static_cast<std::size_t>(j)] != 0; }
  bool y_row_plain(int j) const { return plain_y_[static_cast<std::size_t>(j)] != 0; }
  bool cell_in(std::size_t c) const { return faces_.inside[c] != 0; }

  int nx_, ny_;
  double dx_, dy_;
  GasParams par_;
  GasBoundary bc_;
  FaceTable faces_;
  // Row j's x faces are the channel's (sides walls, the rest interior, every cell inside);
  // y face row j is all interior. The boundary faces: x faces first, then y faces, row by row.
  std::vector<std::uint8_t> plain_x_, plain_y_;
  std::vector<BoundaryFace> boundary_;
  bool all_inside_ = true;
  bool x_boundary_ = false;  // an open x face exists (never in the channel)
  Field2D p_, phi_, kappa_;
  double mass_in_ = 0.0, mass_out_ = 0.0;
};

std::unique_ptr<PressureField> make_explicit_solver(int nx, int ny, double dx, double dy,
                                                    GasParams params, GasBoundary bc, double safety,
                                                    FaceTable faces = {});
std::unique_ptr<PressureField> make_implicit_solver(int nx, int ny, double dx, double dy,
                                                    GasParams params, GasBoundary bc, double theta,
                                                    double tolerance, FaceTable faces = {});

}  // namespace af
