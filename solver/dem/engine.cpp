#include "dem/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dem/engine_detail.hpp"
#include "dem/parallel.hpp"

namespace lbde::dem {

namespace cf = contact_flags;

namespace {

void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("dem: ") + what + " must be finite");
}

}  // namespace

using engine_detail::centre_distance;
using engine_detail::fmt;

Engine::Engine(const MaterialParams& material, const EngineOptions& options)
    : material_(material), opt_(options) {
  validate(material_);
  law_ = LawConstants::from(material_);
  if (!(opt_.thickness > 0.0) || !std::isfinite(opt_.thickness))
    throw std::invalid_argument("EngineOptions: thickness must be finite and > 0 [m], got " + fmt(opt_.thickness));
  if (!(opt_.verlet_skin >= 0.0) || !std::isfinite(opt_.verlet_skin))
    throw std::invalid_argument("EngineOptions: verlet_skin must be finite and >= 0 [m] (0 = automatic), got " +
                                fmt(opt_.verlet_skin));
  if (!(opt_.dt_safety > 0.0 && opt_.dt_safety <= 1.0))
    throw std::invalid_argument("EngineOptions: dt_safety must be in (0, 1], got " + fmt(opt_.dt_safety));
  const auto& d = opt_.divergence;
  if (!(d.max_step_displacement_ratio > 0.0) || !(d.max_overlap_ratio > 0.0) || !(d.max_energy_growth > 1.0))
    throw std::invalid_argument("EngineOptions: divergence limits must be > 0 (max_energy_growth > 1), got "
                                "max_step_displacement_ratio = " + fmt(d.max_step_displacement_ratio) +
                                ", max_overlap_ratio = " + fmt(d.max_overlap_ratio) +
                                ", max_energy_growth = " + fmt(d.max_energy_growth));
  threads_ = detail::effective_threads(opt_.num_threads);
  workers_ = detail::WorkersHandle(threads_);
}

void Engine::check_index(std::size_t i) const {
  if (i >= p_.size()) throw std::out_of_range("dem: disk index " + std::to_string(i) + " out of range (size " +
                                              std::to_string(p_.size()) + ")");
}

void Engine::state_edited() {
  loads_stale_ = true;
  energy_stale_ = true;
}

// ---- disks ------------------------------------------------------------------------------

