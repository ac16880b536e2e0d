#pragma once
// lbde::dem::Engine - the public facade of the 2D discrete element engine.
// Physical SI units throughout. See solver/dem/README.md for every model equation.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "dem/cell_list.hpp"
#include "dem/contact_forces.hpp"
#include "dem/contact_law.hpp"
#include "dem/contact_store.hpp"
#include "dem/critical_step.hpp"
#include "dem/divergence.hpp"
#include "dem/energy.hpp"
#include "dem/integrator.hpp"
#include "dem/mass_convention.hpp"
#include "dem/material.hpp"
#include "dem/particles.hpp"
#include "dem/wall.hpp"
#include "dem/workers_handle.hpp"

namespace lbde::dem {

struct EngineOptions {
  MassConvention mass_convention = MassConvention::disk;
  double thickness = 1.0;     ///< [m] disk thickness for MassConvention::disk
  double verlet_skin = 0.0;   ///< [m] neighbour-list skin; 0 = automatic, 0.1 x largest diameter
  int num_threads = 0;        ///< OpenMP threads; 0 = OpenMP default. Results do not depend on it.
  double dt_safety = 0.8;     ///< dt > dt_safety * dt_crit is refused unless forced
  DivergenceLimits divergence{};
  bool record_bond_breaks = true;  ///< keep a log of bond failures (see bond_breaks())
};

struct DiskSpec {
  double x = 0.0, y = 0.0;  ///< centre [m]
  double radius = 0.0;      ///< [m]
  double density = 0.0;     ///< [kg/m^3]
  double vx = 0.0, vy = 0.0, omega = 0.0, theta = 0.0;
  Motion motion = Motion::free;  ///< free, fixed or imposed (imposed uses vx, vy, omega)
};

/// How bond_touching treats pairs that are within the gap tolerance but not overlapping.
enum class GapBond {
  paper,        ///< Fn = kn delta as the paper: a gap g starts in tension kn g (may fail at once)
  stress_free,  ///< reference delta0 = -g: the bond starts unloaded, Fn = kn (delta - delta0)
};

struct BondOptions {
  GapBond gap_mode = GapBond::paper;
  bool include_walls = false;  ///< also bond disks to the walls they touch
};

struct BondReport {
  std::size_t created = 0;               ///< new bonds
  std::size_t beyond_strength = 0;       ///< of which start beyond Cn (they fail at once: bond_touching evaluates the loads)
  std::size_t skipped_broken = 0;        ///< touching pairs not bonded because their bond broke before
};

struct BondBreakEvent {
  std::int64_t step = 0;
  double time = 0.0;
  std::int32_t i = -1;      ///< disk
  std::int32_t j = -1;      ///< other disk, or -1 for a wall
  std::int32_t wall = -1;   ///< wall index for a disk-wall bond
  bool shear = false;       ///< shear (Coulomb) failure, else tensile
};

/// One interaction for output.
struct ContactInfo {
  std::int32_t i = -1, j = -1;  ///< disks (j = -1 for a wall contact)
  std::int32_t wall = -1;
  double nx = 0.0, ny = 0.0;    ///< unit normal from i towards j (or the wall)
  double px = 0.0, py = 0.0;    ///< contact point (middle of the overlap) [m]
  double overlap = 0.0;         ///< delta [m] (negative for a bond across a gap)
  double fn = 0.0;              ///< normal force, compression positive, dashpot included [N]
  double fs = 0.0;              ///< tangential force on i along t = (-ny, nx) [N]
  bool bonded = false;
  bool bond_broken = false;     ///< the pair had a bond that broke
};

struct EngineStats {
  std::int64_t neighbour_rebuilds = 0;
  std::size_t neighbour_pairs = 0;  ///< disk-disk rows in the neighbour list
  std::size_t wall_pairs = 0;
  double skin = 0.0;
};

/// Sub-cycling of the DE steps within one outer (LB) step: n = ceil(dt_outer / dt_max) steps of
/// dt = dt_outer / n, so that dt <= dt_max always (floor, as the original, could exceed it).
struct SubcyclePlan {
  long steps = 1;
  double dt = 0.0;
};

class Engine {
 public:
  explicit Engine(const MaterialParams& material, const EngineOptions& options = {});

