#pragma once
#include <cmath>

namespace af {

// Contact laws are small evaluators (HOOMD's pattern): the one neighbour loop in contacts.hpp is
// a template over them and the compiler inlines the formula. Each returns the normal force
// along n (positive pushes the grains apart) given the overlap, the normal relative velocity
// vn = (v_i - v_j) . n (negative when approaching) and the pair's effective mass.

// The model's law: linear spring k delta and a dashpot eta chosen so that every pair, whatever
// its masses, has the same restitution e: eta = 2 zeta sqrt(k m_eff).
struct SpringDashpot {
  double k = 0.0;
  double two_zeta_sqrt_k = 0.0;  // 2 zeta sqrt(k)

  static double zeta_from_restitution(double e) {
    if (e >= 1.0) return 0.0;
    const double l = std::log(e);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }
  static SpringDashpot from_restitution(double k, double e) {
    return {k, 2.0 * zeta_from_restitution(e) * std::sqrt(k)};
  }
  double elastic(double overlap) const { return k * overlap; }
  // Dashpot coefficient of a pair (N s/m); masses never change, so the neighbour list stores it.
  double damping_coefficient(double m_eff) const { return two_zeta_sqrt_k * std::sqrt(m_eff); }
  double damping(double vn, double m_eff) const { return -damping_coefficient(m_eff) * vn; }
};

// LAMMPS gran/hooke (the benchmark peer): damping force m_eff gamma_n v_n.
struct HookeMassDamped {
  double k = 0.0;
  double gamma_n = 0.0;  // 1/s
  double elastic(double overlap) const { return k * overlap; }
  double damping_coefficient(double m_eff) const { return gamma_n * m_eff; }
  double damping(double vn, double m_eff) const { return -damping_coefficient(m_eff) * vn; }
};

// Contact time of a damped linear pair (docs/model.md sections 2 and 7).
inline double contact_time(double k, double eta, double m_eff) {
  const double w2 = k / m_eff - (eta / (2.0 * m_eff)) * (eta / (2.0 * m_eff));
  return M_PI / std::sqrt(w2);
}

}  // namespace af
