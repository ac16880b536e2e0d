#pragma once
// A boundary operator fills, after streaming, the populations that entered edge nodes from the halo.
// Operators run in stage order: periodic wraps, then walls, then Zou-He closures (which may use the
// populations a neighbouring wall has just provided; see docs in README of solver/lb).
#include <string>

#include "lb/lattice.hpp"
#include "lb/layout.hpp"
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
  // The LB step is now `scale` times the step the operator was built for (an adaptive step, h and
  // nu fixed; Dupuis & Chopard 2003): lattice velocities are scale x their built values, lattice
  // density deviations scale^2 x theirs (the physical pressure is kept). Set from the built values,
  // not the previous ones, so that a level's values do not depend on the path to it. Operators with
  // no lattice-unit values of their own (periodic, walls at rest, the disk links, which read the
  // disks' velocities anew at every map) keep the default.
  virtual void set_time_scale(double scale);
};

inline void Boundary::set_time_scale(double) {}
inline void Boundary::fill_ghosts(const Lattice&, double*, double, double) {}

// A boundary with a row-fused form for the in-place sweep: together, begin_rows(), apply_rows() on
// every row and finish_rows() do what apply() (swapped = false, after an odd sweep) or
// fill_ghosts() (swapped = true, after an even one) does. apply_rows() is called from inside the
// sweep (CollideStream::RowHook) once rows [j0, j1) and their neighbour rows are swept, while they
// are in cache, each row once, concurrently on disjoint rows; the operator may do its work there or
// as soon as all the rows a piece of it needs were handed over. Only for operators that read no
// population another operator writes in the same step and write none another reads (the fluid runs
// them before the others): the disk links (coupling::ParticleBoundary). The fluid finds these
// operators once, when they are added, not at every step.
class RowFusedBoundary : public Boundary {
 public:
  virtual void begin_rows(const Lattice& lat) = 0;
  virtual void apply_rows(const Lattice& lat, double* f, bool swapped, int j0, int j1) = 0;
  virtual void finish_rows(const Lattice& lat, double* f, bool swapped) = 0;
};

}  // namespace lbde::lb
