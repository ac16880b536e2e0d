#include "stiffness.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace lbde::verification {

Eigen::MatrixXd assemble_stiffness(int n, const std::vector<Spring>& springs) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (const Spring& s : springs) {
    // Normal: energy kn ((u_j - u_i).n)^2 / 2; shear: ks u_s^2 / 2 (paper 2.1 linearised).
    Eigen::VectorXd a = Eigen::VectorXd::Zero(3 * n), b = Eigen::VectorXd::Zero(3 * n);
    const double tx = -s.ny, ty = s.nx;
    a(3 * s.i) = -s.nx; a(3 * s.i + 1) = -s.ny;
    b(3 * s.i) = -tx;   b(3 * s.i + 1) = -ty;   b(3 * s.i + 2) = -s.ri;
    if (s.j >= 0) {
      a(3 * s.j) = s.nx; a(3 * s.j + 1) = s.ny;
      b(3 * s.j) = tx;   b(3 * s.j + 1) = ty;   b(3 * s.j + 2) = -s.rj;
    }
    K += s.kn * a * a.transpose() + s.ks * b * b.transpose();
  }
  return K;
}

Eigen::MatrixXd assemble_mass(const std::vector<double>& mass, const std::vector<double>& inertia) {
  const int n = int(mass.size());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int i = 0; i < n; ++i) {
    M(3 * i, 3 * i) = M(3 * i + 1, 3 * i + 1) = mass[i];
    M(3 * i + 2, 3 * i + 2) = inertia[i];
  }
  return M;
}

Eigen::VectorXd normal_frequencies(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M, Eigen::EigenvaluesOnly);
  Eigen::VectorXd w2 = es.eigenvalues();
  for (Eigen::Index i = 0; i < w2.size(); ++i) w2(i) = std::sqrt(std::max(w2(i), 0.0));
  return w2;
}

}  // namespace lbde::verification
