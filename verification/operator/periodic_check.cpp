// cmd_periodic: the solver's one-step operator on an N x N periodic lattice, built column by column
// from lb::Fluid::step(), against the Fourier symbol A(k) (Sterling & Chen 1996).
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <numbers>

#include "commands.hpp"
#include "spectra.hpp"

namespace lbde::verification {

namespace {

// Largest distance from a point of `a` to its nearest point of `b`.
double one_sided(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) worst = std::max(worst, (b.array() - a(i)).abs().minCoeff());
  return worst;
}

}  // namespace

nlohmann::json cmd_periodic(const Args& a) {
  FluidSpec spec;
  spec.collision = a.collision();
  spec.nx = spec.ny = a.integer("n", 8);
  const int N = spec.nx;
  const double rho0 = a.num("rho", 1.0), ux = a.num("ux", 0.05), uy = a.num("uy", 0.02), h = a.num("h", 2e-4);
  SolverStep s([&] { return spec.make(); });
  const auto f0 = s.equilibrium(rho0, ux, uy);
  std::vector<double> f1;
  s.step(f0, f1);
  double fixed = 0;
  for (std::size_t r = 0; r < f0.size(); ++r) fixed = std::max(fixed, std::abs(f1[r] - f0[r]));

  const std::size_t n = s.dim();
  Eigen::MatrixXd J(n, n);
  std::vector<double> col, plain;
  double richardson_gap = 0;  // |Richardson - plain central difference|: the O(h^2) part removed
  for (std::size_t c = 0; c < n; ++c) {
    jacobian_column(s, f0, c, h, col, &plain);
    for (std::size_t r = 0; r < n; ++r) {
      J(r, c) = col[r];
      richardson_gap = std::max(richardson_gap, std::abs(col[r] - plain[r]));
    }
  }
  // Block-circulant: column (x0, p) is column (0, p) shifted by x0 (translation invariance).
  double circulant = 0;
  for (int j0 = 0; j0 < N; ++j0)
    for (int i0 = 0; i0 < N; ++i0)
      for (int p = 0; p < 9; ++p)
        for (int j = 0; j < N; ++j)
          for (int i = 0; i < N; ++i)
            for (int q = 0; q < 9; ++q) {
              const std::size_t r = q + 9 * (((i + i0) % N) + N * ((j + j0) % N));
              circulant = std::max(circulant, std::abs(J(r, p + 9 * (i0 + N * j0)) - J(q + 9 * (i + N * j), p)));
            }
  // The same operator with the in-place (AA) storage: the node-0 columns, bit for bit.
  FluidSpec aa = spec;
  aa.storage = lb::Storage::in_place;
  SolverStep s_aa([&] { return aa.make(); });
  const auto f0_aa = s_aa.equilibrium(rho0, ux, uy);
  double aa_diff = 0;
  for (int p = 0; p < 9; ++p) {
    jacobian_column(s_aa, f0_aa, p, h, col);
    for (std::size_t r = 0; r < n; ++r) aa_diff = std::max(aa_diff, std::abs(col[r] - J(r, p)));
  }

  // Symbol blocks: A_solver(k)_qp = sum_x J[(x, q), (0, p)] exp(-i k.x), against A(k) of the
  // equations (own tables, lattice_symbol.cpp).
  // --mutant: a deliberately wrong symbol (weight, TRT parity, streaming direction), to show that
  // the comparison tells them apart from the solver's operator.
  const std::string mutant = a.str("mutant", "none");
  SymbolMutation mut;
  if (mutant == "weight") mut.weight_shift = 1e-3;
  if (mutant == "parity") mut.swap_parity = true;
  const Mat9 C = linear_collision(spec.collision, rho0, ux, uy, mut);
  const double stream_sign = mutant == "stream" ? -1.0 : 1.0;
  if (mutant != "none" && mutant != "parity" && mutant != "weight" && mutant != "stream")
    throw std::invalid_argument("--mutant: none, weight, parity or stream, not " + mutant);
  const double two_pi = 2 * std::numbers::pi;
  double block_err = 0, radius_sym = 0;
  Eigen::VectorXcd sym_eigs(n);
  Eigen::Index at = 0;
  for (int my = 0; my < N; ++my)
    for (int mx = 0; mx < N; ++mx) {
      const double kx = two_pi * mx / N, ky = two_pi * my / N;
      CMat9 As = CMat9::Zero();
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) {
          const std::complex<double> ph = std::polar(1.0, -(kx * i + ky * j));
          for (int q = 0; q < 9; ++q)
            for (int p = 0; p < 9; ++p) As(q, p) += J(q + 9 * (i + N * j), p) * ph;
        }
      const CMat9 A = symbol(C, stream_sign * kx, stream_sign * ky);
      block_err = std::max(block_err, (As - A).cwiseAbs().maxCoeff());
      Eigen::ComplexEigenSolver<CMat9> es(A, false);
      sym_eigs.segment(at, 9) = es.eigenvalues();
      at += 9;
      radius_sym = std::max(radius_sym, es.eigenvalues().cwiseAbs().maxCoeff());
    }
  Eigen::EigenSolver<Eigen::MatrixXd> full(J, false);
  const Eigen::VectorXcd eigs = full.eigenvalues();
  const double eig_dist = std::max(one_sided(eigs, sym_eigs), one_sided(sym_eigs, eigs));
  nlohmann::json out = {{"n", N}, {"dim", n}, {"model", spec.collision.trt ? "trt" : "bgk"}, {"lambda", spec.collision.lambda},
          {"magic", spec.collision.magic}, {"ux", ux}, {"uy", uy}, {"rho0", rho0}, {"h", h}, {"mutant", mutant},
          {"uniform_state_residual", fixed}, {"richardson_correction", richardson_gap},
          {"circulant_error", circulant}, {"in_place_vs_two_lattice", aa_diff},
          {"symbol_block_error", block_err}, {"eigenvalue_distance", eig_dist},
          {"spectral_radius_operator", eigs.cwiseAbs().maxCoeff()}, {"spectral_radius_symbol", radius_sym}};
  if (a.integer("dump", 0)) {  // the two spectra, for the report's figure
    for (auto [key, v] : {std::pair{"eigs_operator", &eigs}, {"eigs_symbol", &sym_eigs}}) {
      nlohmann::json re = nlohmann::json::array(), im = nlohmann::json::array();
      for (Eigen::Index i = 0; i < v->size(); ++i) { re.push_back((*v)(i).real()); im.push_back((*v)(i).imag()); }
      out[key] = {{"re", re}, {"im", im}};
    }
  }
  return out;
}

}  // namespace lbde::verification
