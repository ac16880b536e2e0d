#pragma once
// A node's populations carried across a change of the LB time step by s = dt' / dt, h and nu fixed
// (Dupuis & Chopard, Phys. Rev. E 67, 066707, 2003; Lagrava et al., J. Comput. Phys. 231, 2012):
// the equilibrium part is rebuilt from the rescaled moments, the non-equilibrium part scaled.
//
// f = f^eq(rho, u) + n, with u the Guo velocity (j + F/2) / rho (Guo et al. 2002) and n split into
//  - its even part n+ (carries the viscous stress: Chapman-Enskog gives n+ = -lambda+ w (Q : grad u)
//    for the stored, pre-collision populations, and the lattice gradient of u scales as s):
//    x c+ = (lambda+' / lambda+) s;
//  - the projection of its odd part on the first moment, p_i = 3 w_i e_i . m1 with m1 = sum n e =
//    -F / 2 exactly (the stored populations carry j = rho u - F/2): set anew to -F'/2, so that the
//    rebuilt node has the Guo velocity u' exactly;
//  - the rest of the odd part (third-order moments, from gradients of p and of u u and from F, all
//    scaling as s^2 in lattice units): x c- = (lambda-' / lambda-) s^2.
// Moments after the change: rho' - rho_ref = s^2 (rho - rho_ref) (the physical pressure deviation
// rho0 c_s^2 (rho - rho_ref) kept while c_s^2 = C^2/3 scales as 1/s^2), u' = s u, F' = rho' g'.
#include "lb/equilibrium.hpp"
#include "lb/velocity_set.hpp"

namespace lbde::lb {

struct TimeRescale {
  double s;          // dt' / dt
  double c_even;     // (lambda+' / lambda+) s
  double c_odd;      // (lambda-' / lambda-) s^2
  double rho_ref;    // the density about which deviations scale (1: open boundaries set the level)
  double gx, gy;     // body force per unit mass before the change, lattice units
  double gx2, gy2;   // and after (s^2 x before)

  // f: the node's nine stored (post-stream) populations, rewritten in the new units.
  void apply(double f[D2Q9::Q]) const {
    constexpr int Q = D2Q9::Q;
    double rho = 0, jx = 0, jy = 0;
    for (int k = 0; k < Q; ++k) rho += f[k], jx += f[k] * D2Q9::ex[k], jy += f[k] * D2Q9::ey[k];
    const double ux = (jx + 0.5 * rho * gx) / rho, uy = (jy + 0.5 * rho * gy) / rho;  // Guo et al. 2002, eq. 20
    double n[Q];
    for (int k = 0; k < Q; ++k) n[k] = f[k] - equilibrium(k, rho, ux, uy);  // paper eq. 3
    double m1x = 0, m1y = 0;
    for (int k = 0; k < Q; ++k) m1x += n[k] * D2Q9::ex[k], m1y += n[k] * D2Q9::ey[k];
    const double rho2 = rho_ref + s * s * (rho - rho_ref);
    const double ux2 = s * ux, uy2 = s * uy;
    const double m2x = -0.5 * rho2 * gx2, m2y = -0.5 * rho2 * gy2;  // -F'/2
    for (int k = 0; k < Q; ++k) {
      const int o = D2Q9::opp[k];
      const double ex = D2Q9::ex[k], ey = D2Q9::ey[k], w3 = 3.0 * D2Q9::w[k];
      const double even = 0.5 * (n[k] + n[o]);
      const double odd_rest = 0.5 * (n[k] - n[o]) - w3 * (ex * m1x + ey * m1y);  // odd part minus its first moment
      f[k] = equilibrium(k, rho2, ux2, uy2) + c_even * even + w3 * (ex * m2x + ey * m2y) + c_odd * odd_rest;
    }
  }
};

}  // namespace lbde::lb
