#pragma once
// Where a node's populations sit in one population array (component k at k * n), in the two
// layouts the solver meets: after a push sweep (two-lattice, or the odd AA sweep: `Streamed`) and
// after an even AA sweep (`Swapped`, Bailey et al. 2009). entering(k, p): the population k that
// enters node p (post-stream); post(k, p): node p's own post-collision population k. The sweeps,
// the boundaries and the fluid's accessors all address populations through these two.
#include <cstddef>

#include "lb/lattice.hpp"

namespace lbde::lb {

struct StreamedLayout {
  std::size_t n;
  const Lattice& lat;
  std::size_t entering(int k, std::size_t p) const { return k * n + p; }
  std::size_t post(int k, std::size_t p) const { return k * n + p + lat.shift(k); }
};
struct SwappedLayout {
  std::size_t n;
  const Lattice& lat;
  std::size_t entering(int k, std::size_t p) const { return D2Q9::opp[k] * n + p - lat.shift(k); }
  std::size_t post(int k, std::size_t p) const { return D2Q9::opp[k] * n + p; }
};

}  // namespace lbde::lb