std::size_t Engine::add_disk(const DiskSpec& s) {
  for (double v : {s.x, s.y, s.vx, s.vy, s.omega, s.theta}) require_finite(v, "disk position/velocity");
  if (s.motion == Motion::inactive) throw std::invalid_argument("dem: add_disk with Motion::inactive");
  if (p_.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("dem: too many disks");
  const MassProperties mp = mass_properties(opt_.mass_convention, s.radius, s.density, opt_.thickness);
  const std::size_t i = p_.add(s.x, s.y, s.radius, mp, Motion::free);
  p_.theta[i] = s.theta;
  if (s.motion == Motion::imposed) {
    p_.imp_vx[i] = s.vx;
    p_.imp_vy[i] = s.vy;
    p_.imp_omega[i] = s.omega;
  } else if (s.motion == Motion::free) {
    p_.vx[i] = s.vx;
    p_.vy[i] = s.vy;
    p_.omega[i] = s.omega;
  }
  p_.set_motion(i, s.motion);
  r_max_ = std::max(r_max_, s.radius);
  neighbours_dirty_ = true;
  dt_cache_valid_ = false;
  state_edited();
  return i;
}

std::size_t Engine::add_disk(double x, double y, double radius, double density) {
  DiskSpec s;
  s.x = x;
  s.y = y;
  s.radius = radius;
  s.density = density;
  return add_disk(s);
}

void Engine::set_position(std::size_t i, double x, double y) {
  check_index(i);
  require_finite(x, "position");
  require_finite(y, "position");
  p_.x[i] = x;
  p_.y[i] = y;
  neighbours_dirty_ = true;
  state_edited();
}

void Engine::set_velocity(std::size_t i, double vx, double vy) {
  check_index(i);
  require_finite(vx, "velocity");
  require_finite(vy, "velocity");
  const auto m = motion(i);
  if (m == Motion::imposed) {
    p_.imp_vx[i] = vx;
    p_.imp_vy[i] = vy;
  } else if (m != Motion::free) {
    throw std::invalid_argument("dem: disk " + std::to_string(i) + " is fixed or removed; use set_motion first");
  }
  p_.vx[i] = vx;
  p_.vy[i] = vy;
  p_.pred_vx[i] = vx;
  p_.pred_vy[i] = vy;
  state_edited();
}

void Engine::set_angular_velocity(std::size_t i, double omega) {
  check_index(i);
  require_finite(omega, "angular velocity");
  const auto m = motion(i);
  if (m == Motion::imposed) p_.imp_omega[i] = omega;
  else if (m != Motion::free)
    throw std::invalid_argument("dem: disk " + std::to_string(i) + " is fixed or removed; use set_motion first");
  p_.omega[i] = omega;
  state_edited();
}

void Engine::set_motion(std::size_t i, Motion m) {
  check_index(i);
  if (motion(i) == Motion::inactive) throw std::logic_error("dem: disk " + std::to_string(i) + " was removed");
  if (m == Motion::inactive) {
    remove_disk(i);
    return;
  }
  if (m == Motion::imposed && motion(i) != Motion::imposed) {
    p_.imp_vx[i] = p_.vx[i];
    p_.imp_vy[i] = p_.vy[i];
    p_.imp_omega[i] = p_.omega[i];
  }
  p_.set_motion(i, m);
  dt_cache_valid_ = false;
  state_edited();
}

void Engine::set_imposed_velocity(std::size_t i, double vx, double vy, double omega) {
  check_index(i);
  for (double v : {vx, vy, omega}) require_finite(v, "imposed velocity");
  if (motion(i) == Motion::inactive) throw std::logic_error("dem: disk " + std::to_string(i) + " was removed");
  p_.imp_vx[i] = vx;
  p_.imp_vy[i] = vy;
  p_.imp_omega[i] = omega;
  p_.set_motion(i, Motion::imposed);
  dt_cache_valid_ = false;
  state_edited();
}

void Engine::set_external_force(std::size_t i, double fx, double fy, double torque) {
  check_index(i);
  for (double v : {fx, fy, torque}) require_finite(v, "external force");
  if (p_.is_free(i) && !loads_stale_) {
    // keep the stored load F(n) consistent: the new load acts from now on (first half kick too)
    p_.fx[i] += fx - p_.ext_fx[i];
    p_.fy[i] += fy - p_.ext_fy[i];
    p_.torque[i] += torque - p_.ext_torque[i];
  }
  p_.ext_fx[i] = fx;
  p_.ext_fy[i] = fy;
  p_.ext_torque[i] = torque;
}

void Engine::clear_external_forces() {
  for (std::size_t i = 0; i < p_.size(); ++i) set_external_force(i, 0.0, 0.0, 0.0);
}

void Engine::remove_disk(std::size_t i) {
  check_index(i);
  if (motion(i) == Motion::inactive) return;
  if (energy_stale_) rebase_energy();
  double removed = 0.0;
  if (p_.is_free(i))
    removed += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) + 0.5 * p_.inertia[i] * p_.omega[i] * p_.omega[i];
  const auto ii = static_cast<std::int32_t>(i);
  auto drop_rows = [&](PairTable& t, bool walls) {
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t.a[k] != ii && (walls || t.b[k] != ii)) continue;
      if (t.flags[k] & cf::active) {
        const std::size_t a = static_cast<std::size_t>(t.a[k]);
        const double ra = p_.radius[a];
        double delta, d;
        if (walls) {
          const Wall& w = walls_[static_cast<std::size_t>(t.b[k])];
          delta = ra - w.signed_distance(p_.x[a], p_.y[a]);
          d = 2.0 * ra;
        } else {
          const std::size_t b = static_cast<std::size_t>(t.b[k]);
          delta = ra + p_.radius[b] - centre_distance(p_.x[b] - p_.x[a], p_.y[b] - p_.y[a]);
          d = ra + p_.radius[b];
        }
        const double kn = law_.kn_over_d * d, ks = law_.ks_over_kn * kn;
        removed += 0.5 * kn * (delta - t.delta0[k]) * (delta - t.delta0[k]) + (ks > 0.0 ? t.fs[k] * t.fs[k] / (2.0 * ks) : 0.0);
      }
      t.flags[k] = 0;
      t.fs[k] = 0.0;
      t.delta0[k] = 0.0;
    }
  };
  drop_rows(disk_pairs_, false);
  drop_rows(wall_pairs_, true);
  acc_.removed += removed;
  p_.set_motion(i, Motion::inactive);
  neighbours_dirty_ = true;
  loads_stale_ = true;
  dt_cache_valid_ = false;
}

