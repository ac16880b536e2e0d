#include "lb/boundary_wall.hpp"

#include <sstream>

namespace lbde::lb {

void WallBoundary::apply(const Lattice& lat, double* fn, double, double) {
  bounce(lat, fn, StreamedLayout{lat.padded_size(), lat});
}

void WallBoundary::fill_ghosts(const Lattice& lat, double* f, double, double) {
  bounce(lat, f, SwappedLayout{lat.padded_size(), lat});
}

template <class Layout>
void WallBoundary::bounce(const Lattice& lat, double* f, const Layout& at) const {
  const SideFrame fr(side_, lat);
  const bool moving = ux_ != 0.0 || uy_ != 0.0;
  constexpr int incoming[3] = {1, 5, 8};  // local directions entering through the side
  for (int s = 0; s < fr.length; ++s) {
    int i, j;
    fr.node(lat, s, i, j);
    const std::size_t p = lat.index(i, j);
    double rho = 1.0;
    if (moving) {
      // Density of the node: the sum of its post-collision populations (the collision conserved mass).
      rho = 0.0;
      for (int k = 0; k < D2Q9::Q; ++k) rho += f[at.post(k, p)];
    }
    for (int kl : incoming) {
      const int k = fr.global(kl), o = D2Q9::opp[k];
      // The node's own outgoing population o, bounced back at mid-link.
      double v = f[at.post(o, p)];
      // Ladd (1994) / paper eq. (6): f_k = f_opp(k)(t+) + 2 alpha (u_w . e_k), alpha = 3 w rho (C = 1).
      if (moving) v += 6.0 * D2Q9::w[k] * rho * (D2Q9::ex[k] * ux_ + D2Q9::ey[k] * uy_);
      f[at.entering(k, p)] = v;
    }
  }
}

std::string WallBoundary::describe() const {
  std::ostringstream s;
  s << side_name(side_) << ": halfway bounce-back wall";
  if (ux_ != 0.0 || uy_ != 0.0) s << " moving at (" << ux_ << ", " << uy_ << ") lattice units";
  return s.str();
}

}  // namespace lbde::lb