  // ---- disks --------------------------------------------------------------------------
  std::size_t add_disk(const DiskSpec& spec);
  std::size_t add_disk(double x, double y, double radius, double density);
  std::size_t size() const { return p_.size(); }
  void set_position(std::size_t i, double x, double y);
  void set_velocity(std::size_t i, double vx, double vy);
  void set_angular_velocity(std::size_t i, double omega);
  void set_motion(std::size_t i, Motion m);
  /// Makes disk i move at the given velocity and angular velocity (Motion::imposed).
  void set_imposed_velocity(std::size_t i, double vx, double vy, double omega);
  /// External load slot, added every step and held until changed (e.g. hydrodynamic forces
  /// held over the DE sub-steps of one LB step). Applies to free disks only.
  void set_external_force(std::size_t i, double fx, double fy, double torque);
  void clear_external_forces();
  /// Removes disk i (e.g. an eroded grain): it becomes Motion::inactive, loses its contacts and
  /// bonds, keeps its index. Its kinetic and contact energy is booked as `removed`.
  void remove_disk(std::size_t i);

  // ---- walls --------------------------------------------------------------------------
  std::size_t add_wall(const Wall& w);
  std::size_t wall_count() const { return walls_.size(); }
  const Wall& wall(std::size_t w) const { return walls_.at(w); }
  void set_wall_velocity(std::size_t w, double vx, double vy);
  /// Total contact force exerted by the disks on wall w at the last evaluation [N].
  double wall_force_x(std::size_t w) const { return wall_fx_.at(w); }
  double wall_force_y(std::size_t w) const { return wall_fy_.at(w); }

  // ---- scene-wide settings --------------------------------------------------------------
  void set_gravity(double gx, double gy);
  double gravity_x() const { return gx_; }
  double gravity_y() const { return gy_; }
  void set_material(const MaterialParams& m);
  const MaterialParams& material() const { return material_; }
  const EngineOptions& options() const { return opt_; }
  MassConvention mass_convention() const { return opt_.mass_convention; }

  // ---- bonds ----------------------------------------------------------------------------
  /// Bonds every pair (not bonded yet, never broken) whose gap |x_j - x_i| - r_i - r_j is at
  /// most gap_tolerance [m] (0: touching or overlapping). The only way bonds are created.
  BondReport bond_touching(double gap_tolerance, const BondOptions& opt = {});

  // ---- time stepping --------------------------------------------------------------------
  CriticalTimeStep critical_time_step() const;
  /// One step of dt [s]. Throws TimeStepTooLarge if dt > safety * dt_crit and !force, and
  /// DivergenceError if the state becomes non-finite or runs away.
  void step(double dt, bool force = false);
  /// The threads of the later steps (at most n; results do not depend on it). Not during a step.
  void set_num_threads(int n);
  int num_threads() const { return threads_; }
  /// n steps of dt [s] (as n calls of step, same results); with several threads the steps run in
  /// one parallel region, so each pass costs a round trip between the threads, not a fork and join.
  void run(long n, double dt, bool force = false);
  static SubcyclePlan plan_subcycles(double dt_outer, double dt_max);
  double time() const { return time_; }
  std::int64_t step_count() const { return steps_; }

  // ---- output -------------------------------------------------------------------------
  Energies energies() const;
  std::span<const double> x() const { return p_.x; }
  std::span<const double> y() const { return p_.y; }
  std::span<const double> theta() const { return p_.theta; }
  std::span<const double> vx() const { return p_.vx; }
  std::span<const double> vy() const { return p_.vy; }
  std::span<const double> omega() const { return p_.omega; }
  std::span<const double> radius() const { return p_.radius; }
  std::span<const double> mass() const { return p_.mass; }
  std::span<const double> inertia() const { return p_.inertia; }
  /// Load of the last evaluation: total (contacts + external + gravity, after local damping)
  /// for free disks, contact reaction only for driven disks.
  std::span<const double> force_x() const { return p_.fx; }
  std::span<const double> force_y() const { return p_.fy; }
  std::span<const double> torque() const { return p_.torque; }
  std::span<const double> external_force_x() const { return p_.ext_fx; }
  std::span<const double> external_force_y() const { return p_.ext_fy; }
  std::span<const double> external_torque() const { return p_.ext_torque; }
  Motion motion(std::size_t i) const { return static_cast<Motion>(p_.motion.at(i)); }
  /// Active interactions (overlapping or bonded), disk-disk first, then disk-wall. Like
  /// energies(), n_contacts(), n_bonds() and bond_counts(), correct at any time, also before the
  /// first step or after an edit (the contacts of the present state are then evaluated on copies,
  /// as the next step will do; the engine state is not changed).
  std::vector<ContactInfo> contacts() const;
  std::size_t n_contacts() const;
  std::size_t n_bonds() const;
  /// Number of bonds of each disk (0 for a detached grain).
  std::vector<int> bond_counts() const;
  const std::vector<BondBreakEvent>& bond_breaks() const { return break_log_; }
  void clear_bond_breaks() { break_log_.clear(); }
  EngineStats stats() const;