// ---- walls ------------------------------------------------------------------------------

std::size_t Engine::add_wall(const Wall& w) {
  walls_.push_back(normalised(w));
  wall_fx_.push_back(0.0);
  wall_fy_.push_back(0.0);
  wall_ref_.push_back(0.0);
  neighbours_dirty_ = true;
  dt_cache_valid_ = false;
  state_edited();
  return walls_.size() - 1;
}

void Engine::set_wall_velocity(std::size_t w, double vx, double vy) {
  require_finite(vx, "wall velocity");
  require_finite(vy, "wall velocity");
  walls_.at(w).vx = vx;
  walls_.at(w).vy = vy;
}

// ---- scene-wide ---------------------------------------------------------------------------

void Engine::set_gravity(double gx, double gy) {
  require_finite(gx, "gravity");
  require_finite(gy, "gravity");
  gx_ = gx;
  gy_ = gy;
  loads_stale_ = true;
}

void Engine::set_material(const MaterialParams& m) {
  validate(m);
  material_ = m;
  law_ = LawConstants::from(m);
  dt_cache_valid_ = false;
  state_edited();
}

// ---- neighbour list -----------------------------------------------------------------------

double Engine::skin() const { return opt_.verlet_skin > 0.0 ? opt_.verlet_skin : 0.2 * r_max_; }

void Engine::ensure_neighbours(double skin_build) {
  cells_.disk_candidates(p_, skin_build, workers_.get(), candidates_);
  merge_pairs(disk_pairs_, candidates_, p_.motion, true, merge_tmp_, broken_disk_);
  std::swap(disk_pairs_, merge_tmp_);
  cells_.wall_candidates(p_, walls_, skin_build, workers_.get(), candidates_);
  merge_pairs(wall_pairs_, candidates_, p_.motion, false, merge_tmp_, broken_wall_);
  std::swap(wall_pairs_, merge_tmp_);
  incidence_.build(p_.size(), disk_pairs_, wall_pairs_);
  out_.resize(disk_pairs_.size() + wall_pairs_.size());
  disp_bound_ = 0.0;
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_ref_[w] = walls_[w].px * walls_[w].nx + walls_[w].py * walls_[w].ny;
  list_skin_ = skin_build;
  neighbours_dirty_ = false;
  ++rebuilds_;
}

// ---- bonds ----------------------------------------------------------------------------------

