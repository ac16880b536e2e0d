#include "coupling/container_boundary.hpp"

#include <stdexcept>

#include "coupling/curved_link.hpp"
#include "lb/layout.hpp"

namespace lbde::coupling {

using lb::D2Q9;

ContainerBoundary::ContainerBoundary(const lb::Lattice& lat, const ContainerGeometry& g, BounceBack scheme)
    : nx_(lat.nx()), geom_(g), omega_built_(g.omega), scheme_(scheme) {
  if (!(g.r > 0)) throw std::invalid_argument("container radius must be > 0");
  const int nx = lat.nx(), ny = lat.ny();
  mask_.assign(std::size_t(nx) * ny, 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double dx = i - g.x, dy = j - g.y;
      if (dx * dx + dy * dy < g.r * g.r) mask_[std::size_t(i) + std::size_t(nx) * j] = -1;  // strictly inside
    }
  // The links, in row-major order of their FB nodes, directions in increasing k.
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (!fluid(i, j)) continue;
      for (int k = 1; k < D2Q9::Q; ++k) {
        const int si = i + D2Q9::ex[k], sj = j + D2Q9::ey[k];
        if (si < 0 || sj < 0 || si >= nx || sj >= ny)
          throw std::invalid_argument("container: fluid node (" + std::to_string(i) + ", " + std::to_string(j) +
                                      ") inside the circle has a neighbour off the lattice; the circle must lie "
                                      "inside the box, a node spacing from each side");
        if (fluid(si, sj)) continue;
        ContainerLink L{i, j, k, 0.5, false};
        if (scheme == BounceBack::bouzidi) {
          // the FB node inside the circle: the larger root (curved_link.hpp)
          L.q = circle_link_fraction(i - g.x, j - g.y, D2Q9::ex[k], D2Q9::ey[k], g.r, FluidSide::inside);
          // q < 1/2 interpolates with the second node x_FB - e_k, which must be fluid (Bouzidi et al. 2001)
          const int fi = i - D2Q9::ex[k], fj = j - D2Q9::ey[k];
          const bool second = fi >= 0 && fj >= 0 && fi < nx && fj < ny && fluid(fi, fj);
          L.interpolated = L.q >= 0.5 || second;
          if (!L.interpolated) {
            L.q = 0.5;
            ++fallbacks_;
          }
        }
        links_.push_back(L);
        fb_.push_back(lat.index(i, j));
        wx_.push_back(i + L.q * D2Q9::ex[k]);
        wy_.push_back(j + L.q * D2Q9::ey[k]);
      }
    }
}

std::string ContainerBoundary::describe() const {
  return scheme_ == BounceBack::bouzidi ? "circular container: Bouzidi-Firdaouss-Lallemand interpolated bounce-back"
                                        : "circular container: Ladd modified bounce-back";
}

template <class Layout, bool Interpolating>
void ContainerBoundary::exchange(const Layout& lay, double* fn) {
  const double xc = geom_.x, yc = geom_.y, om = geom_.omega;
  double sfx = 0, sfy = 0, stq = 0, mass = 0;
  for (std::size_t l = 0; l < links_.size(); ++l) {
    const ContainerLink& L = links_[l];
    const int k = L.k, o = D2Q9::opp[k];
    const std::size_t p = fb_[l];
    // f_k(x_FB, t+) leaves through the link; f_o(x_FB, t + dt) enters from the wall (lb/layout.hpp)
    const std::size_t in = lay.post(k, p), out = lay.entering(o, p);
    double rho = 0;  // the FB node's density, the sum of its post-collision populations
    for (int m = 0; m < D2Q9::Q; ++m) rho += fn[lay.post(m, p)];
    const double fk = fn[in];
    const double ex = D2Q9::ex[k], ey = D2Q9::ey[k];
    // Wall velocity at the wall point x_FB + q e_k, V_b = omega x r (paper eq. 6; simple: q = 1/2).
    const double rx = wx_[l] - xc, ry = wy_[l] - yc;
    const double eu = ex * (-om * ry) + ey * (om * rx);
    // moving-wall term -2 alpha_k V_b . e_k, alpha_k = 3 w_k rho (paper eq. 6, after it)
    const double moving = -2.0 * (3.0 * D2Q9::w[std::size_t(k)]) * rho * eu;
    // simple (paper eq. 6) or Bouzidi et al. (2001) with the moving-wall term (curved_link.hpp)
    const double fo = curved_bounce_back<Interpolating>(fn, in, out, lay.lat.shift(k), L.interpolated, L.q, fk, moving);
    fn[out] = fo;
    mass += fo - fk;
    // Momentum the fluid loses through the link, F = (f_k(t+) + f_o(t + dt)) e_k (Ladd 1994; Mei et al. 2002)
    const double f = fk + fo;
    sfx += f * ex;
    sfy += f * ey;
    // T = r_c x F, r_c from the centre to the wall point (paper eq. 8)
    stq += rx * (f * ey) - ry * (f * ex);
  }
  fx_ = sfx, fy_ = sfy, tq_ = stq, mass_ = mass;
}

void ContainerBoundary::apply(const lb::Lattice& lat, double* fn, double, double) {
  const lb::StreamedLayout lay{lat.padded_size(), lat};
  scheme_ == BounceBack::bouzidi ? exchange<lb::StreamedLayout, true>(lay, fn) : exchange<lb::StreamedLayout, false>(lay, fn);
}

void ContainerBoundary::fill_ghosts(const lb::Lattice& lat, double* f, double, double) {
  const lb::SwappedLayout lay{lat.padded_size(), lat};
  scheme_ == BounceBack::bouzidi ? exchange<lb::SwappedLayout, true>(lay, f) : exchange<lb::SwappedLayout, false>(lay, f);
}

}  // namespace lbde::coupling
