#include "lb/boundary_zou_he.hpp"

#include <sstream>
#include <stdexcept>

namespace lbde::lb {

ZouHeBoundary ZouHeBoundary::pressure(Side side, double rho) {
  ZouHeBoundary b(side, true);
  b.rho_ = b.rho0_ = rho;
  return b;
}

ZouHeBoundary ZouHeBoundary::velocity(Side side, std::vector<double> ux, std::vector<double> uy) {
  if (ux.size() != uy.size()) throw std::invalid_argument("Zou-He velocity: ux and uy sizes differ");
  ZouHeBoundary b(side, false);
  b.ux_ = b.ux0_ = std::move(ux);
  b.uy_ = b.uy0_ = std::move(uy);
  return b;
}

void ZouHeBoundary::set_time_scale(double scale) {
  rho_ = 1.0 + scale * scale * (rho0_ - 1.0);  // rho - 1 = p / (rho0 c_s^2), c_s^2 = C^2 / 3 with C = h / dt
  for (std::size_t k = 0; k < ux_.size(); ++k) ux_[k] = scale * ux0_[k], uy_[k] = scale * uy0_[k];
}

void ZouHeBoundary::apply(const Lattice& lat, double* fn, double gx, double gy) {
  close(lat, fn, gx, gy, StreamedLayout{lat.padded_size(), lat});
}

void ZouHeBoundary::fill_ghosts(const Lattice& lat, double* f, double gx, double gy) {
  close(lat, f, gx, gy, SwappedLayout{lat.padded_size(), lat});
}

template <class Layout>
void ZouHeBoundary::close(const Lattice& lat, double* fn, double gx, double gy, const Layout& at) const {
  const SideFrame fr(side_, lat);
  if (!is_pressure_ && int(ux_.size()) != fr.length)
    throw std::logic_error("Zou-He velocity profile length does not match the side");
  int g[D2Q9::Q];  // global index of each local direction
  for (int k = 0; k < D2Q9::Q; ++k) g[k] = fr.global(k);
  double gn, gt;  // body force per unit mass in the side's frame
  fr.to_local(gx, gy, gn, gt);
  for (int s = 0; s < fr.length; ++s) {
    int i, j;
    fr.node(lat, s, i, j);
    const std::size_t p = lat.index(i, j);
    double f[D2Q9::Q];
    for (int k = 0; k < D2Q9::Q; ++k) f[k] = fn[at.entering(g[k], p)];
    // Known part of the mass balance: S = f0 + f2 + f4 + 2 (f3 + f6 + f7)   (Zou & He 1997, eq. 19)
    const double S = f[0] + f[2] + f[4] + 2.0 * (f[3] + f[6] + f[7]);
    double rho, ut, jn;
    if (is_pressure_) {
      rho = rho_;
      ut = 0.0;
      jn = rho - S;  // mass balance sum f = rho fixes the normal momentum   (Zou & He 1997, eq. 19)
    } else {
      double un;
      fr.to_local(ux_[s], uy_[s], un, ut);
      // rho (1 - u_n) = S, with the Guo half-force shift u = (sum f e + F/2)/rho   (Zou & He eq. 19)
      rho = S / (1.0 - un + 0.5 * gn);
      // j = rho (u - F/2rho), the same as rho - S but without its cancellation (exact to round-off)
      jn = rho * (un - 0.5 * gn);
    }
    // Tangential momentum the populations must carry: j = rho u - F/2 (Guo et al. 2002).
    const double jt = rho * (ut - 0.5 * gt);
    // Non-equilibrium bounce-back of the normal population and the closure of the two diagonals
    // (Zou & He 1997, eqs. 20-22, with a tangential momentum term).
    f[1] = f[3] + (2.0 / 3.0) * jn;
    f[5] = f[7] - 0.5 * (f[2] - f[4]) + jn / 6.0 + 0.5 * jt;
    f[8] = f[6] + 0.5 * (f[2] - f[4]) + jn / 6.0 - 0.5 * jt;
    fn[at.entering(g[1], p)] = f[1];
    fn[at.entering(g[5], p)] = f[5];
    fn[at.entering(g[8], p)] = f[8];
  }
}

std::string ZouHeBoundary::describe() const {
  std::ostringstream s;
  s << side_name(side_) << ": Zou-He " << (is_pressure_ ? "pressure" : "velocity");
  if (is_pressure_) s << " (rho = " << rho_ << ")";
  return s.str();
}

}  // namespace lbde::lb