BondReport Engine::bond_touching(double gap_tolerance, const BondOptions& bo) {
  if (!(gap_tolerance >= 0.0) || !std::isfinite(gap_tolerance))
    throw std::invalid_argument("dem: bond_touching gap_tolerance must be finite and >= 0 [m], got " + fmt(gap_tolerance));
  if (diverged_) throw std::logic_error("dem: engine diverged; no further operations");
  ensure_neighbours(std::max(skin(), 2.0 * gap_tolerance));  // every pair with gap <= tolerance is a row
  BondReport rep;
  auto bond_row = [&](PairTable& t, std::size_t k, double delta, double d, BrokenRegistry& reg) {
    std::uint8_t& fl = t.flags[k];
    if (fl & cf::bonded) return;
    if (!(-delta <= gap_tolerance)) return;  // gap = -delta
    if ((fl & cf::broken) || reg.contains(PairTable::key(t.a[k], t.b[k]))) {  // a broken pair never re-bonds
      ++rep.skipped_broken;
      return;
    }
    if (!(fl & cf::active)) t.fs[k] = 0.0;
    t.delta0[k] = (bo.gap_mode == GapBond::stress_free && delta < 0.0) ? delta : 0.0;
    fl = static_cast<std::uint8_t>(fl | cf::bonded | cf::active);
    if (law_.kn_over_d * d * (delta - t.delta0[k]) < law_.cn_over_d * d) ++rep.beyond_strength;
    ++rep.created;
  };
  for (std::size_t k = 0; k < disk_pairs_.size(); ++k) {
    const auto a = static_cast<std::size_t>(disk_pairs_.a[k]), b = static_cast<std::size_t>(disk_pairs_.b[k]);
    const double R = p_.radius[a] + p_.radius[b];
    bond_row(disk_pairs_, k, R - centre_distance(p_.x[b] - p_.x[a], p_.y[b] - p_.y[a]), R, broken_disk_);
  }
  if (bo.include_walls)
    for (std::size_t k = 0; k < wall_pairs_.size(); ++k) {
      const auto a = static_cast<std::size_t>(wall_pairs_.a[k]);
      const Wall& w = walls_[static_cast<std::size_t>(wall_pairs_.b[k])];
      bond_row(wall_pairs_, k, p_.radius[a] - w.signed_distance(p_.x[a], p_.y[a]), 2.0 * p_.radius[a], broken_wall_);
    }
  if (rep.created > 0) state_edited();
  evaluate_loads(current_dt_, false);  // contact output and loads of the bonded state (fails beyond-strength bonds)
  return rep;
}

// ---- time stepping ---------------------------------------------------------------------------

CriticalTimeStep Engine::critical_time_step() const {
  return dem::critical_time_step(p_, law_, material_.local_damping, walls_.size(), disk_pairs_, wall_pairs_,
                                 opt_.dt_safety);
}

SubcyclePlan Engine::plan_subcycles(double dt_outer, double dt_max) {
  if (!(dt_outer > 0.0) || !(dt_max > 0.0) || !std::isfinite(dt_outer))
    throw std::invalid_argument("dem: plan_subcycles needs finite dt_outer > 0 and dt_max > 0 [s], got dt_outer = " +
                                fmt(dt_outer) + ", dt_max = " + fmt(dt_max));
  long n = std::max(1L, static_cast<long>(std::ceil(dt_outer / dt_max)));  // n = ceil(dt_LB / dt_DE,max) (paper 2.3: dt = n dt_DE)
  while (dt_outer / static_cast<double>(n) > dt_max) ++n;
  return {n, dt_outer / static_cast<double>(n)};
}

void Engine::check_dt(double dt, bool force) {
  if (!dt_cache_valid_) {
    dt_cache_ = critical_time_step();
    dt_cache_valid_ = true;
    mr2_free_ = 0.0;
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.is_free(i)) mr2_free_ += p_.mass[i] * p_.radius[i] * p_.radius[i];
  }
  if (force || dt <= dt_cache_.dt_allowed) return;
  std::ostringstream m;
  m << "dem: time step dt = " << fmt(dt) << " s exceeds safety x dt_crit = " << fmt(opt_.dt_safety) << " x "
    << fmt(dt_cache_.dt_crit) << " = " << fmt(dt_cache_.dt_allowed) << " s";
  if (dt_cache_.limiting_disk >= 0) {
    const auto i = static_cast<std::size_t>(dt_cache_.limiting_disk);
    m << " (limited by disk " << i << ": r = " << fmt(p_.radius[i]) << " m, m = " << fmt(p_.mass[i])
      << " kg, up to " << dt_cache_.max_neighbours << " neighbours";
    if (dt_cache_.damping_factor < 1.0) m << ", dashpot factor " << fmt(dt_cache_.damping_factor);
    m << ")";
  }
  m << ". Reduce dt to at most " << fmt(dt_cache_.dt_allowed)
    << " s (or sub-cycle: Engine::plan_subcycles), or lower kn_over_d / raise the density; pass force = true "
       "to run anyway (divergence detection stays on).";
  throw TimeStepTooLarge(m.str(), dt, dt_cache_.dt_crit, dt_cache_.dt_allowed);
}

