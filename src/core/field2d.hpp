#pragma once
// core/ includes only the standard library. Everything else may include core/.
#include <cstddef>
#include <vector>

namespace af {

// A scalar field on a regular cell-centred grid over the Hele-Shaw cell, SI units.
// Cell (i, j) has its centre at x = (i + 0.5) dx, y = (j + 0.5) dy; row j = 0 touches the inlet
// (y = 0), row ny - 1 the outlet (y = L). Row-major: index = j * nx + i.
struct Field2D {
  int nx = 0;
  int ny = 0;
  double dx = 0.0;  // m
  double dy = 0.0;  // m
  std::vector<double> data;

  Field2D() = default;
  Field2D(int nx_, int ny_, double dx_, double dy_, double value = 0.0)
      : nx(nx_), ny(ny_), dx(dx_), dy(dy_), data(static_cast<std::size_t>(nx_) * ny_, value) {}

  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
  double& operator()(int i, int j) { return data[index(i, j)]; }
  double operator()(int i, int j) const { return data[index(i, j)]; }
  std::size_t size() const { return data.size(); }
};

}  // namespace af
