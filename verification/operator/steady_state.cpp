// cmd_steady: the exact discrete steady state of the solver's step f = S(f), by Newton's method
// with Eigen's sparse LU on (I - J) (J = dS/df by central differences of lb::Fluid::step(); a mass
// row borders the system where S conserves mass and I - J is singular), against the time-marched
// solver; and, for plane Poiseuille flow, the offset of the discrete profile from the parabola
// against the TRT halfway bounce-back result (16 Lambda - 3) g / (24 nu)... (see the case).
#include <Eigen/Sparse>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "commands.hpp"
#include "solver_step.hpp"

namespace lbde::verification {

namespace {

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// Sparse Jacobian of S at f (central differences; only the Newton rate depends on its accuracy).
Eigen::SparseMatrix<double> jacobian(SolverStep& s, const std::vector<double>& f, double h) {
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> g = f, p, m;
  for (std::size_t c = 0; c < f.size(); ++c) {
    g[c] = f[c] + h; s.step(g, p);
    g[c] = f[c] - h; s.step(g, m);
    g[c] = f[c];
    for (std::size_t r = 0; r < f.size(); ++r)
      if (p[r] != m[r]) t.emplace_back(int(r), int(c), (p[r] - m[r]) / (2 * h));
  }
  Eigen::SparseMatrix<double> J(int(f.size()), int(f.size()));
  J.setFromTriplets(t.begin(), t.end());
  return J;
}

}  // namespace

nlohmann::json cmd_steady(const Args& a) {
  FluidSpec spec;
  spec.collision = a.collision();
  const std::string which = a.str("case", "poiseuille");
  const int N = a.integer("ny", 8);
  const double g = a.num("g", 1e-5);
  bool conserves_mass = true;
  if (which == "poiseuille") {  // periodic x (one column), walls at rest below and above, Guo force
    spec.nx = 1; spec.ny = N; spec.periodic_x = true; spec.periodic_y = false;
    spec.walls = {{lb::Side::Bottom, 0.0}, {lb::Side::Top, 0.0}};
    spec.gx = g;
  } else if (which == "zouhe") {  // Zou-He velocity inlet (left), pressure outlet (right), walls, Guo force
    spec.nx = a.integer("nx", 6); spec.ny = N; spec.periodic_x = spec.periodic_y = false;
    spec.walls = {{lb::Side::Bottom, 0.0}, {lb::Side::Top, a.num("top-u", 0.0)}};
    spec.zou_he_left_velocity = spec.zou_he_right_pressure = true;
    spec.inlet_ux = a.num("inlet-u", 0.01);
    spec.outlet_rho = 1.0;
    spec.gx = g;
    spec.gy = a.num("gy", 0.0);
    conserves_mass = false;
  } else {
    throw std::invalid_argument("--case: poiseuille or zouhe, not " + which);
  }
  SolverStep s([&] { return spec.make(); });
  using clock = std::chrono::steady_clock;
  const auto t_march = clock::now();
  // The time-marched solver from rest: lb::Fluid::step() until the state stops changing.
  const long max_steps = a.integer("max-steps", 200000);
  s.fluid().init_equilibrium(1.0, 0.0, 0.0);
  std::vector<double> prev = s.state(), cur;
  long steps = 0;
  double change = 1;
  while (steps < max_steps) {
    for (int k = 0; k < 100; ++k) s.fluid().step();
    steps += 100;
    cur = s.state();
    change = max_abs_diff(cur, prev);
    prev = cur;
    if (change == 0.0) break;
  }
  const double march_s = std::chrono::duration<double>(clock::now() - t_march).count();
  const auto t_newton = clock::now();
  std::vector<double> f = s.equilibrium(1.0, 0.0, 0.0), Sf;
  const std::size_t n = f.size();
  double mass0 = 0;  // the Newton solution gets the marched state's mass (round-off drifts over the run)
  for (double v : cur) mass0 += v;
  // Newton: (I - J) d = S(f) - f, f += d (bordered by sum(d) = mass0 - sum(f) when mass is conserved).
  nlohmann::json newton = nlohmann::json::array();
  double residual = 0;
  for (int it = 0; it < 12; ++it) {
    s.step(f, Sf);
    residual = max_abs_diff(Sf, f);
    newton.push_back(residual);
    if (residual < 1e-15) break;  // a few ulps of the populations
    const Eigen::SparseMatrix<double> J = jacobian(s, f, 1e-7);
    const int m = int(n) + (conserves_mass ? 1 : 0);
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < J.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator e(J, k); e; ++e) t.emplace_back(e.row(), e.col(), -e.value());
    for (int i = 0; i < int(n); ++i) t.emplace_back(i, i, 1.0);
    Eigen::VectorXd rhs(m);
    for (std::size_t i = 0; i < n; ++i) rhs(i) = Sf[i] - f[i];
    if (conserves_mass) {
      double mass = 0;
      for (double v : f) mass += v;
      for (int i = 0; i < int(n); ++i) { t.emplace_back(int(n), i, 1.0); t.emplace_back(i, int(n), 1.0); }
      rhs(n) = mass0 - mass;
    }
    Eigen::SparseMatrix<double> A(m, m);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.analyzePattern(A);
    lu.factorize(A);
    if (lu.info() != Eigen::Success) throw std::runtime_error("steady: sparse LU failed: " + lu.lastErrorMessage());
    const Eigen::VectorXd d = lu.solve(rhs);
    for (std::size_t i = 0; i < n; ++i) f[i] += d(i);
  }
  s.step(f, Sf);
  residual = max_abs_diff(Sf, f);
  const double newton_s = std::chrono::duration<double>(clock::now() - t_newton).count();
  // The boundaries' own stability margin: the largest |z| of the one-step operator J at the steady
  // state (dense eigenvalues; 1 for the conserved mass of a closed domain).
  const Eigen::MatrixXd Jd = Eigen::MatrixXd(jacobian(s, f, 1e-7));
  Eigen::EigenSolver<Eigen::MatrixXd> es(Jd, false);
  const Eigen::VectorXd mods = es.eigenvalues().cwiseAbs();
  std::vector<double> sorted(mods.data(), mods.data() + mods.size());
  std::sort(sorted.rbegin(), sorted.rend());
  const double march_dev = max_abs_diff(cur, f);
  // Velocity profile of the exact steady state along the middle column (Guo shift included).
  nlohmann::json ux = nlohmann::json::array(), rho = nlohmann::json::array();
  const int ic = spec.nx / 2;
  for (int j = 0; j < spec.ny; ++j) {
    double r = 0, jx = 0;
    for (int q = 0; q < 9; ++q) {
      const double v = f[q + 9 * (ic + spec.nx * j)];
      r += v;
      jx += v * SymbolTables::ex[q];
    }
    rho.push_back(r);
    ux.push_back((jx + 0.5 * r * spec.gx) / r);  // u = (sum f e + F/2) / rho, F = rho g (Guo 2002)
  }
  return {{"case", which}, {"model", spec.collision.trt ? "trt" : "bgk"}, {"lambda", spec.collision.lambda},
          {"magic", spec.collision.magic}, {"nx", spec.nx}, {"ny", spec.ny}, {"g", g}, {"dim", n},
          {"newton_residuals", newton}, {"fixed_point_residual", residual},
          {"march_steps", steps}, {"march_last_change", change}, {"march_vs_exact", march_dev},
          {"ux", ux}, {"rho", rho},
          {"march_wall_s", march_s}, {"newton_wall_s", newton_s},
          {"spectral_radius", sorted[0]}, {"second_abs_z", sorted.size() > 1 ? sorted[1] : 0.0}};
}

}  // namespace lbde::verification
