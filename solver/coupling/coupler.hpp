#pragma once
// The LB-DE coupling of paper section 2.3: per LB step, map the disks on the lattice, collide and
// stream with the disks as moving boundaries, take the momentum-exchange forces (averaged over two
// LB steps), then advance the discrete elements by n sub-steps with those forces held constant.
// Depends on both sides (lb, dem); neither depends on it. See README.md in this folder.
#include <iosfwd>
#include <memory>
#include <vector>

#include "coupling/disk_geometry.hpp"
#include "coupling/particle_boundary.hpp"
#include "coupling/solid_map.hpp"
#include "dem/divergence.hpp"
#include "dem/engine.hpp"
#include "lb/fluid.hpp"
#include "units/unit_converter.hpp"

namespace lbde::coupling {

// The hydrodynamic load on a free disk is not finite: the fluid around it diverged in this LB step
// before the lattice's own scan saw it (Coupler::hand_over_forces). A DivergenceError at the disk
// (where = particle), of the fluid rather than of the DE.
class FluidLoadDiverged : public dem::DivergenceError {
 public:
  using dem::DivergenceError::DivergenceError;
};

struct CouplingOptions {
  double radius_factor = 1.0;   // the fluid sees radius * factor (<= 1; fluid passes between touching disks)
  double thickness = 1.0;       // m: force per unit depth (2D momentum exchange) x thickness = DEM force
  bool average_two_steps = true;  // paper 2.2: forces averaged over two consecutive LB steps
  long substeps = 1;            // DE steps per LB step: dt_LB = n dt_DE (paper 2.3)
  bool force_dt = false;        // accept a DE step above the critical one
  BounceBack bounce_back = BounceBack::simple;  // Ladd (paper eq. 6) or Bouzidi et al. (2001)
  bool wall_density_rho0 = false;  // the moving-wall term's alpha with rho0 instead of the FB node's density
  // Periodic fluid axes. Disks are mapped inside the lattice only (no images across a periodic side):
  // map() refuses a disk that reaches the first or last node column (row) of a periodic axis.
  bool periodic_x = false, periodic_y = false;
};

// Mass and momentum exchanged with the disks by covering and uncovering nodes, lattice units.
// A covered node's fluid (its density and momentum) leaves the fluid; an uncovered node is refilled
// with f^eq(mean density of its fluid neighbours, surface velocity of the disk that left), which
// creates that density and momentum. Neither is given to (or taken from) the disks.
struct MassLedger {
  double covered = 0;    // fluid mass removed when disks covered nodes
  double uncovered = 0;  // fluid mass created when refilling uncovered nodes
  long nodes_covered = 0, nodes_uncovered = 0;
  double jx_covered = 0, jy_covered = 0;      // fluid momentum removed with the covered nodes
  double jx_uncovered = 0, jy_uncovered = 0;  // fluid momentum created in the refilled nodes
};

// Wall-clock seconds of each phase of the coupled steps so far (the phases of Coupler::step).
struct CouplerTimers {
  double map_s = 0;             // map(): disks -> solid map, refill of uncovered nodes, boundary links
  double collide_stream_s = 0;  // fluid_step() without the disk links (sweep + domain boundaries)
  double links_s = 0;           // the disk links inside fluid_step(): bounce-back, momentum exchange
  double hand_over_s = 0;       // hand_over_forces(): SI forces, two-step average, set on the disks
  double forces_s = 0;          // links_s + hand_over_s
  double dem_s = 0;             // dem_substeps(): the n DE sub-steps
  long long steps = 0;          // LB steps timed (fluid_step calls)
  long long dem_steps = 0;      // DE sub-steps timed
};

class Coupler {
 public:
  Coupler(lb::Fluid& fluid, dem::Engine& engine, const units::UnitConverter& uc, const CouplingOptions& opt);

  // One LB step and its n DE sub-steps: the four phases below, in this order (paper section 2.3).
  void step();

  // The phases of step(), each timed into timers(). A caller that composes them itself (the
  // benchmark) runs exactly what step() runs.
  // 1. The disks on the lattice: solid map, refill of uncovered nodes, boundary links. Call it
  //    once before output at t = 0 as well.
  void map();
  // 2. The fluid step (lb::Fluid::step): the collide-stream sweep with the disk links fused into
  //    it (bounce-back on moving disks, paper eq. 6, and momentum exchange) and the domain boundaries.
  void fluid_step();
  // 3. The link forces of this step to SI units, averaged with the previous step's (paper section
  //    2.2), set on the free disks as external forces.
  void hand_over_forces();
  // 4. The n DE sub-steps with those forces held constant (paper section 2.3).
  void dem_substeps();

  // Exact state for checkpoint/restart (coupler_state_io.cpp): the disk geometry of the last map
  // (from which the solid map and the boundary links are rebuilt as they were), the previous step's
  // forces of the two-step average, the applied and per-step forces, the mass ledger and the timers.
  // The fluid and the engine save their own state; load theirs first, then this one, into a coupler
  // built from the same scene. load_state throws std::runtime_error on a mismatch or a short stream.
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);

  const SolidMap& solid_map() const { return map_; }
  const DiskGeometry& geometry() const { return geom_; }
  const ParticleBoundary& particle_boundary() const { return *pb_; }
  const MassLedger& mass_ledger() const { return ledger_; }
  const CouplerTimers& timers() const { return timers_; }
  const CouplingOptions& options() const { return opt_; }
  double dt_dem() const { return dt_dem_; }
  // DE sub-steps per LB step from the next step on (an adaptive LB step dt_LB = n dt_DE: the DE step
  // stays, the LB step follows n; the converter the coupler reads is already the new step's).
  void set_substeps(long n);
  // Hydrodynamic force [N] and torque [N m] applied to each disk over the last DE sub-steps.
  const std::vector<double>& applied_fx() const { return afx_; }
  const std::vector<double>& applied_fy() const { return afy_; }
  const std::vector<double>& applied_torque() const { return atq_; }
  // The same, of the last LB step alone (before the two-step average).
  const std::vector<double>& step_fx() const { return sfx_; }
  const std::vector<double>& step_fy() const { return sfy_; }
  const std::vector<double>& step_torque() const { return stq_; }

 private:
  void sync_geometry();
  void refill(const std::vector<NodeChange>& changes);

  lb::Fluid& fluid_;
  dem::Engine& engine_;
  const units::UnitConverter& uc_;
  CouplingOptions opt_;
  SolidMap map_;
  DiskGeometry geom_;
  ParticleBoundary* pb_ = nullptr;  // owned by the fluid
  std::vector<NodeChange> changes_;
  std::vector<std::uint8_t> refilling_;  // node flags of refill(): uncovered in the current update
  MassLedger ledger_;
  CouplerTimers timers_;
  double dt_dem_ = 0;
  bool have_previous_ = false;
  std::vector<double> sfx_, sfy_, stq_, pfx_, pfy_, ptq_, afx_, afy_, atq_;
};

}  // namespace lbde::coupling
