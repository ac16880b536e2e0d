#pragma once
// The lattice Boltzmann fluid: a lattice, its populations, one collide-stream sweep and the ordered
// boundary operators, composed into a time step. Everything here is in lattice units.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "lb/boundary.hpp"
#include "lb/collide_stream.hpp"
#include "lb/lattice.hpp"
#include "lb/layout.hpp"
#include "lb/moments.hpp"
#include "lb/populations.hpp"

namespace lbde::lb {

struct MacroFields {
  std::vector<double> rho, ux, uy;  // node (i, j) at i + nx * j
};

// How the populations are stored and streamed. in_place: one array and the AA pattern
// (CollideStream::run_in_place), 144 B moved per node and step with ordinary stores; possible when
// every boundary operator has an in-place form (Boundary::in_place_ready: periodic, walls, Zou-He;
// not the disk links of the coupling). two_lattice: the push sweep between two arrays.
// automatic: in_place when possible. Both give the same bits after every step.
enum class Storage { automatic, two_lattice, in_place };

class Fluid {
 public:
  // Throws std::invalid_argument for Storage::in_place with a boundary that has no in-place form.
  Fluid(int nx, int ny, std::unique_ptr<CollideStream> sweep,
        std::vector<std::unique_ptr<Boundary>> boundaries, double gx = 0.0, double gy = 0.0,
        Storage storage = Storage::automatic);

  // f_i = f_i^eq(rho, u) everywhere (paper eq. 3).
  void init_equilibrium(double rho, double ux, double uy);
  // f_i = f_i^eq(rho(i, j), u(i, j)) from a per-node initial state set(i, j, rho, ux, uy).
  void init_equilibrium(const std::function<void(int, int, double&, double&, double&)>& set);
  // One LB step: collide and stream (eqs. 2, 5), then the boundaries in stage order.
  void step();
  // Adds a boundary operator (kept in stage order); returns it for its owner's use. One without an
  // in-place form turns an automatic in-place fluid into a two-lattice one (state kept).
  Boundary& add_boundary(std::unique_ptr<Boundary> b);
  // The LB step changes by s = dt' / dt, h and nu fixed (an adaptive step): every node not skipped
  // (skip[i + nx j] >= 0, e.g. a solid map's owners; nullptr: none) is carried into the new units
  // (lb/time_rescale.hpp, deviations of the density about rho_ref), the sweep becomes `next` (the
  // same collision at the new step's lambda+), and the body force and every boundary take the time
  // scale `scale` = the new step / the step they were built for (Boundary::set_time_scale).
  // Natural layout only (!swapped(): any state of a two-lattice fluid, an in-place one after an odd
  // sweep); throws std::logic_error otherwise.
  void rescale_time(double s, double scale, std::unique_ptr<CollideStream> next, double rho_ref,
                    const std::int32_t* skip);
  // The parameters of time scale `scale` without touching the populations (a checkpoint's state is
  // already in its step's units): the sweep becomes `next`, the body force and the boundaries follow.
  void set_time_scale(double scale, std::unique_ptr<CollideStream> next);
  // In place, after an even sweep: populations in the swapped layout, halo ghosts filled.
  bool swapped() const { return swapped_; }
  // The largest |u| (Guo velocity, lattice units: u / C) over the nodes not skipped (as rescale_time).
  double max_speed(const std::int32_t* skip) const;
  // Mean density over the nodes not skipped.
  double mean_density(const std::int32_t* skip) const;
  // Sets node (i, j) to f^eq(rho, u) with the Guo shift (used to refill uncovered nodes).
  void set_equilibrium(int i, int j, double rho, double ux, double uy);

  const Lattice& lattice() const { return lat_; }
  long steps() const { return steps_; }
  double gx() const { return gx_; }
  double gy() const { return gy_; }
  const CollideStream& sweep() const { return *sweep_; }
  const std::vector<std::unique_ptr<Boundary>>& boundaries() const { return boundaries_; }
  // In place: whether boundaries with a row-fused form (RowFusedBoundary) run inside the sweep
  // (default) or after it like the others; the same bits either way (a switch for benchmarks).
  void set_row_fusion(bool on) { row_fusion_ = on; }
  bool row_fusion() const { return row_fusion_; }
  // Keep each node's density of the last sweep (padded indexing, density()): the disk links read it
  // for their moving-wall term instead of summing populations again; costs 8 B per node and step.
  void keep_density(bool on);
  const double* density() const { return density_.empty() ? nullptr : density_.data(); }
  // Whether the fluid streams in place (AA pattern), and a name for reports.
  bool in_place() const { return in_place_; }
  std::string storage_name() const { return in_place_ ? "in-place (AA pattern)" : "two lattices (push)"; }

  // Moments of node (i, j), with the Guo half-force shift.
  Moments node(int i, int j) const;
  // node(i, j) for every node of row j into out[0, nx): the same operations in the same order (the
  // same bits), one pass over the row's nine runs of populations instead of a call per node.
  void row_moments(int j, Moments* out) const;
  // The post-stream populations of node (i, j) (in either layout of the AA pattern).
  void populations(int i, int j, double f[D2Q9::Q]) const;
  void fields(MacroFields& out) const;
  // The divergence scan: index i + nx j of the first node whose density is not > 0 or whose speed
  // |u| (with the Guo half-force shift) is not < u_limit, or whose state is not finite; nodes with
  // skip[i + nx j] >= 0 (e.g. a solid map's owners; nullptr: none) are not looked at. -1 if none.
  // One branch-free pass over the populations per row, cheap against a step.
  long long first_unbounded(double u_limit, const std::int32_t* skip) const;
  // Exact state for checkpoint/restart: the storage and its layout, the population array(s) (one
  // in place, two otherwise) and the step count (binary).
  void save_state(std::ostream& out) const;
  // Reads what save_state wrote into a fluid built from the same scene; throws std::runtime_error
  // on a mismatch or a truncated stream.
  void load_state(std::istream& in);
  // Total mass sum(rho) and momentum sum(rho u) over the nodes, lattice units.
  void totals(double& mass, double& jx, double& jy) const;

 private:
  Lattice lat_;
  Populations pop_;
  std::unique_ptr<CollideStream> sweep_;
  std::vector<std::unique_ptr<Boundary>> boundaries_;
  // The row-fused form of each boundary (nullptr: none), in the order of boundaries_, and those that
  // have one; found once in index_fused() when the boundaries change, not at every step.
  std::vector<RowFusedBoundary*> fused_of_;
  std::vector<RowFusedBoundary*> fused_;
  void index_fused();
  bool row_fusion_ = true;
  std::vector<double> density_;  // keep_density(): rho of each node at its last collision
  double* density_out() { return density_.empty() ? nullptr : density_.data(); }  // for the sweep
  // Index of the post-stream population k of padded node p in the current array.
  std::size_t slot(int k, std::size_t p) const {
    return swapped_ ? SwappedLayout{lat_.padded_size(), lat_}.entering(k, p)
                    : StreamedLayout{lat_.padded_size(), lat_}.entering(k, p);
  }
  // Brings a swapped in-place state back to the natural layout (when leaving the AA pattern).
  void unswap();
  // One in-place (AA) sweep, even or odd, with the boundaries: the row-fused ones inside the sweep.
  void step_in_place(bool even);

  double gx_, gy_;
  double gx0_, gy0_;  // as built (time scale 1)
  long steps_ = 0;
  Storage storage_;
  bool in_place_ = false;
  bool swapped_ = false;  // in place, after an even sweep: f*_k(x) in slot opp(k) of x, halo ghosts filled
};

}  // namespace lbde::lb
