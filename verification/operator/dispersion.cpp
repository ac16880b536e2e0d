// cmd_dispersion and cmd_shearwave: the hydrodynamic modes of the solver's symbol
// A(k) = diag(exp(-i k.e)) C_solver (Lallemand & Luo 2000), and a shear wave run by lb::Fluid.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <numbers>

#include "commands.hpp"
#include "spectra.hpp"

namespace lbde::verification {

namespace {

using T = SymbolTables;
using cd = std::complex<double>;

struct Mode {
  cd z;
  Eigen::Matrix<cd, 9, 1> v;
};

// Moments of a population vector: density, momentum along k-hat and across it.
void moments(const Eigen::Matrix<cd, 9, 1>& v, double cx, double sy, cd& rho, cd& jl, cd& jt) {
  rho = jl = jt = 0;
  for (int q = 0; q < 9; ++q) {
    rho += v(q);
    jl += v(q) * double(T::ex[q] * cx + T::ey[q] * sy);
    jt += v(q) * double(-T::ex[q] * sy + T::ey[q] * cx);
  }
}

// The shear mode (largest transverse momentum per unit norm) and the two sound modes (largest
// density per unit norm) of A(k).
void hydrodynamic_modes(const CMat9& A, double cx, double sy, Mode& shear, Mode sound[2]) {
  Eigen::ComplexEigenSolver<CMat9> es(A, true);
  double best_t = -1, r1 = -1, r2 = -1;
  for (int m = 0; m < 9; ++m) {
    const Eigen::Matrix<cd, 9, 1> v = es.eigenvectors().col(m);
    cd rho, jl, jt;
    moments(v, cx, sy, rho, jl, jt);
    const double nv = v.norm(), t = std::abs(jt) / nv, r = std::abs(rho) / nv;
    if (t > best_t) { best_t = t; shear = {es.eigenvalues()(m), v}; }
    if (r > r1) { r2 = r1; sound[1] = sound[0]; r1 = r; sound[0] = {es.eigenvalues()(m), v}; }
    else if (r > r2) { r2 = r; sound[1] = {es.eigenvalues()(m), v}; }
  }
}

}  // namespace

nlohmann::json cmd_dispersion(const Args& a) {
  const Collision c = a.collision();
  const double theta = a.num("theta", 0.0), cx = std::cos(theta), sy = std::sin(theta);
  const double ux = a.num("ux", 0.0), uy = a.num("uy", 0.0);
  const Mat9 C = solver_collision(c, 1.0, ux, uy);
  const double nu = (c.lambda - 0.5) / 3.0;  // nu = c_s^2 (lambda - 1/2) (paper, after eq. 4)
  nlohmann::json rows = nlohmann::json::array();
  for (double N : a.list("ns", {8, 16, 32, 64, 128, 256})) {
    const double k = 2 * std::numbers::pi / N;
    Mode shear, sound[2];
    hydrodynamic_modes(symbol(C, k * cx, k * sy), cx, sy, shear, sound);
    // nu_eff = -Re ln z / k^2; sound: c = |Im ln z| / k, damping Gamma = -Re ln z / k^2.
    const cd ls = std::log(shear.z), l0 = std::log(sound[0].z), l1 = std::log(sound[1].z);
    rows.push_back({{"N", N}, {"k", k}, {"nu_eff", -ls.real() / (k * k)}, {"shear_im", ls.imag()},
                    {"sound_speed", 0.5 * (std::abs(l0.imag()) + std::abs(l1.imag())) / k},
                    {"sound_damping", -0.5 * (l0.real() + l1.real()) / (k * k)}});
  }
  return {{"model", c.trt ? "trt" : "bgk"}, {"lambda", c.lambda}, {"magic", c.magic}, {"theta", theta},
          {"nu", nu}, {"cs", 1 / std::sqrt(3.0)}, {"rows", rows}};
}

nlohmann::json cmd_shearwave(const Args& a) {
  FluidSpec spec;
  spec.collision = a.collision();
  spec.nx = a.integer("n", 32);
  spec.ny = 4;  // k along x: the wave does not vary in y
  const int N = spec.nx, steps = a.integer("steps", 200), m = a.integer("m", 1);
  const double ux = a.num("ux", 0.0), uy = a.num("uy", 0.0);
  const double k = 2 * std::numbers::pi * m / N;
  const Mat9 C = solver_collision(spec.collision, 1.0, ux, uy);
  Mode shear, sound[2];
  hydrodynamic_modes(symbol(C, k, 0.0), 1.0, 0.0, shear, sound);
  cd rho, jl, jt;
  moments(shear.v, 1.0, 0.0, rho, jl, jt);
  const Eigen::Matrix<cd, 9, 1> v = shear.v / jt;  // transverse momentum amplitude 1
  const double nu = (spec.collision.lambda - 0.5) / 3.0;
  nlohmann::json rows = nlohmann::json::array();
  for (double amp : a.list("amplitudes", {1e-3, 1e-4})) {
    SolverStep s([&] { return spec.make(); });
    auto f = s.equilibrium(1.0, ux, uy);
    const auto f0 = f;
    for (int j = 0; j < spec.ny; ++j)
      for (int i = 0; i < N; ++i)
        for (int q = 0; q < 9; ++q)  // f = f0 + a Re(v exp(i k x))
          f[q + 9 * (i + N * j)] += amp * (v(q) * std::polar(1.0, k * i)).real();
    double worst = 0, worst_heat = 0;
    cd c_last = 0;
    std::vector<double> g;
    for (int t = 1; t <= steps; ++t) {
      s.step(f, g);
      f.swap(g);
      // Fourier coefficient at k: 2 / (N ny) sum_x (f - f0) exp(-i k x) = a z^t v + O(a^2).
      Eigen::Matrix<cd, 9, 1> F = Eigen::Matrix<cd, 9, 1>::Zero();
      for (int j = 0; j < spec.ny; ++j)
        for (int i = 0; i < N; ++i)
          for (int q = 0; q < 9; ++q)
            F(q) += (f[q + 9 * (i + N * j)] - f0[q + 9 * (i + N * j)]) * std::polar(1.0, -k * i);
      F *= 2.0 / (N * spec.ny);
      const Eigen::Matrix<cd, 9, 1> pred = amp * std::pow(shear.z, t) * v;
      worst = std::max(worst, (F - pred).norm() / pred.norm());
      cd r, l, tr;
      moments(F, 1.0, 0.0, r, l, tr);
      c_last = tr;
      // The continuum decay exp(-nu k^2 t) of the transverse momentum, for comparison.
      worst_heat = std::max(worst_heat, std::abs(std::abs(tr) - amp * std::exp(-nu * k * k * t)) /
                                            (amp * std::exp(-nu * k * k * t)));
    }
    const double nu_meas = -std::log(std::abs(c_last) / amp) / (k * k * steps);
    rows.push_back({{"amplitude", amp}, {"max_rel_dev_from_z_n", worst}, {"max_rel_dev_from_exp_nu_k2_t", worst_heat},
                    {"nu_measured", nu_meas}});
  }
  return {{"n", N}, {"m", m}, {"k", k}, {"steps", steps}, {"z", {shear.z.real(), shear.z.imag()}},
          {"nu_eff", -std::log(std::abs(shear.z)) / (k * k)}, {"nu", nu}, {"rows", rows}};
}

}  // namespace lbde::verification
