#include "lb/boundary_periodic.hpp"

namespace lbde::lb {

void PeriodicBoundary::apply(const Lattice& lat, double* fn, double, double) {
  const std::size_t n = lat.padded_size();
  const int nx = lat.nx(), ny = lat.ny();
  if (x_) {
    // With y periodic too, the halo rows are wrapped as well so that the corner populations reach
    // the opposite corner after the y wrap below.
    const int j0 = y_ ? -1 : 0, j1 = y_ ? ny : ny - 1;
    for (int j = j0; j <= j1; ++j)
      for (int k = 1; k < D2Q9::Q; ++k) {
        double* fk = fn + k * n;
        if (D2Q9::ex[k] > 0) fk[lat.index(0, j)] = fk[lat.index(nx, j)];
        if (D2Q9::ex[k] < 0) fk[lat.index(nx - 1, j)] = fk[lat.index(-1, j)];
      }
  }
  if (y_) {
    for (int i = 0; i < nx; ++i)
      for (int k = 1; k < D2Q9::Q; ++k) {
        double* fk = fn + k * n;
        if (D2Q9::ey[k] > 0) fk[lat.index(i, 0)] = fk[lat.index(i, ny)];
        if (D2Q9::ey[k] < 0) fk[lat.index(i, ny - 1)] = fk[lat.index(i, -1)];
      }
  }
}

void PeriodicBoundary::fill_ghosts(const Lattice& lat, double* f, double, double) {
  // The halo cell beyond one side stands for the node at the opposite side: it gets that node's
  // post-collision populations (swapped layout) in the slots the edge nodes read, i.e. those
  // pointing out of the domain through the halo cell's side.
  const std::size_t n = lat.padded_size();
  const int nx = lat.nx(), ny = lat.ny();
  if (x_) {
    for (int j = 0; j < ny; ++j)
      for (int k = 1; k < D2Q9::Q; ++k) {
        double* fk = f + k * n;
        if (D2Q9::ex[k] < 0) fk[lat.index(-1, j)] = fk[lat.index(nx - 1, j)];
        if (D2Q9::ex[k] > 0) fk[lat.index(nx, j)] = fk[lat.index(0, j)];
      }
  }
  if (y_) {
    // With x periodic too, the halo columns' ends (the corners) are wrapped as well.
    const int i0 = x_ ? -1 : 0, i1 = x_ ? nx : nx - 1;
    for (int i = i0; i <= i1; ++i)
      for (int k = 1; k < D2Q9::Q; ++k) {
        double* fk = f + k * n;
        if (D2Q9::ey[k] < 0) fk[lat.index(i, -1)] = fk[lat.index(i, ny - 1)];
        if (D2Q9::ey[k] > 0) fk[lat.index(i, ny)] = fk[lat.index(i, 0)];
      }
  }
}

std::string PeriodicBoundary::describe() const {
  return std::string("periodic in") + (x_ ? " x" : "") + (y_ ? " y" : "");
}

}  // namespace lbde::lb
