#pragma once
// Moving disks as lattice boundaries: the links between fluid-boundary (FB) and solid-boundary (SB)
// nodes, the bounce-back on them and the momentum-exchange force and torque per disk, all in lattice
// units. Two bounce-back schemes (README.md in this folder):
//   simple  - Ladd's (1994) modified bounce-back, the wall at the middle of every link (paper eq. 6);
//   bouzidi - the linear interpolated bounce-back of Bouzidi, Firdaouss & Lallemand (2001), the wall
//             where the link crosses the circle (distance q from the FB node, exact intersection).
// Force per link, both schemes: the momentum the fluid loses through the link,
//   F = (f_k(x_FB, t+) + f_opp(k)(x_FB, t + dt)) e_k   (Ladd 1994; Mei et al. 2002),
// which for the simple scheme is exactly paper eq. 7.
#include <cstdint>
#include <vector>

#include "coupling/disk_geometry.hpp"
#include "coupling/solid_map.hpp"
#include "lb/boundary.hpp"

namespace lbde::coupling {

enum class BounceBack { simple, bouzidi };

struct BoundaryLink {
  std::size_t p;      // padded index of the FB node
  int i, j;           // the FB node
  int k;              // direction from the FB node to the SB node (sigma i)
  std::int32_t disk;  // owner of the SB node
  double q;           // wall distance from the FB node along the link, in link lengths: [0, 1]
  bool interpolated;  // bouzidi: this link uses the interpolation (false: simple bounce-back fallback)
  bool second_fluid;  // bouzidi: the second node x_FB - e_k is a fluid node of the lattice
  std::uint32_t node;  // ordinal of the FB node among the disk's FB nodes (its links are consecutive)
};

// Where the link from node (i, j) along e_k first meets the circle of disk d: the fraction
// q in [0, 1] of the link, from |x + q e_k - c|^2 = r^2 (smaller root; exact circle intersection).
double link_wall_fraction(const DiskGeometry& g, std::size_t d, int i, int j, int k);

class ParticleBoundary final : public lb::RowFusedBoundary {
 public:
  ParticleBoundary(const SolidMap& map, const DiskGeometry& disks, BounceBack scheme = BounceBack::simple)
      : map_(map), disks_(disks), scheme_(scheme) {}

  // Finds the links of every disk around its nodes (call after SolidMap::update with the changes it
  // reported): only the disks that own a node within two nodes of a change are scanned again (a
  // link depends on its FB, SB and, for bouzidi, second node); all of them on the first call or when
  // the number of disks changed. The bouzidi wall distances q follow the disks every call.
  void rebuild_links(const lb::Lattice& lat, const std::vector<NodeChange>& changes);
  // Bounce-back on every link and the force/torque sums of this step.
  void apply(const lb::Lattice& lat, double* fn, double gx, double gy) override;
  // The same links, forces and torques for the in-place (AA) fluid after its even sweep.
  void fill_ghosts(const lb::Lattice& lat, double* f, double gx, double gy) override;
  bool in_place_ready() const override { return true; }
  // Row-fused form (the in-place fluid's sweep hands over its rows): a disk's links run when the
  // last row of its FB nodes is handed over if the others were (its rows are then still in cache),
  // on the thread handing it over; else, next to another thread's block, in finish_rows() after
  // the sweep. The same arithmetic per disk as apply()/fill_ghosts(), the same bits.
  void begin_rows(const lb::Lattice& lat) override;
  void apply_rows(const lb::Lattice& lat, double* f, bool swapped, int j0, int j1) override;
  void finish_rows(const lb::Lattice& lat, double* f, bool swapped) override;
  lb::BoundaryStage stage() const override { return lb::BoundaryStage::Wall; }
  std::string describe() const override;

  BounceBack scheme() const { return scheme_; }
  // Every link, disk after disk (a copy, for inspection), and their number.
  std::vector<BoundaryLink> links() const;
  std::size_t link_count() const { return nlinks_; }
  // The fluid's density field (lb::Fluid::keep_density, padded indexing), written by the sweep
  // that precedes the links: alpha then takes the FB node's density from it instead of summing
  // the node's populations (the same density up to round-off: the collision conserves mass).
  // nullptr (default): sum them.
  void set_density(const double* rho) { density_ = rho; }
  // alpha of the moving-wall term with rho0 (lattice 1, Ladd 1994's incompressible form) instead of
  // the FB node's density (paper eq. 6, the default).
  void set_wall_density_rho0(bool on) { wall_rho0_ = on; }
  // Links of the last rebuild that fell back to simple bounce-back (bouzidi only).
  std::size_t fallback_links() const { return fallbacks_; }
  // Force and torque on each disk from the last step's links (before the two-step average).
  const std::vector<double>& fx() const { return fx_; }
  const std::vector<double>& fy() const { return fy_; }
  const std::vector<double>& torque() const { return tq_; }
  // Fluid mass the links added in the last step, sum of (f_o(t + dt) - f_k(t+)): zero for simple
  // bounce-back on disks at rest; moving walls and the interpolation exchange a little mass.
  double link_mass() const { return link_mass_; }
  // Wall-clock seconds spent on the links since construction (the coupler's "forces" share): all
  // of apply()/fill_ghosts(); in the row-fused form, the time the first thread spends in
  // apply_rows() and finish_rows() (its share of the links, which run inside the sweep).
  double apply_seconds() const { return apply_s_; }