  // ---- exact state I/O (checkpoint / restart) --------------------------------------------
  /// Format version written by save_state (load_state reads this version only).
  static constexpr std::uint32_t kStateVersion = 1;
  /// Writes everything that affects future steps (disks with all their arrays, walls, contacts
  /// and bonds with their shear forces and reference overlaps, the broken-bond registry, the
  /// neighbour-list bookkeeping, the energy budget, step count, time, break log, the material as
  /// last set), binary (native byte order), versioned, with a magic header and a checksum. Not
  /// written: scratch buffers and what is rebuilt from the above. Throws std::runtime_error if
  /// the stream fails.
  void save_state(std::ostream& os) const;
  /// Replaces this engine's state by one written by save_state. The engine must have been
  /// constructed with the same EngineOptions (the thread count may differ; other options are
  /// checked); the material is restored from the state. Then run(m) continues exactly: run(n),
  /// save, load into a fresh engine, run(m) is bitwise identical to run(n + m), for any thread
  /// count. A truncated or corrupted stream, another format version or other options throw
  /// std::runtime_error and leave the engine unchanged.
  void load_state(std::istream& is);

 private:
  template <class Self, class IO>
  static void visit_state(Self& e, IO& io);  // the one field list of the state I/O (state_io.cpp)
  void check_index(std::size_t i) const;
  void state_edited();  // invalidates loads and rebases the energy budget
  void ensure_neighbours(double skin);
  void evaluate_loads(double dt, bool advance);
  void apply_kick_only(double dt, KickResult& kr);
  void log_breaks();
  void rebase_energy();
  // Contacts for output: the live tables, or (state built or edited, not evaluated yet) copies
  // evaluated at fixed time exactly as the next step will, so that the output is right before the
  // first step without touching the engine.
  struct ContactView {
    const PairTable* disk;
    const PairTable* wall;
    const ContactOutputs* out;
  };
  struct ContactPreview {
    PairTable disk, wall;
    ContactOutputs out;
  };
  ContactView contact_view(ContactPreview& tmp) const;
  static std::size_t count_rows(const ContactView& v, std::uint8_t flag);
  double elastic_energy(const ContactView& v, double* normal, double* shear) const;
  double skin() const;
  void check_dt(double dt, bool force);
  void check_pass(const PairPassResult& r, bool walls, const char* phase);
  void advance(double dt, bool force);  // one step, on the calling thread of a session
  struct Named {  // a disk or contact named in a DivergenceError
    std::string text;
    std::int64_t index = -1, other = -1;
    double x = 0.0, y = 0.0;
  };
  Named name_disk(std::size_t i) const;
  Named name_contact(bool walls, std::size_t row) const;
  [[noreturn]] void diverged(const std::string& what, DivergenceError::Where where, const Named& obj,
                             const std::string& quantity, double value, const std::string& hint);

  MaterialParams material_;
  LawConstants law_;
  EngineOptions opt_;
  int threads_ = 1;
  detail::WorkersHandle workers_;  // the threads of the passes (dem/parallel.hpp)
  Particles p_;
  std::vector<Wall> walls_;
  std::vector<double> wall_fx_, wall_fy_, wall_ref_;  // wall_ref_: normal offset at last rebuild
  double gx_ = 0.0, gy_ = 0.0;

  PairTable disk_pairs_, wall_pairs_, merge_tmp_;
  ContactOutputs out_;
  Incidence incidence_;
  CellList cells_;
  BrokenRegistry broken_disk_, broken_wall_;
  std::vector<std::uint64_t> candidates_;
  std::vector<PairPassResult> pair_scratch_;
  std::vector<DriftResult> drift_scratch_;
  std::vector<KickResult> kick_scratch_;
  KickOnlyBlocks kick_disk_, kick_wall_;  // kick-only dashpot forces of the last advancing evaluation
  std::vector<BondBreakEvent> break_log_;

  bool neighbours_dirty_ = true;
  bool loads_stale_ = true;
  bool energy_stale_ = true;
  bool diverged_ = false;
  double disp_bound_ = 0.0;  // bound of any disk's displacement since the last rebuild
  double list_skin_ = 0.0;  // skin the current list was built with
  mutable bool dt_cache_valid_ = false;
  mutable CriticalTimeStep dt_cache_;

  double time_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t rebuilds_ = 0;
  std::int64_t broken_tensile_ = 0, broken_shear_ = 0;
  Energies acc_;  // cumulative terms and reference
  double kinetic_now_ = 0.0;
  double current_dt_ = 0.0;
  double r_max_ = 0.0;
  double mr2_free_ = 0.0;  // sum of m r^2 over free disks (energy-check floor)
};

}  // namespace lbde::dem
