#pragma once
// The Fourier symbol of the linearised D2Q9 BGK / TRT scheme about a uniform state (rho0, u0),
// written from the equations alone, with its own velocity and weight tables (not the solver's):
//   A(k) = diag(exp(-i k.e_q)) C(rho0, u0)       (Sterling & Chen 1996; Lallemand & Luo 2000)
//   BGK: C = I - omega (I - P)                     (paper eq. 2 linearised)
//   TRT: C = I - omega+ Pi+ (I - P) - omega- Pi- (I - P)   (Ginzburg, Verhaeghe & d'Humieres 2008)
// with P = d f^eq / d f (paper eq. 3 through the moments of eq. 4) and Pi+- = (I +- R) / 2, R the
// opposite-direction permutation.
#include <Eigen/Dense>
#include <complex>

namespace lbde::verification {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using CMat9 = Eigen::Matrix<std::complex<double>, 9, 9>;

struct Collision {
  bool trt = false;
  double lambda = 1.0;  // relaxation time (lambda+ for TRT)
  double magic = 0.25;  // TRT Lambda = (lambda+ - 1/2)(lambda- - 1/2)
  double omega_plus() const { return 1.0 / lambda; }
  double omega_minus() const { return trt ? 1.0 / (0.5 + magic / (lambda - 0.5)) : 1.0 / lambda; }
};

// Paper eq. (1) order: rest, +x, +y, -x, -y, (+,+), (-,+), (-,-), (+,-).
struct SymbolTables {
  static constexpr int ex[9] = {0, 1, 0, -1, 0, 1, -1, -1, 1};
  static constexpr int ey[9] = {0, 0, 1, 0, -1, 1, 1, -1, -1};
  static constexpr double w[9] = {4.0 / 9, 1.0 / 9, 1.0 / 9, 1.0 / 9, 1.0 / 9,
                                  1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36};
  static constexpr int opp[9] = {0, 3, 4, 1, 2, 7, 8, 5, 6};
};

// A deliberately wrong symbol, to show that the comparison with the solver tells it apart:
// weight_shift moves 1e-3 of weight from the rest population to direction 1 (the weights still sum
// to 1); swap_parity relaxes the even part with omega- and the odd part with omega+.
struct SymbolMutation {
  double weight_shift = 0.0;
  bool swap_parity = false;
};

// The linearised collision C(rho0, u0) (no body force).
Mat9 linear_collision(const Collision& c, double rho0, double ux, double uy, SymbolMutation mut = {});
// A(k) = diag(exp(-i k.e_q)) C.
CMat9 symbol(const Mat9& C, double kx, double ky);

}  // namespace lbde::verification
