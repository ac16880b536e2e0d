#pragma once
// What every curved-wall link shares, the disks' (particle_boundary.*) and the circular
// container's (container_boundary.*): where a lattice link crosses a circle, and the value the
// bounce-back gives the population entering the fluid node from the wall (README.md in this folder).
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace lbde::coupling {

// Which side of the circle the fluid node is on: outside (a disk) or inside (a container).
enum class FluidSide { outside, inside };

// Fraction q in [0, 1] of the link from x (d = x - c from the centre) along e where it meets the
// circle of radius r: the root of |d + q e|^2 = r^2, i.e. a q^2 + 2 b q + c0 = 0 with a = |e|^2,
// b = d.e, c0 = |d|^2 - r^2 (exact circle intersection, Bouzidi et al. 2001). From outside the
// smaller root, from inside the larger one; each written without cancellation.
inline double circle_link_fraction(double dx, double dy, double ex, double ey, double r, FluidSide side) {
  const double a = ex * ex + ey * ey, b = dx * ex + dy * ey, c0 = dx * dx + dy * dy - r * r;
  const double s = std::sqrt(std::max(0.0, b * b - a * c0));
  double q = 0.5;
  if (side == FluidSide::outside) {
    // (-b - s) / a = c0 / (-b + s) (the node is outside, c0 >= 0, and the link points inwards, b < 0)
    const double den = -b + s;
    q = den > 0 ? c0 / den : 0.5;
  } else if (b <= 0) {
    q = (-b + s) / a;  // the node is inside, c0 <= 0: s >= |b|, no cancellation when b <= 0
  } else {
    const double den = b + s;  // (-b + s) / a = -c0 / (b + s) when b > 0
    q = den > 0 ? -c0 / den : 0.5;
  }
  return std::clamp(q, 0.0, 1.0);
}

// f_o(x_FB, t + dt), the population entering the fluid-boundary node from the wall, on one link k
// (o = opposite of k). fn: the population array; f_k(x_FB, t+) = fk was read at `in`; the one
// step -e_k from `in` is f_k(x_FB - e_k, t+), the one step -e_k from `out` is f_o(x_FB, t+)
// (both layouts, lb/layout.hpp); `moving` = -2 alpha_k V_b . e_k (paper eq. 6).
template <bool Interpolating>
inline double curved_bounce_back(const double* fn, std::size_t in, std::size_t out, std::ptrdiff_t shift_k,
                                 bool interpolated, double q, double fk, double moving) {
  if (!Interpolating || !interpolated) {
    // f_{-sigma i}(x_FB, t + dt) = f_{sigma i}(x_FB, t+) - 2 alpha V_b . e_i   (paper eq. 6; Ladd 1994)
    return fk + moving;
  }
  if (q < 0.5) {
    // f_o(x_FB, t+1) = 2q f_k(x_FB, t+) + (1 - 2q) f_k(x_FB - e_k, t+) + moving term
    // (Bouzidi, Firdaouss & Lallemand 2001, linear, q < 1/2; moving-wall term: Lallemand & Luo 2003).
    return 2.0 * q * fk + (1.0 - 2.0 * q) * fn[in - shift_k] + moving;
  }
  // f_o(x_FB, t+1) = [f_k(x_FB, t+) + (2q - 1) f_o(x_FB, t+) + moving term] / (2q)
  // (Bouzidi et al. 2001, linear, q >= 1/2; moving-wall term / 2q: Lallemand & Luo 2003).
  return (fk + (2.0 * q - 1.0) * fn[out - shift_k] + moving) / (2.0 * q);
}

}  // namespace lbde::coupling
