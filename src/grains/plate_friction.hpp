#pragma once

namespace af {

// Janssen + Coulomb friction with the plates (docs/model.md section 2):
//   F_max = gamma S_a (2 lambda P_par + rho_m g h),  S_a = pi a^2,
// with P_par = sum|F_I| / (2 pi a h) (column) or sum|F_I| / (4 pi a^2) (sphere). Both make
// F_max = c_el(a) sum|F_I| + c_w a^2, precomputed here so the kick does two multiplies.
struct PlateFriction {
  double el_per_radius = 0.0;  // column: gamma lambda / h (times a); sphere: stored in el_const
  double el_const = 0.0;       // sphere: gamma lambda / 2
  double weight_per_r2 = 0.0;  // gamma pi rho_m g h

  static PlateFriction make(bool column, double gamma, double gamma_lambda, double rho_m, double g,
                            double h) {
    PlateFriction p;
    if (column)
      p.el_per_radius = gamma_lambda / h;
    else
      p.el_const = 0.5 * gamma_lambda;
    p.weight_per_r2 = gamma * M_PI * rho_m * g * h;
    return p;
  }
  double f_max(double a, double sum_elastic) const {
    return (el_per_radius * a + el_const) * sum_elastic + weight_per_r2 * a * a;
  }
};

}  // namespace af
