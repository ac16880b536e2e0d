#pragma once
// Two-relaxation-time collision (Ginzburg, Verhaeghe & d'Humieres 2008), with the Guo et al. (2002)
// body-force term split into its symmetric and antisymmetric parts.
#include "lb/equilibrium.hpp"
#include "lb/guo_forcing.hpp"

namespace lbde::lb {

struct TRTCollision {
  double omega_plus;   // 1 / lambda+, sets the viscosity nu = (lambda+ - 1/2)/3
  double omega_minus;  // 1 / lambda-, from the magic parameter
  double lambda_plus, lambda_minus, magic;  // as given and derived (not read by collide())

  // Magic parameter Lambda = (lambda+ - 1/2)(lambda- - 1/2)   (Ginzburg et al. 2008, eq. 9)
  TRTCollision(double lp, double m)
      : omega_plus(1.0 / lp), omega_minus(1.0 / (0.5 + m / (lp - 0.5))), lambda_plus(lp),
        lambda_minus(0.5 + m / (lp - 0.5)), magic(m) {}
  // The same Lambda at another lambda+ (an adaptive LB step: the bounce-back wall stays put).
  TRTCollision with_lambda(double lp) const { return TRTCollision(lp, magic); }

  // f_i <- f_i - w+ (f_i^+ - feq_i^+) - w- (f_i^- - feq_i^-) + (1 - w+/2) S_i^+ + (1 - w-/2) S_i^-
  //   (Ginzburg et al. 2008, eq. 5; the source split as in Seta 2013 / Guo et al. 2002)
  // The symmetric and antisymmetric parts of f^eq and S are written out per pair (i, opp i), so
  // that neither f^eq nor S is formed for all nine directions first.
  template <bool Forced>
  void collide(double f[D2Q9::Q], double rho, double ux, double uy, double Fx, double Fy) const {
    const double uu = 1.5 * (ux * ux + uy * uy);
    const double kp = 1.0 - 0.5 * omega_plus, km = 1.0 - 0.5 * omega_minus;
    const double uF = ux * Fx + uy * Fy;
    double out[D2Q9::Q];
    // Rest population: feq_0 = w_0 rho (1 - 3/2 u.u) (paper eq. 3), S_0 = -3 w_0 u.F (Guo et al. 2002).
    out[0] = f[0] - omega_plus * (f[0] - D2Q9::w[0] * rho * (1.0 - uu));
    if constexpr (Forced) out[0] += kp * (-3.0 * D2Q9::w[0] * uF);
    // Pairs (i, opp i) for i = 1, 2, 5, 6.
    constexpr int first[4] = {1, 2, 5, 6};
    for (int k : first) {
      const int o = D2Q9::opp[k];
      const double ex = D2Q9::ex[k], ey = D2Q9::ey[k], w = D2Q9::w[k];
      const double eu = ex * ux + ey * uy;
      const double fp = 0.5 * (f[k] + f[o]), fm = 0.5 * (f[k] - f[o]);  // f^+, f^-
      const double ep = w * rho * (1.0 + 4.5 * eu * eu - uu);           // feq^+ = (feq_i + feq_opp i) / 2, eq. 3
      const double em = w * rho * (3.0 * eu);                           // feq^- = (feq_i - feq_opp i) / 2
      const double dp = omega_plus * (fp - ep), dm = omega_minus * (fm - em);
      out[k] = f[k] - dp - dm;
      out[o] = f[o] - dp + dm;
      if constexpr (Forced) {
        // S^+ = w (9 (e.u)(e.F) - 3 u.F), S^- = 3 w e.F   (Guo et al. 2002, eq. 20, split)
        const double eF = ex * Fx + ey * Fy;
        const double sp = w * (9.0 * eu * eF - 3.0 * uF), sm = w * (3.0 * eF);
        out[k] += kp * sp + km * sm;
        out[o] += kp * sp - km * sm;
      }
    }
    for (int i = 0; i < D2Q9::Q; ++i) f[i] = out[i];
  }
};

}  // namespace lbde::lb
