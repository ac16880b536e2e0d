#pragma once
// Stiffness and mass matrices of a bonded disk packing at rest, from the linearised contact law of
// the paper (section 2.1): per contact, a normal spring kn on the relative displacement along n and
// a shear spring ks on the relative tangential displacement of the contact points,
//   u_s = (u_j - u_i).t - r_i theta_i - r_j theta_j,   t = (-n_y, n_x)
// (the engine's vt integrated, dem/contact_law.hpp). Degrees of freedom (x, y, theta) per disk;
// the contacts carry no force at rest (stress-free bonds), so there is no geometric stiffness.
#include <Eigen/Dense>
#include <vector>

namespace lbde::verification {

struct Spring {
  int i = -1, j = -1;  // j = -1: a wall (the saved HET packing is bonded to its bottom and top walls)
  double nx = 1, ny = 0, ri = 0, rj = 0, kn = 0, ks = 0;
};

// K (3n x 3n) from the springs; M = diag(m_i, m_i, I_i).
Eigen::MatrixXd assemble_stiffness(int n, const std::vector<Spring>& springs);
Eigen::MatrixXd assemble_mass(const std::vector<double>& mass, const std::vector<double>& inertia);

// The angular frequencies of K phi = omega^2 M phi (generalized self-adjoint problem), ascending.
Eigen::VectorXd normal_frequencies(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M);

}  // namespace lbde::verification
