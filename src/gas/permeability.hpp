#pragma once
#include <algorithm>

namespace af {

// Carman-Kozeny, kappa = a^2 phi^3 / (45 rho_s^2), capped at the open-gap value h^2/12: inside
// an open fracture the gas flows as in an empty Hele-Shaw cell (docs/model.md section 3).
inline double carman_kozeny(double rho_s, double a, double cap) {
  if (rho_s <= 0.0) return cap;
  const double phi = 1.0 - rho_s;
  return std::min(cap, a * a * phi * phi * phi / (45.0 * rho_s * rho_s));
}

}  // namespace af
