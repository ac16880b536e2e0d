#include "spectra.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fluid_spec.hpp"

namespace lbde::verification {

Mat9 solver_collision(const Collision& c, double rho0, double ux, double uy, double h) {
  FluidSpec spec;
  spec.collision = c;
  spec.nx = spec.ny = 3;
  SolverStep s([&] { return spec.make(); });
  const auto f0 = s.equilibrium(rho0, ux, uy);
  Mat9 C = Mat9::Zero();
  std::vector<double> col;
  const std::size_t node = 1 + 3 * 1;  // the centre node
  for (int p = 0; p < 9; ++p) {
    jacobian_column(s, f0, p + 9 * node, h, col);
    for (std::size_t r = 0; r < col.size(); ++r) C(r % 9, p) += col[r];
  }
  return C;
}

double spectral_radius(const Mat9& C, double kx, double ky) {
  Eigen::ComplexEigenSolver<CMat9> es(symbol(C, kx, ky), false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

Growth max_growth(const Mat9& C, int grid) {
  const double two_pi = 2 * std::numbers::pi;
  std::vector<Growth> pts;
  // A real operator: z(-k) = conj z(k), so ky in [0, pi] covers every modulus.
  for (int a = 0; a < grid; ++a)
    for (int b = 0; b <= grid / 2; ++b) {
      const double kx = two_pi * a / grid, ky = two_pi * b / grid;
      pts.push_back({spectral_radius(C, kx, ky), kx, ky});
    }
  std::sort(pts.begin(), pts.end(), [](const Growth& x, const Growth& y) { return x.z > y.z; });
  Growth best = pts.front();
  for (std::size_t s = 0; s < std::min<std::size_t>(4, pts.size()); ++s) {
    Growth g = pts[s];
    double step = two_pi / grid / 2;
    while (step > 1e-7) {  // compass search on |z|(k)
      bool moved = false;
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}}) {
        const double kx = g.kx + dx * step, ky = g.ky + dy * step;
        const double z = spectral_radius(C, kx, ky);
        if (z > g.z) { g = {z, kx, ky}; moved = true; }
      }
      if (!moved) step /= 2;
    }
    if (g.z > best.z) best = g;
  }
  best.kx = std::remainder(best.kx, two_pi);
  best.ky = std::remainder(best.ky, two_pi);
  return best;
}

Boundary stability_boundary(const Collision& c, double theta, double tol, double du, double u_scan_max,
                            int grid) {
  const double cx = std::cos(theta), sy = std::sin(theta);
  auto growth = [&](double u) { return max_growth(solver_collision(c, 1.0, u * cx, u * sy), grid); };
  Boundary out;
  double lo = 0, hi = -1;
  Growth g_hi;
  for (double u = du; u <= u_scan_max + 1e-12; u += du) {
    const Growth g = growth(u);
    if (g.z > 1 + tol) { hi = u; g_hi = g; break; }
    lo = u;
  }
  if (hi < 0) { out.u_max = lo; return out; }
  for (int it = 0; it < 14; ++it) {  // bisection: du / 2^14
    const double mid = 0.5 * (lo + hi);
    const Growth g = growth(mid);
    if (g.z > 1 + tol) { hi = mid; g_hi = g; } else lo = mid;
  }
  out.u_max = lo;
  out.found = true;
  out.at_unstable = g_hi;
  return out;
}

}  // namespace lbde::verification
