#include "lattice_symbol.hpp"

namespace lbde::verification {

Mat9 linear_collision(const Collision& c, double rho0, double ux, double uy, SymbolMutation mut) {
  using T = SymbolTables;
  (void)rho0;  // f^eq is homogeneous of degree 1 in (rho, j): P does not depend on rho0
  const double uu = ux * ux + uy * uy;
  // P_qp = d f^eq_q / d rho + d f^eq_q / d j . e_p, with
  //   f^eq_q = w_q (rho + 3 e.j + 9/2 (e.j)^2 / rho - 3/2 j.j / rho)   (paper eq. 3, u = j / rho)
  double w[9];
  for (int q = 0; q < 9; ++q) w[q] = T::w[q];
  w[0] -= mut.weight_shift;
  w[1] += mut.weight_shift;
  Mat9 P;
  for (int q = 0; q < 9; ++q) {
    const double eu = T::ex[q] * ux + T::ey[q] * uy;
    const double drho = w[q] * (1.0 - 4.5 * eu * eu + 1.5 * uu);
    const double djx = w[q] * (3.0 * T::ex[q] + 9.0 * eu * T::ex[q] - 3.0 * ux);
    const double djy = w[q] * (3.0 * T::ey[q] + 9.0 * eu * T::ey[q] - 3.0 * uy);
    for (int p = 0; p < 9; ++p) P(q, p) = drho + djx * T::ex[p] + djy * T::ey[p];
  }
  const Mat9 I = Mat9::Identity();
  Mat9 R = Mat9::Zero();
  for (int q = 0; q < 9; ++q) R(q, T::opp[q]) = 1.0;
  const Mat9 Pp = 0.5 * (I + R), Pm = 0.5 * (I - R);
  const double op = mut.swap_parity ? c.omega_minus() : c.omega_plus();
  const double om = mut.swap_parity ? c.omega_plus() : c.omega_minus();
  return I - op * Pp * (I - P) - om * Pm * (I - P);
}

CMat9 symbol(const Mat9& C, double kx, double ky) {
  using T = SymbolTables;
  CMat9 A;
  for (int q = 0; q < 9; ++q) {
    const std::complex<double> s = std::polar(1.0, -(kx * T::ex[q] + ky * T::ey[q]));  // streaming shift
    for (int p = 0; p < 9; ++p) A(q, p) = s * C(q, p);
  }
  return A;
}

}  // namespace lbde::verification
