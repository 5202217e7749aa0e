#pragma once
// gas/ may include core/ only: it knows nothing of grains (coupling/ joins the two).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/field2d.hpp"

namespace af {

// What the gas needs from the porous medium, on the gas grid (cell-centred, row 0 at the
// inlet): the solid fraction and the grid-averaged grain velocity. Filled by coupling/.
struct MediumFields {
  Field2D rho_s;   // 3D solid fraction
  Field2D ux, uy;  // m/s
};

// Boundary conditions (docs/model.md section 1): inlet y = 0 at P0 + P_I(t) with a linear ramp,
// outlet y = L at P0, sides sealed. Either end can be sealed (closed-box checks).
struct GasBoundary {
  double p0 = 1.0e5;         // Pa
  double p_injection = 0.0;  // Pa, P_I above P0
  double ramp_time = 0.0;    // s
  bool inlet_open = true;
  bool outlet_open = true;

  double inlet_pressure(double t) const {
    const double f = (ramp_time > 0.0 && t < ramp_time) ? t / ramp_time : 1.0;
    return p0 + p_injection * f;
  }
};

// What each face of the gas grid is: between two cells of the domain (interior), sealed (wall),
// or an open boundary held at the inlet or the outlet pressure half a cell beyond it. A face
// on the grid's edge, or between a cell of the domain and one outside it, is one of the last
// three; a face between two cells outside the domain is a wall. The domain's cell of an open
// face is the one inside (domain/ builds the table from the scene's shape).
enum class FaceKind : std::uint8_t { interior, wall, inlet, outlet };

struct FaceTable {
  int nx = 0, ny = 0;
  std::vector<FaceKind> x;           // (nx + 1) ny: face i of row j, left of cell (i, j)
  std::vector<FaceKind> y;           // nx (ny + 1): face j of column i, below cell (i, j)
  std::vector<std::uint8_t> inside;  // nx ny: 1 for a cell of the domain
  // m, per x and y face, where an open face's boundary value sits from its domain cell's centre
  // along the face's normal; empty: half a cell (the staircase), as for every grid-aligned edge.
  std::vector<double> x_gap, y_gap;

  FaceKind x_face(int i, int j) const {
    return x[static_cast<std::size_t>(j) * (nx + 1) + static_cast<std::size_t>(i)];
  }
  FaceKind y_face(int i, int j) const {
    return y[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)];
  }
  bool gaps() const { return !x_gap.empty(); }
  double x_gap_at(int i, int j) const {
    return x_gap[static_cast<std::size_t>(j) * (nx + 1) + static_cast<std::size_t>(i)];
  }
  double y_gap_at(int i, int j) const {
    return y_gap[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)];
  }
  bool in(int i, int j) const {
    return i >= 0 && j >= 0 && i < nx && j < ny &&
           inside[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)] != 0;
  }
};

// The channel's table: every cell inside, sides sealed, the inlet below row 0 and the outlet
// above row ny - 1 (a sealed end: walls).
FaceTable channel_faces(int nx, int ny, bool inlet_open, bool outlet_open);

struct GasParams {
  double viscosity = 18e-3;        // Pa s
  double grain_a = 70e-6;          // m, <r^3>/<r^2> for Carman-Kozeny
  double kappa_cap = 1e-6 / 12.0;  // m^2
  double gap = 1e-3;               // m, h (cell volume = dx dy h)
  bool linear = false;  // linearised: face coefficient kappa P0 / mu instead of kappa P / mu
};

}  // namespace af
