#pragma once
// Single-relaxation-time BGK collision, paper eq. (2) (Bhatnagar, Gross & Krook 1954),
// with the Guo et al. (2002) body-force term.
#include "lb/equilibrium.hpp"
#include "lb/guo_forcing.hpp"

namespace lbde::lb {

struct BGKCollision {
  double omega;  // 1 / lambda
  double lambda_plus, lambda_minus;  // both lambda (the TRT names, for the step rescale)

  explicit BGKCollision(double lambda) : omega(1.0 / lambda), lambda_plus(lambda), lambda_minus(lambda) {}
  BGKCollision with_lambda(double lambda) const { return BGKCollision(lambda); }

  // f_i <- f_i - (f_i - f_i^eq)/lambda + (1 - 1/(2 lambda)) S_i   (paper eq. 2; Guo et al. 2002, eq. 19)
  template <bool Forced>
  void collide(double f[D2Q9::Q], double rho, double ux, double uy, double Fx, double Fy) const {
    const double uu = 1.5 * (ux * ux + uy * uy);
    const double kf = 1.0 - 0.5 * omega;
    for (int i = 0; i < D2Q9::Q; ++i) {
      const double eu = D2Q9::ex[i] * ux + D2Q9::ey[i] * uy;
      const double feq = D2Q9::w[i] * rho * (1.0 + 3.0 * eu + 4.5 * eu * eu - uu);  // paper eq. 3
      f[i] += omega * (feq - f[i]);
      if constexpr (Forced) f[i] += kf * guo_source(i, ux, uy, Fx, Fy);
    }
  }
};

}  // namespace lbde::lb
