#pragma once
// A boundary operator fills, after streaming, the populations that entered edge nodes from the halo.
// Operators run in stage order: periodic wraps, then walls, then Zou-He closures (which may use the
// populations a neighbouring wall has just provided; see docs in README of solver/lb).
#include <string>

#include "lb/lattice.hpp"
#include "lb/populations.hpp"

namespace lbde::lb {

enum class BoundaryStage { Periodic = 0, Wall = 1, Open = 2 };

class Boundary {
 public:
  virtual ~Boundary() = default;
  // `fn`: base of the freshly streamed state (component k at fn + k * padded_size).
  // (gx, gy): uniform body force per unit mass, lattice units.
  virtual void apply(const Lattice& lat, double* fn, double gx, double gy) = 0;
  // The same boundary for the in-place AA sweep (CollideStream::run_in_place), before its odd
  // sweep: `f` holds each node's post-collision populations in the swapped layout (f*_k(x) in
  // slot opp(k) of x); the operator writes, into the halo slot that the odd sweep reads (slot opp(k)
  // of x - e_k), the value apply() would give the population k entering edge node x. apply() then
  // runs after the odd sweep as after a two-lattice sweep. Only when in_place_ready().
  virtual void fill_ghosts(const Lattice& lat, double* f, double gx, double gy);
  virtual bool in_place_ready() const { return false; }
  virtual BoundaryStage stage() const = 0;
  virtual std::string describe() const = 0;
};

inline void Boundary::fill_ghosts(const Lattice&, double*, double, double) {}

// Where a boundary finds a node's populations, in the two layouts it meets: after a (two-lattice or
// odd AA) push sweep (`Streamed`) and after an even AA sweep (`Swapped`). entering(k, p): the
// population k that enters node p; post(k, p): node p's own post-collision population k.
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
