#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

namespace af {

// Contact laws are small evaluators (HOOMD's pattern): the one neighbour loop in contacts.hpp is
// a template over them and the compiler inlines the formula; everything else that needs the law
// (the per-pair cache, the elastic energy, the time step) asks the law too, so a law is added in
// this file alone. A law provides:
//
//   kUsesRadius                       whether force() and energy() read r_eff (when false the
//                                     loop does not compute it)
//   pair_coefficient(m_eff)           the per-pair number the neighbour list stores at each
//                                     build (masses never change): the dashpot's coefficient
//   force(overlap, vn, coef, r_eff)   the normal force along n (positive pushes the grains
//                                     apart) and its elastic part, for a touching pair
//   energy(overlap, r_eff)            the elastic energy stored in the contact (J)
//   contact_time(m_eff, r_eff)        the duration of a head-on contact of such a pair (s),
//                                     which sets dt = t_c / n
//
// with vn = (v_i - v_j) . n, n the unit vector from j to i (vn < 0 when approaching), m_eff =
// m_i m_j / (m_i + m_j) and r_eff = r_i r_j / (r_i + r_j). A wall is a grain of infinite mass
// and radius: m_eff = m_i, r_eff = r_i. Every expression is symmetric in i and j, so that a pair
// evaluated from j's side gives exactly minus the force (contacts.hpp relies on it).

struct NormalForce {
  double total = 0.0;    // N, along n
  double elastic = 0.0;  // N, its elastic part (P_par sums these)
};

// Contact time of a damped linear pair (docs/model.md sections 2 and 7).
inline double contact_time(double k, double eta, double m_eff) {
  const double w2 = k / m_eff - (eta / (2.0 * m_eff)) * (eta / (2.0 * m_eff));
  return M_PI / std::sqrt(w2);
}

// A linear spring k delta with a dashpot whose coefficient the law (Law, below) gives per pair:
// the model's law and the benchmark peer's differ only there.
template <class Law>
struct LinearSpring {
  static constexpr bool kUsesRadius = false;
  NormalForce force(double overlap, double vn, double eta, double) const {
    const double e = self().k * overlap;
    return {e - eta * vn, e};
  }
  double energy(double overlap, double) const { return 0.5 * self().k * overlap * overlap; }
  double contact_time(double m_eff, double) const {
    return af::contact_time(self().k, self().pair_coefficient(m_eff), m_eff);
  }

 private:
  const Law& self() const { return static_cast<const Law&>(*this); }
};

// The model's law: linear spring k delta and a dashpot eta chosen so that every pair, whatever
// its masses, has the same restitution e: eta = 2 zeta sqrt(k m_eff).
struct SpringDashpot : LinearSpring<SpringDashpot> {
  double k = 0.0;                // N/m
  double two_zeta_sqrt_k = 0.0;  // 2 zeta sqrt(k)

  static double zeta_from_restitution(double e) {
    if (e >= 1.0) return 0.0;
    const double l = std::log(e);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }
  static SpringDashpot from_restitution(double k, double e) {
    return {{}, k, 2.0 * zeta_from_restitution(e) * std::sqrt(k)};
  }
  double pair_coefficient(double m_eff) const { return two_zeta_sqrt_k * std::sqrt(m_eff); }
};

// LAMMPS's gran/hooke (the benchmark peer): a damping force m_eff gamma_n v_n. A pair separating
// faster than its spring pushes pulls, as in Debian 12's LAMMPS (29 Sep 2021; later versions
// clamp the force at zero).
struct HookeMassDamped : LinearSpring<HookeMassDamped> {
  double k = 0.0;        // N/m
  double gamma_n = 0.0;  // 1/s
  double pair_coefficient(double m_eff) const { return gamma_n * m_eff; }
};

// Hertz's normal force with Tsuji's dashpot, as LAMMPS's `pair_style granular` writes them
// (`hertz kn e damping tsuji`): with the contact radius a = sqrt(r_eff delta),
//   F = kn a delta - alpha sqrt(m_eff kn a) vn,
// an elastic force growing as delta^(3/2) and a dashpot growing as delta^(1/4), so that the
// restitution does not depend on the impact speed (Tsuji et al., Powder Technol. 71, 239,
// 1992). LAMMPS takes alpha from Tsuji's polynomial fit in e (tsuji_fit_alpha), which gives a
// restitution of 0.62 for e = 0.5 and 0.85 for e = 0.8 (measured in tests/physics); the model's
// law takes the alpha whose collision has the restitution e (alpha_for_restitution). No
// tangential force, as in the model's linear law. Its contact time depends on
// how deep the contact goes: contact_time is that of an undamped contact whose deepest overlap
// is ref_overlap (damping lengthens it, so dt stays on the safe side for contacts that deep).
struct HertzTsuji {
  static constexpr bool kUsesRadius = true;
  double kn = 0.0;           // N/m^2
  double alpha = 0.0;        // Tsuji's damping factor of the restitution
  double ref_overlap = 0.0;  // m, the overlap whose contact time sets dt