void Engine::evaluate_loads(double dt, bool advance) {
  const bool dashpot = law_.two_zeta > 0.0;
  if (!advance && dashpot) {
    p_.pred_vx = p_.vx;
    p_.pred_vy = p_.vy;
  }
  PairPassSettings ps;
  ps.dt = dt;
  ps.advance = advance;
  ps.dashpot = dashpot;
  ps.overlap_limit = opt_.divergence.max_overlap_ratio;
  ps.workers = workers_.get();
  const PairPassResult rd = disk_pair_forces(p_, disk_pairs_, law_, ps, out_, pair_scratch_, kick_disk_);
  const PairPassResult rw =
      wall_pair_forces(p_, walls_, wall_pairs_, law_, ps, out_, disk_pairs_.size(), pair_scratch_, kick_wall_);
  for (const auto* r : {&rd, &rw}) {
    acc_.dissipated_viscous += r->tally.viscous;
    acc_.dissipated_friction += r->tally.friction;
    acc_.released_bond_breakage += r->tally.breakage;
    broken_tensile_ += r->tally.tensile_breaks;
    broken_shear_ += r->tally.shear_breaks;
  }
  if (rd.any_break || rw.any_break) log_breaks();
  KickSettings ks;
  ks.dt = dt;
  ks.gx = gx_;
  ks.gy = gy_;
  ks.alpha = material_.local_damping;
  ks.kick = advance;
  ks.disp_limit = opt_.divergence.max_step_displacement_ratio;
  ks.workers = workers_.get();
  KickResult kr = gather_and_kick(p_, incidence_, out_, ks, kick_scratch_);
  if (advance && rd.kick_only + rw.kick_only > 0) apply_kick_only(dt, kr);
  std::fill(wall_fx_.begin(), wall_fx_.end(), 0.0);
  std::fill(wall_fy_.begin(), wall_fy_.end(), 0.0);
  const std::size_t nd = disk_pairs_.size();
  for (std::size_t k = 0; k < wall_pairs_.size(); ++k) {  // reaction on the walls, serial: deterministic
    wall_fx_[static_cast<std::size_t>(wall_pairs_.b[k])] -= out_.on_a(nd + k).fx;
    wall_fy_[static_cast<std::size_t>(wall_pairs_.b[k])] -= out_.on_a(nd + k).fy;
  }
  loads_stale_ = false;
  const char* phase = advance ? "after the step" : "evaluating the initial state";
  check_pass(rd, false, phase);
  check_pass(rw, true, phase);
  if (advance) {
    acc_.dissipated_local_damping += kr.dissipated_local;
    acc_.work_boundaries += kr.work_boundary;
    acc_.work_gravity += kr.work_gravity;
    acc_.work_external += kr.work_external;
    kinetic_now_ = kr.kinetic_translational + kr.kinetic_rotational;
    if (kr.bad_particle >= 0) {
      static const char* q[] = {"position", "speed |v| [m/s]", "angular velocity [rad/s]", "load"};
      const auto i = static_cast<std::size_t>(kr.bad_particle);
      const Named d = name_disk(i);
      diverged(d.text + " (r = " + fmt(p_.radius[i]) + " m) " +
                   "moves more than the allowed fraction of its radius (or radian) per step, or is not finite "
                   "(the disk exceeding the limit most)",
               DivergenceError::Where::particle, d, q[kr.bad_quantity], kr.bad_value,
               "Growing velocities in an explicit scheme mean instability: dt too large for the stiffness, or "
               "loads far too large (limit: DivergenceLimits::max_step_displacement_ratio).");
    }
  }
}

