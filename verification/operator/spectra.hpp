#pragma once
// Spectra of the periodic one-step operator: the solver's linearised collision C (from its own
// sweep), the largest eigenvalue modulus over wavevectors, and the linear stability boundary.
#include "lattice_symbol.hpp"
#include "solver_step.hpp"

namespace lbde::verification {

// C of the solver: the Jacobian of lb::Fluid::step() at the uniform equilibrium (rho0, u0) on a
// 3 x 3 periodic lattice, summed over the nodes it reaches (the k = 0 block: streaming drops out).
Mat9 solver_collision(const Collision& c, double rho0, double ux, double uy, double h = 1e-3);

// Largest |z| of A(k) = diag(exp(-i k.e)) C over k in [0, 2 pi)^2: a grid x grid scan, then a
// pattern-search refinement around the worst few grid points.
struct Growth {
  double z = 0, kx = 0, ky = 0;
};
double spectral_radius(const Mat9& C, double kx, double ky);
Growth max_growth(const Mat9& C, int grid = 48);

// Linear stability boundary along direction theta: the largest U such that every |u0| = u <= U
// along (cos theta, sin theta) has max_k |z| <= 1 + tol (a scan in steps of du, then bisection).
struct Boundary {
  double u_max = 0;     // the boundary (u_scan_max if no instability up to it)
  bool found = false;   // an unstable speed was found below u_scan_max
  Growth at_unstable;   // the growth just above u_max
};
Boundary stability_boundary(const Collision& c, double theta, double tol = 1e-9, double du = 0.02,
                            double u_scan_max = 1.0, int grid = 48);

}  // namespace lbde::verification
