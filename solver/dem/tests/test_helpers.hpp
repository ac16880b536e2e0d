#pragma once
// Small scene builders shared by the DE unit tests.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "dem/engine.hpp"

namespace lbde::dem::test_util {

/// Same length and the same bits in every element (NaNs and signed zeros included).
inline bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

inline MaterialParams basic_material(double kn_over_d = 1e6, double ks_over_kn = 0.4, double phi_deg = 20.0,
                                     double cn_over_d = 0.0, double cs_over_d = 0.0) {
  MaterialParams m;
  m.kn_over_d = kn_over_d;
  m.ks_over_kn = ks_over_kn;
  m.friction_deg = phi_deg;
  m.cn_over_d = cn_over_d;
  m.cs_over_d = cs_over_d;
  return m;
}

/// Hexagonal packing of nx x ny disks with spacing 2 r_mean; radii r_mean (1 + u), u uniform
/// in [lo, hi], so that a fraction of neighbours overlap slightly.
inline void add_hex_packing(Engine& e, int nx, int ny, double r_mean, double density, double lo, double hi,
                            std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  const double s = 2.0 * r_mean;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = s * (i + 0.5 * (j % 2));
      const double y = s * std::sqrt(3.0) / 2.0 * j;
      e.add_disk(x, y, r_mean * (1.0 + u(gen)), density);
    }
}

}  // namespace lbde::dem::test_util
