#include "solver_step.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>

namespace lbde::verification {

SolverStep::SolverStep(const FluidFactory& make) : fluid_(make()) {
  nx_ = fluid_->lattice().nx();
  ny_ = fluid_->lattice().ny();
  std::ostringstream o;
  fluid_->save_state(o);
  image_ = o.str();
  // The image ends with one population array (in place) or two (two lattices), the current first.
  const std::size_t array = sizeof(double) * 9 * fluid_->lattice().padded_size();
  const std::size_t arrays = fluid_->in_place() ? 1 : 2;
  if (image_.size() < arrays * array) throw std::runtime_error("SolverStep: unexpected fluid state image");
  offset_ = image_.size() - arrays * array;
}

void SolverStep::load(const std::vector<double>& f) {
  // The image was saved at construction: natural layout (not swapped), so the array written here
  // holds each node's post-stream populations at their own node in either storage.
  const auto& lat = fluid_->lattice();
  const std::size_t n = lat.padded_size();
  char* base = image_.data() + offset_;
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i)
      for (int q = 0; q < 9; ++q) {
        const double v = f[q + 9 * (i + std::size_t(nx_) * j)];
        std::memcpy(base + sizeof(double) * (q * n + lat.index(i, j)), &v, sizeof v);
      }
  std::istringstream in(image_);
  fluid_->load_state(in);
  // The image's layout is inferred (the arrays last); read the state back so that a change of the
  // fluid's state format fails here instead of analysing another state.
  if (state() != f) throw std::runtime_error("SolverStep: the fluid's state image has an unexpected layout");
}

void SolverStep::step(const std::vector<double>& f, std::vector<double>& out, int steps) {
  load(f);
  for (int s = 0; s < steps; ++s) fluid_->step();
  out = state();
}

std::vector<double> SolverStep::state() const {
  std::vector<double> v(dim());
  double p[9];
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      fluid_->populations(i, j, p);
      for (int q = 0; q < 9; ++q) v[q + 9 * (i + std::size_t(nx_) * j)] = p[q];
    }
  return v;
}

std::vector<double> SolverStep::equilibrium(double rho, double ux, double uy) {
  fluid_->init_equilibrium(rho, ux, uy);
  return state();
}

void jacobian_column(SolverStep& s, const std::vector<double>& f0, std::size_t c, double h,
                     std::vector<double>& col, std::vector<double>* second) {
  std::vector<double> f = f0, p1, m1, p2, m2;
  f[c] = f0[c] + h;       s.step(f, p1);
  f[c] = f0[c] - h;       s.step(f, m1);
  f[c] = f0[c] + 2 * h;   s.step(f, p2);
  f[c] = f0[c] - 2 * h;   s.step(f, m2);
  col.resize(f0.size());
  if (second) second->resize(f0.size());
  for (std::size_t r = 0; r < f0.size(); ++r) {
    const double d1 = (p1[r] - m1[r]) / (2 * h), d2 = (p2[r] - m2[r]) / (4 * h);
    col[r] = (4 * d1 - d2) / 3;  // Richardson extrapolation of the central difference
    if (second) (*second)[r] = d1;
  }
}

}  // namespace lbde::verification
