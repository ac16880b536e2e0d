// cmd_steady: the exact discrete steady state of the solver's step, by Newton's method with Eigen's
// sparse LU (J = dS/df by central differences of lb::Fluid::step()): S(f) = f with Zou-He sides;
// S(f) = z f with the mass fixed in closed domains (the step is homogeneous of degree 1, z = 1 where
// the boundaries conserve mass). Compared with the time-marched solver, and the spectrum of J at the
// steady state. The case (case.py) compares the Poiseuille profile with the TRT bounce-back offset.
#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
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
  } else if (which == "disk") {  // periodic x, walls at rest, Guo force, a fixed disk (coupling links)
    spec.nx = a.integer("nx", 12); spec.ny = N; spec.periodic_x = true; spec.periodic_y = false;
    spec.walls = {{lb::Side::Bottom, 0.0}, {lb::Side::Top, 0.0}};
    spec.gx = g;
    spec.disk_x = 0.5 * (spec.nx - 1) + 0.13; spec.disk_y = 0.5 * (spec.ny - 1) + 0.07;  // off the node symmetry
    spec.disk_r = a.num("radius", 0.22 * N);
    const std::string bb = a.str("bounce-back", "simple");
    if (bb != "simple" && bb != "bouzidi") throw std::invalid_argument("--bounce-back: simple or bouzidi, not " + bb);
    spec.disk_scheme = bb == "simple" ? coupling::BounceBack::simple : coupling::BounceBack::bouzidi;
  } else {
    throw std::invalid_argument("--case: poiseuille, zouhe or disk, not " + which);
  }
  SolverStep s([&] { return spec.make(); });
  using clock = std::chrono::steady_clock;
  const auto t_march = clock::now();
  // The time-marched solver from rest: lb::Fluid::step() until the state stops changing. In a
  // closed domain (periodic, walls, disk links) the step is homogeneous of degree 1 (S(c f) = c S(f):
  // f^eq, the Guo source with F = rho g and the links all scale with rho), so its steady states are
  // rays S(f) = z f; z = 1 where the boundaries conserve mass, z != 1 where they do not (Bouzidi's
  // interpolation). The marched state is then compared after scaling to the initial mass.
  const long max_steps = a.integer("max-steps", 200000);
  s.fluid().init_equilibrium(1.0, 0.0, 0.0);
  std::vector<double> cur = s.state();
  auto mass_of = [](const std::vector<double>& v) {
    long double m = 0;
    for (double x : v) m += x;
    return double(m);
  };
  const double mass0 = mass_of(cur);
  auto scaled = [&](std::vector<double> v) {
    const double c = conserves_mass ? mass0 / mass_of(v) : 1.0;
    for (double& x : v) x *= c;
    return v;
  };
  std::vector<double> prev = scaled(cur);
  long steps = 0;
  double change = 1, z_march = 1;
  while (steps < max_steps) {
    for (int k = 0; k < 99; ++k) s.fluid().step();
    const double m_before = mass_of(s.state());
    s.fluid().step();
    steps += 100;
    cur = s.state();
    z_march = mass_of(cur) / m_before;  // the mass growth of the last step
    cur = scaled(cur);
    change = max_abs_diff(cur, prev);
    prev = cur;
    if (change == 0.0) break;
  }
  const double march_s = std::chrono::duration<double>(clock::now() - t_march).count();
  const auto t_newton = clock::now();
  std::vector<double> f = s.equilibrium(1.0, 0.0, 0.0), Sf;
  const std::size_t n = f.size();
  // Newton on R(f, z) = S(f) - z f = 0 with sum(f) = mass0 (closed domains), or on S(f) - f = 0:
  //   (z I - J) d + f dz = R,  sum(d) = mass0 - sum(f)   (sparse LU of the bordered system)
  nlohmann::json newton = nlohmann::json::array();
  double residual = 0, z = 1;
  auto resid = [&](const std::vector<double>& g, std::vector<double>& Sg) {
    double r = 0;
    for (std::size_t i = 0; i < n; ++i) r = std::max(r, std::abs(Sg[i] - z * g[i]));
    return r;
  };
  for (int it = 0; it < 12; ++it) {
    s.step(f, Sf);
    residual = resid(f, Sf);
    newton.push_back(residual);
    if (residual < 1e-15) break;  // a few ulps of the populations
    const Eigen::SparseMatrix<double> J = jacobian(s, f, 1e-7);
    const int m = int(n) + (conserves_mass ? 1 : 0);
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < J.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator e(J, k); e; ++e) t.emplace_back(e.row(), e.col(), -e.value());
    for (int i = 0; i < int(n); ++i) t.emplace_back(i, i, z);
    Eigen::VectorXd rhs(m);
    for (std::size_t i = 0; i < n; ++i) rhs(i) = Sf[i] - z * f[i];
    if (conserves_mass) {
      for (int i = 0; i < int(n); ++i) { t.emplace_back(int(n), i, 1.0); t.emplace_back(i, int(n), f[i]); }
      rhs(n) = mass0 - mass_of(f);
    }
    Eigen::SparseMatrix<double> A(m, m);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.analyzePattern(A);
    lu.factorize(A);
    if (lu.info() != Eigen::Success) throw std::runtime_error("steady: sparse LU failed: " + lu.lastErrorMessage());
    const Eigen::VectorXd d = lu.solve(rhs);
    for (std::size_t i = 0; i < n; ++i) f[i] += d(i);
    if (conserves_mass) z += d(n);
  }
  s.step(f, Sf);
  residual = resid(f, Sf);
  const double newton_s = std::chrono::duration<double>(clock::now() - t_newton).count();
  // The boundaries' own stability margin: the largest |z| of the one-step operator J at the steady
  // state (dense eigenvalues; 1 for the conserved mass of a closed domain).
  // Restricted to the fluid nodes: they evolve on their own (every population a fluid node receives
  // from a solid node is replaced by the disk's links), so their block is the fluid's operator.
  std::vector<int> keep;
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i)
      if (spec.maps.empty() || !spec.maps.front()->solid(i, j))
        for (int q = 0; q < 9; ++q) keep.push_back(q + 9 * (i + spec.nx * j));
  const Eigen::MatrixXd Jall = Eigen::MatrixXd(jacobian(s, f, 1e-5));  // h: round-off 1e-11, truncation 1e-10
  Eigen::MatrixXd Jd(keep.size(), keep.size());
  for (std::size_t r = 0; r < keep.size(); ++r)
    for (std::size_t c = 0; c < keep.size(); ++c) Jd(r, c) = Jall(keep[r], keep[c]);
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
          {"growth_factor_z", z}, {"march_mass_growth_per_step", z_march},
          {"ux", ux}, {"rho", rho},
          {"march_wall_s", march_s}, {"newton_wall_s", newton_s},
          {"spectral_radius", sorted[0]}, {"second_abs_z", sorted.size() > 1 ? sorted[1] : 0.0}};
}

}  // namespace lbde::verification