 private:
  // Swapped: the populations after an even AA sweep (lb::SwappedLayout), else after a push or odd
  // AA sweep (lb::StreamedLayout).
  template <bool Swapped>
  void exchange(double* f);
  // Zero the per-disk sums before a step's links; the step's link mass from the per-disk masses.
  void reset_sums();
  void sum_mass();
  // The links of disk d (Interpolating: the bouzidi scheme); returns the fluid mass they added.
  template <bool Swapped, bool Interpolating>
  double exchange_disk(std::size_t d, double* f);
  // What the link loop reads of a link, 32 B (the links of all disks are read once per step, from
  // beyond the L2 cache: their size is the loop's cost). a = slot opp(k) of x_FB, b = slot k of
  // x_SB = x_FB + e_k in the population array (component m at m * padded size): after a push (or
  // odd AA) sweep the link reads f_k(x_FB, t+) at b and writes the population entering x_FB from
  // the wall at a, after an even AA sweep the other way round (lb/layout.hpp).
  struct HotLink {
    std::uint32_t a, b;
    std::uint32_t node;         // BoundaryLink::node
    std::uint8_t k;             // BoundaryLink::k
    std::uint8_t interpolated;  // BoundaryLink::interpolated
    double wx, wy;              // the wall point x_FB + q e_k (lattice units)
  };
  static_assert(sizeof(HotLink) == 32);
  const SolidMap& map_;
  const DiskGeometry& disks_;
  BounceBack scheme_;
  std::vector<std::vector<HotLink>> hot_;  // per disk, in the order of per_disk_
  std::vector<std::vector<double>> q_;     // per disk: BoundaryLink::q (bouzidi)
  void scan_disk(const lb::Lattice& lat, std::size_t d);
  std::vector<std::vector<BoundaryLink>> per_disk_;  // links of each disk, in box scan order
  std::vector<std::uint8_t> affected_;               // scratch of rebuild_links
  std::size_t nlinks_ = 0;                           // links of all disks
  std::vector<std::vector<std::size_t>> nodes_;      // FB nodes of each disk (padded index), in link order
  std::vector<std::size_t> node_offset_;             // first FB node of each disk in rho_ (size disks + 1)
  std::vector<double> rho_;                          // scratch: density of each disk's FB nodes
  std::vector<std::uint32_t> order_;                 // disks in row order of their boxes (cache reuse)
  std::vector<double> mass_;                         // scratch: link mass per disk
  // Row-fused form: each disk under the last row of its FB nodes (row j's disks:
  // [row_start_[j], row_start_[j + 1])); per step, the sweep's epoch in each handed-over row and in
  // each disk whose links ran inside the sweep (no read-modify-write: plain release stores).
  std::vector<std::uint32_t> row_disks_;
  std::vector<std::size_t> row_start_;
  std::vector<std::vector<int>> link_rows_;  // per disk, the rows of its links in link order (the scan's)
  std::vector<std::uint32_t> handed_, ran_;
  std::uint32_t epoch_ = 0;
  template <bool Swapped>
  void exchange_rows(double* f, int j0, int j1);
  template <bool Swapped>
  void run_disk(std::size_t d, double* f);
  std::size_t n_ = 0;                       // padded lattice size (component stride)
  std::ptrdiff_t shift_[lb::D2Q9::Q] = {};  // index shift of each direction
  std::size_t fb_of_a_[lb::D2Q9::Q] = {};   // opp(k) x padded size: HotLink::a minus the FB node's index
  std::size_t fallbacks_ = 0;
  const double* density_ = nullptr;
  bool wall_rho0_ = false;  // set_wall_density_rho0
  std::vector<double> fx_, fy_, tq_;
  double link_mass_ = 0;
  double apply_s_ = 0;
};

}  // namespace lbde::coupling