void Engine::apply_kick_only(double dt, KickResult& kr) {
  // Kick-only dashpot forces of the steps in which contacts started or ended (contact_law.hpp,
  // dashpot_transition_factor): part of this step's second half kick, not of the stored load.
  // Serial, in block and row order: the result does not depend on the thread count.
  const double h = 0.5 * dt;
  auto kick = [&](std::size_t i, double fx, double fy) {
    const auto m = motion(i);
    if (m == Motion::free) {
      const double vx0 = p_.vx[i], vy0 = p_.vy[i];
      p_.vx[i] = vx0 + fx * p_.inv_mass[i] * h;  // second half kick: v(n+1) += F/m dt/2 (velocity Verlet)
      p_.vy[i] = vy0 + fy * p_.inv_mass[i] * h;
      kr.kinetic_translational += 0.5 * p_.mass[i] * ((p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) - (vx0 * vx0 + vy0 * vy0));  // m v^2/2
    } else if (m == Motion::imposed) {
      kr.work_boundary -= (fx * p_.vx[i] + fy * p_.vy[i]) * h;  // the driver does the opposite of the contact's work
    }
  };
  for (const auto& list : kick_disk_)
    for (const KickOnly& e : list) {
      const auto k = static_cast<std::size_t>(e.row);
      kick(static_cast<std::size_t>(disk_pairs_.a[k]), e.fx, e.fy);
      kick(static_cast<std::size_t>(disk_pairs_.b[k]), -e.fx, -e.fy);  // Newton's third law, exact negation
    }
  for (const auto& list : kick_wall_)
    for (const KickOnly& e : list) {
      const auto k = static_cast<std::size_t>(e.row);
      kick(static_cast<std::size_t>(wall_pairs_.a[k]), e.fx, e.fy);
      const Wall& w = walls_[static_cast<std::size_t>(wall_pairs_.b[k])];
      kr.work_boundary += (e.fx * w.vx + e.fy * w.vy) * h;  // the wall gets -(fx, fy); it does the opposite work
    }
}

void Engine::log_breaks() {
  auto scan = [&](PairTable& t, bool walls) {
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!(t.flags[k] & cf::broke_now)) continue;
      if (opt_.record_bond_breaks) {
        BondBreakEvent e;
        e.step = steps_;
        e.time = time_;
        e.i = t.a[k];
        e.j = walls ? -1 : t.b[k];
        e.wall = walls ? t.b[k] : -1;
        e.shear = (t.flags[k] & cf::broke_shear) != 0;
        break_log_.push_back(e);
      }
      t.flags[k] = static_cast<std::uint8_t>(t.flags[k] & ~cf::broke_now);
    }
  };
  scan(disk_pairs_, false);
  scan(wall_pairs_, true);
}

void Engine::rebase_energy() {
  double kin = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.is_free(i))
      kin += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) + 0.5 * p_.inertia[i] * p_.omega[i] * p_.omega[i];
  kinetic_now_ = kin;
  // reference such that the residual is zero now
  acc_.reference = kin + elastic_energy({&disk_pairs_, &wall_pairs_, &out_}, nullptr, nullptr) + acc_.dissipated() +
                   acc_.removed - acc_.work();
  energy_stale_ = false;
}

namespace {
// f() in one session of the engine's workers (parallel.hpp), so that its passes are shared
// without a fork and join each; a moved-from engine has no workers and runs f() directly.
template <class F>
void in_session(detail::Workers* w, std::size_t disks, F&& f) {
  if (w)
    w->session(disks, f);
  else
    f();
}
}  // namespace

void Engine::step(double dt, bool force) {
  in_session(workers_.get(), p_.size(), [&] { advance(dt, force); });
}

