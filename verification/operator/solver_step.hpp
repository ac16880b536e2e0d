#pragma once
// The solver's own time step as a map on state vectors, and its Jacobian.
// A state vector holds the post-stream populations of every node, f[q + 9 (i + nx j)] (the
// solver's direction order, paper eq. 1). step() loads it into an lb::Fluid (through the fluid's
// public save_state / load_state), calls lb::Fluid::step() and reads the populations back
// (lb::Fluid::populations): the map analysed is the one `lbde run` steps.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lb/fluid.hpp"

namespace lbde::verification {

using FluidFactory = std::function<std::unique_ptr<lb::Fluid>()>;

class SolverStep {
 public:
  explicit SolverStep(const FluidFactory& make);
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::size_t dim() const { return std::size_t(9) * nx_ * ny_; }
  // out = S^steps(f).
  void step(const std::vector<double>& f, std::vector<double>& out, int steps = 1);
  // The fluid's state as a vector (after construction: its initial state).
  std::vector<double> state() const;
  // f = f^eq(rho, u) at every node through lb::Fluid::init_equilibrium (the Guo shift included).
  std::vector<double> equilibrium(double rho, double ux, double uy);
  lb::Fluid& fluid() { return *fluid_; }

 private:
  void load(const std::vector<double>& f);
  std::unique_ptr<lb::Fluid> fluid_;
  int nx_, ny_;
  std::string image_;        // a save_state image; its first population array is overwritten
  std::size_t offset_ = 0;   // byte offset of that array in the image
};

// Column c of the Jacobian dS/df at f0 by central differences with Richardson extrapolation:
// (4 D(h) - D(2h)) / 3, D(h) = (S(f0 + h e_c) - S(f0 - h e_c)) / (2 h), truncation O(h^4).
// `second`, if given, receives the plain central difference D(h) (its distance to the extrapolated
// column estimates the differencing error).
void jacobian_column(SolverStep& s, const std::vector<double>& f0, std::size_t c, double h,
                     std::vector<double>& col, std::vector<double>* second = nullptr);

}  // namespace lbde::verification