  // LAMMPS's alpha for `damping tsuji` with restitution e.
  static double tsuji_fit_alpha(double e) {
    return 1.2728 +
           e * (-4.2783 + e * (11.087 + e * (-22.348 + e * (27.467 + e * (-18.022 + e * 4.8218)))));
  }
  // The restitution of a head-on contact under x'' = -x^(3/2) - alpha x^(1/4) x' (the law in
  // units where m_eff = K = 1, entering at speed 1: by the law's scaling the answer holds at any
  // speed, mass and stiffness), by fourth-order Runge-Kutta to the end of the contact.
  static double restitution_of(double alpha) {
    auto acc = [alpha](double x, double v) {
      const double s = std::sqrt(std::max(x, 0.0));
      return -(x > 0.0 ? x * s : 0.0) - alpha * std::sqrt(s) * v;
    };
    const double h = 2e-4;
    double x = 0.0, v = 1.0;
    for (int i = 0; i < 1000000; ++i) {
      const double k1x = v, k1v = acc(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
      const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      if (xn <= 0.0 && i > 0) return -(v + (vn - v) * x / (x - xn));  // v where x crosses 0
      x = xn, v = vn;
    }
    return 0.0;  // no separation within the integration
  }
  // The alpha whose contact has restitution e (0 < e <= 1), by bisection on restitution_of,
  // which falls from 1 as alpha grows.
  static double alpha_for_restitution(double e) {
    if (e >= 1.0) return 0.0;
    double lo = 0.0, hi = 1.0;
    while (restitution_of(hi) > e && hi < 1e3) hi *= 2.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (restitution_of(mid) > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  double pair_coefficient(double m_eff) const { return alpha * std::sqrt(m_eff * kn); }
  NormalForce force(double overlap, double vn, double c, double r_eff) const {
    const double a = std::sqrt(r_eff * overlap);
    const double e = kn * a * overlap;
    return {e - c * std::sqrt(a) * vn, e};
  }
  double energy(double overlap, double r_eff) const {
    return 0.4 * kn * std::sqrt(r_eff * overlap) * overlap * overlap;
  }
  // m x'' = -K x^(3/2), K = kn sqrt(r_eff), from x = 0 at speed v0 to x = d and back:
  // t_c = 2 I d / v0 with (2/5) K d^(5/2) = m v0^2 / 2 and I = int_0^1 (1 - s^(5/2))^(-1/2) ds
  //     = sqrt(pi) Gamma(7/5) / Gamma(9/10).
  double contact_time(double m_eff, double r_eff) const {
    const double I = std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9);
    const double K = kn * std::sqrt(r_eff), d = ref_overlap;
    const double v0 = std::sqrt(0.8 * K * std::pow(d, 2.5) / m_eff);
    return 2.0 * I * d / v0;
  }
};

using ContactLaw = std::variant<SpringDashpot, HookeMassDamped, HertzTsuji>;

// The model's laws from its keys: grains.contact_law ("linear" or "hertz"), the stiffness k
// (N/m), the restitution e and the mean diameter d (m). The Hertz law is matched to the linear
// one at the overlap the stiffness is chosen for, 2% of d (docs/model.md, section 2): between two
// grains of the mean size (r_eff = d / 4) it pushes k delta at delta = 0.02 d, less below and
// more above; that overlap also sets its contact time.
inline constexpr double kHertzMatchOverlap = 0.02;  // of the mean diameter
inline ContactLaw make_contact_law(const std::string& kind, double k, double e, double d) {
  if (kind == "hertz") {
    const double ref = kHertzMatchOverlap * d;
    return HertzTsuji{k / std::sqrt(0.25 * d * ref), HertzTsuji::alpha_for_restitution(e), ref};
  }
  return SpringDashpot::from_restitution(k, e);
}

inline double law_contact_time(const ContactLaw& law, double m_eff, double r_eff) {
  return std::visit([&](const auto& l) { return l.contact_time(m_eff, r_eff); }, law);
}

}  // namespace af