void Engine::advance(double dt, bool force) {
  if (diverged_) throw std::logic_error("dem: the engine diverged at step " + std::to_string(steps_) +
                                        "; it keeps that state for inspection and cannot step further");
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    const double allowed = critical_time_step().dt_allowed;
    throw std::invalid_argument("dem: dt must be finite and > 0 [s], got " + fmt(dt) + "; the allowed step is 0 < dt <= " +
                                fmt(allowed) + " s (safety x dt_crit)");
  }
  check_dt(dt, force);
  current_dt_ = dt;
  if (neighbours_dirty_) ensure_neighbours(skin());
  if (loads_stale_) evaluate_loads(dt, false);  // loads F(n) of the present state
  if (energy_stale_) rebase_energy();

  DriftSettings ds;
  ds.dt = dt;
  ds.gx = gx_;
  ds.gy = gy_;
  ds.predict = law_.two_zeta > 0.0;
  ds.local_damping = material_.local_damping > 0.0;
  ds.workers = workers_.get();
  const DriftResult dr = drift(p_, ds, drift_scratch_);
  acc_.dissipated_local_damping += dr.dissipated_local;
  acc_.work_boundaries += dr.work_boundary;
  double wall_shift = 0.0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    Wall& W = walls_[w];
    acc_.work_boundaries -= (wall_fx_[w] * W.vx + wall_fy_[w] * W.vy) * 0.5 * dt;  // trapezoid, first half
    W.px += W.vx * dt;
    W.py += W.vy * dt;
    wall_shift = std::max(wall_shift, std::abs(W.px * W.nx + W.py * W.ny - wall_ref_[w]));
  }
  time_ += dt;
  ++steps_;
  // Verlet-list validity: no pair can have approached by more than the skin since the build;
  // the displacement of any disk since then is at most the sum over steps of max |v| dt
  disp_bound_ += std::sqrt(dr.max_speed2) * dt;
  const double disp = disp_bound_;
  if (2.0 * disp > list_skin_ || disp + wall_shift > list_skin_ || !std::isfinite(disp)) ensure_neighbours(skin());
  evaluate_loads(dt, true);
  for (std::size_t w = 0; w < walls_.size(); ++w)
    acc_.work_boundaries -= (wall_fx_[w] * walls_[w].vx + wall_fy_[w] * walls_[w].vy) * 0.5 * dt;  // second half
  // energy runaway: kinetic energy cannot exceed what was put in
  const double avail = acc_.reference + acc_.work() - acc_.removed;
  // floor: kinetic energy of every disk moving 1e-6 of its radius per step (rounding-level
  // energies must not trigger the check)
  const double floor = 1e-12 * mr2_free_ / (dt * dt);
  if (kinetic_now_ > opt_.divergence.max_energy_growth * std::max(avail, 0.0) + floor) {
    // name the disk with the largest kinetic energy (serial scan, only on failure)
    std::size_t worst = 0;
    double worst_ke = -1.0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (!p_.is_free(i)) continue;
      const double ke = 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) +
                        0.5 * p_.inertia[i] * p_.omega[i] * p_.omega[i];  // m v^2/2 + I w^2/2
      if (ke > worst_ke || (std::isnan(ke) && !std::isnan(worst_ke))) {
        worst = i;
        worst_ke = ke;
      }
    }
    Named d;
    if (worst_ke >= 0.0 || std::isnan(worst_ke)) d = name_disk(worst);
    const std::string share = d.index >= 0 ? "; the largest share is that of " + d.text + ": " + fmt(worst_ke) + " J (" +
                                                 fmt(100.0 * worst_ke / kinetic_now_) + " % of the total)"
                                           : "";
    diverged("kinetic energy exceeds " + fmt(opt_.divergence.max_energy_growth) + " x the energy put in (" + fmt(avail) +
                 " J)" + share,
             DivergenceError::Where::system, d, "kinetic energy [J]", kinetic_now_,
             "Energy created by the integrator: the scheme is unstable (limit: DivergenceLimits::max_energy_growth).");
  }
}

void Engine::run(long n, double dt, bool force) {
  in_session(workers_.get(), p_.size(), [&] {  // one session for all n steps
    for (long s = 0; s < n; ++s) advance(dt, force);
  });
}

EngineStats Engine::stats() const {
  EngineStats s;
  s.neighbour_rebuilds = rebuilds_;
  s.neighbour_pairs = disk_pairs_.size();
  s.wall_pairs = wall_pairs_.size();
  s.skin = skin();
  return s;
}

void Engine::set_num_threads(int n) {
  threads_ = detail::effective_threads(n);
  workers_ = detail::WorkersHandle(threads_);
}

}  // namespace lbde::dem
