// cmd_growth and cmd_boundary: linear stability of the solver's periodic operator about a uniform
// flow (Sterling & Chen 1996; Lallemand & Luo 2000; for TRT: Ginzburg, Verhaeghe & d'Humieres 2008).
#include <cmath>
#include <numbers>

#include "commands.hpp"
#include "spectra.hpp"

namespace lbde::verification {

nlohmann::json cmd_growth(const Args& a) {
  const Collision c = a.collision();
  const double ux = a.num("ux", 0.1), uy = a.num("uy", 0.0);
  const Growth g = max_growth(solver_collision(c, 1.0, ux, uy), a.integer("grid", 48));
  return {{"model", c.trt ? "trt" : "bgk"}, {"lambda", c.lambda}, {"magic", c.magic}, {"ux", ux}, {"uy", uy},
          {"max_abs_z", g.z}, {"kx", g.kx}, {"ky", g.ky}};
}

nlohmann::json cmd_boundary(const Args& a) {
  Collision c = a.collision();
  const double tol = a.num("tol", 1e-9), du = a.num("du", 0.02), umax = a.num("u-scan-max", 1.0);
  const int grid = a.integer("grid", 48);
  nlohmann::json rows = nlohmann::json::array();
  for (double lam : a.list("lambdas", {c.lambda}))
    for (double mag : a.list("magics", {c.magic}))
      for (double deg : a.list("thetas", {0.0, 45.0})) {
        c.lambda = lam;
        c.magic = mag;
        const Boundary b = stability_boundary(c, deg * std::numbers::pi / 180, tol, du, umax, grid);
        rows.push_back({{"lambda", lam}, {"magic", c.trt ? mag : (lam - 0.5) * (lam - 0.5)}, {"theta_deg", deg},
                        {"u_max", b.u_max}, {"found", b.found}, {"z_above", b.at_unstable.z},
                        {"kx", b.at_unstable.kx}, {"ky", b.at_unstable.ky}});
      }
  return {{"model", c.trt ? "trt" : "bgk"}, {"tol", tol}, {"grid", grid}, {"rows", rows}};
}

}  // namespace lbde::verification

namespace lbde::verification {

// cmd_march: the solver (lb::Fluid::step) run on an N x N periodic lattice from the uniform flow u0
// plus a zero-mean seed; the per-step growth of the perturbation norm over the second half of the
// run against the largest |z| of the solver's symbol over the lattice's wavevectors k = 2 pi m / N.
nlohmann::json cmd_march(const Args& a) {
  FluidSpec spec;
  spec.collision = a.collision();
  spec.nx = spec.ny = a.integer("n", 32);
  const int N = spec.nx;
  int steps = a.integer("steps", 2000);
  const double ux = a.num("ux", 0.1), uy = a.num("uy", 0.0), seed = a.num("seed", 1e-10);
  SolverStep s([&] { return spec.make(); });
  const auto f0 = s.equilibrium(1.0, ux, uy);
  auto f = f0;
  std::vector<double> mean(9, 0.0);
  unsigned long long state = 88172645463325252ull;  // xorshift64 (Marsaglia 2003): a fixed seed
  for (std::size_t r = 0; r < f.size(); ++r) {
    state ^= state << 13; state ^= state >> 7; state ^= state << 17;
    const double d = seed * (double(state >> 11) / 9007199254740992.0 - 0.5);
    f[r] += d;
    mean[r % 9] += d / (N * N);
  }
  for (std::size_t r = 0; r < f.size(); ++r) f[r] -= mean[r % 9];  // no k = 0 part
  auto norm = [&](const std::vector<double>& g) {
    double t = 0;
    for (std::size_t r = 0; r < g.size(); ++r) t += (g[r] - f0[r]) * (g[r] - f0[r]);
    return std::sqrt(t);
  };
  const Mat9 C = solver_collision(spec.collision, 1.0, ux, uy);
  double predicted = 0;
  for (int my = 0; my < N; ++my)
    for (int mx = 0; mx < N; ++mx)
      if (mx || my)
        predicted = std::max(predicted, spectral_radius(C, 2 * std::numbers::pi * mx / N, 2 * std::numbers::pi * my / N));
  // An unstable run stops before the perturbation leaves the linear range (norm 1e-4).
  if (predicted > 1) steps = std::min(steps, int(std::log(1e-4 / seed) / std::log(predicted)));
  std::vector<double> mid, end;
  s.step(f, mid, steps / 2);
  s.step(mid, end, steps - steps / 2);
  const double measured = std::pow(norm(end) / norm(mid), 1.0 / (steps - steps / 2));
  return {{"n", N}, {"steps", steps}, {"ux", ux}, {"uy", uy}, {"model", spec.collision.trt ? "trt" : "bgk"},
          {"lambda", spec.collision.lambda}, {"magic", spec.collision.magic}, {"seed", seed},
          {"measured_growth_per_step", measured}, {"predicted_max_abs_z_on_lattice", predicted},
          {"final_perturbation_norm", norm(end)}};
}

}  // namespace lbde::verification
