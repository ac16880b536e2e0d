#include "coupling/coupler.hpp"

#include "dem/format.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lbde::coupling {
namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

Coupler::Coupler(lb::Fluid& fluid, dem::Engine& engine, const units::UnitConverter& uc, const CouplingOptions& opt)
    : fluid_(fluid), engine_(engine), uc_(uc), opt_(opt), map_(fluid.lattice().nx(), fluid.lattice().ny()) {
  if (!(opt.radius_factor > 0 && opt.radius_factor <= 1))
    throw std::invalid_argument("hydrodynamic radius factor must be in (0, 1]");
  if (opt.substeps < 1) throw std::invalid_argument("DE sub-steps per LB step must be >= 1");
  dt_dem_ = uc.dt() / double(opt.substeps);  // dt_LB = n dt_DE   (paper section 2.3)
  if (engine.size() > 0 && !opt.force_dt) {
    const auto crit = engine.critical_time_step();
    if (dt_dem_ > crit.dt_allowed)
      throw std::invalid_argument("DE step dt_LB / n = " + std::to_string(dt_dem_) + " s exceeds " +
                                  std::to_string(crit.safety) + " x the critical step " + std::to_string(crit.dt_crit) +
                                  " s: raise the sub-steps per LB step to at least " +
                                  std::to_string(long(std::ceil(uc.dt() / crit.dt_allowed))));
  }
  auto pb = std::make_unique<ParticleBoundary>(map_, geom_, opt.bounce_back);
  pb_ = pb.get();
  fluid_.add_boundary(std::move(pb));
  // The sweep keeps each node's density for the links' moving-wall term (paper eq. 6: alpha with
  // the FB node's density), instead of the links summing nine populations per FB node again.
  fluid_.keep_density(true);
  pb_->set_density(fluid_.density());
  pb_->set_wall_density_rho0(opt.wall_density_rho0);
}

void Coupler::sync_geometry() {
  const std::size_t n = engine_.size();
  geom_.resize(n);
  const auto x = engine_.x(), y = engine_.y(), vx = engine_.vx(), vy = engine_.vy(), om = engine_.omega(),
             r = engine_.radius();
  for (std::size_t d = 0; d < n; ++d) {
    // Node (i, j) sits at ((i + 1/2) h, (j + 1/2) h): index coordinate = x / h - 1/2.
    geom_.x[d] = uc_.length_to_lattice(x[d]) - 0.5;
    geom_.y[d] = uc_.length_to_lattice(y[d]) - 0.5;
    geom_.vx[d] = uc_.velocity_to_lattice(vx[d]);
    geom_.vy[d] = uc_.velocity_to_lattice(vy[d]);
    geom_.omega[d] = om[d] * uc_.dt();
    geom_.r[d] = uc_.length_to_lattice(r[d]) * opt_.radius_factor;
    geom_.active[d] = engine_.motion(d) != dem::Motion::inactive;
  }
}

void Coupler::refill(const std::vector<NodeChange>& changes) {
  const int nx = map_.nx(), ny = map_.ny();
  if (refilling_.size() != std::size_t(nx) * ny) refilling_.assign(std::size_t(nx) * ny, 0);
  for (const NodeChange& c : changes) {
    if (c.before < 0 && c.after >= 0) {  // covered: its fluid mass and momentum leave the fluid
      const lb::Moments m = fluid_.node(c.i, c.j);
      ledger_.covered += m.rho;
      ledger_.jx_covered += m.rho * m.ux;
      ledger_.jy_covered += m.rho * m.uy;
      ++ledger_.nodes_covered;
    } else if (c.before >= 0 && c.after < 0) {
      refilling_[std::size_t(c.i) + std::size_t(nx) * c.j] = 1;
    }
  }
  for (const NodeChange& c : changes) {
    if (!(c.before >= 0 && c.after < 0)) continue;
    // Uncovered: f = f^eq(mean density of the fluid neighbours, surface velocity of the disk that
    // left) (paper eq. 3), the state a no-slip surface leaves behind. Neighbours uncovered in this
    // same update have no fluid state yet and do not count; with none left, the reference density 1.
    double rho = 0;
    int count = 0;
    for (int k = 1; k < lb::D2Q9::Q; ++k) {
      const int i = c.i + lb::D2Q9::ex[k], j = c.j + lb::D2Q9::ey[k];
      if (i < 0 || j < 0 || i >= nx || j >= ny || map_.solid(i, j)) continue;
      if (refilling_[std::size_t(i) + std::size_t(nx) * j]) continue;
      rho += fluid_.node(i, j).rho;
      ++count;
    }
    rho = count ? rho / count : 1.0;
    double ux, uy;
    geom_.surface_velocity(std::size_t(c.before), c.i, c.j, ux, uy);
    fluid_.set_equilibrium(c.i, c.j, rho, ux, uy);
    ledger_.uncovered += rho;
    ledger_.jx_uncovered += rho * ux;
    ledger_.jy_uncovered += rho * uy;
    ++ledger_.nodes_uncovered;
  }
  for (const NodeChange& c : changes) refilling_[std::size_t(c.i) + std::size_t(nx) * c.j] = 0;
}

void Coupler::map() {
  const auto t0 = Clock::now();
  sync_geometry();
  const int nx = map_.nx(), ny = map_.ny();
  for (std::size_t d = 0; d < geom_.size(); ++d) {
    if (!geom_.active[d]) continue;
    const double x = geom_.x[d], y = geom_.y[d], r = geom_.r[d];
    const bool cross_x = opt_.periodic_x && (x - r < 0.0 || x + r > nx - 1.0);
    const bool cross_y = opt_.periodic_y && (y - r < 0.0 || y + r > ny - 1.0);
    if (cross_x || cross_y)
      throw std::runtime_error("coupling: disk " + std::to_string(d) + " reaches the periodic side along " +
                               (cross_x ? "x" : "y") + "; disks are mapped inside the lattice only (no periodic images)");
  }
  map_.update(geom_, changes_);
  refill(changes_);
  pb_->rebuild_links(fluid_.lattice(), changes_);
  timers_.map_s += seconds_since(t0);
}

void Coupler::hand_over_forces() {
  const auto t0 = Clock::now();
  const std::size_t n = geom_.size();
  sfx_.assign(n, 0.0);
  sfy_.assign(n, 0.0);
  stq_.assign(n, 0.0);
  // 2D momentum exchange gives a force per unit depth; x thickness gives the DEM's force.
  for (std::size_t d = 0; d < n && d < pb_->fx().size(); ++d) {
    sfx_[d] = uc_.force_per_depth_to_si(pb_->fx()[d]) * opt_.thickness;
    sfy_[d] = uc_.force_per_depth_to_si(pb_->fy()[d]) * opt_.thickness;
    stq_[d] = uc_.torque_per_depth_to_si(pb_->torque()[d]) * opt_.thickness;
  }
  afx_ = sfx_;
  afy_ = sfy_;
  atq_ = stq_;
  // Total force on a disk: the mean of two consecutive LB steps (paper section 2.2).
  if (opt_.average_two_steps && have_previous_ && pfx_.size() == n)
    for (std::size_t d = 0; d < n; ++d) {
      afx_[d] = 0.5 * (sfx_[d] + pfx_[d]);
      afy_[d] = 0.5 * (sfy_[d] + pfy_[d]);
      atq_[d] = 0.5 * (stq_[d] + ptq_[d]);
    }
  pfx_ = sfx_;
  pfy_ = sfy_;
  ptq_ = stq_;
  have_previous_ = true;
  for (std::size_t d = 0; d < n; ++d) {
    if (engine_.motion(d) != dem::Motion::free) continue;
    // A non-finite load means the fluid around the disk diverged before the lattice's own check saw
    // it: the run diverged there (not bad input).
    if (!std::isfinite(afx_[d]) || !std::isfinite(afy_[d]) || !std::isfinite(atq_[d])) {
      const bool fx_bad = !std::isfinite(afx_[d]), fy_bad = !std::isfinite(afy_[d]);
      const std::string what = fx_bad ? "hydrodynamic force x [N]" : fy_bad ? "hydrodynamic force y [N]"
                                                                     : "hydrodynamic torque [N m]";
      const double value = fx_bad ? afx_[d] : fy_bad ? afy_[d] : atq_[d];
      const double x = engine_.x()[d], y = engine_.y()[d];
      const std::string where = "disk " + std::to_string(d) + " at (" + dem::format_g6(x) + ", " + dem::format_g6(y) + ") m";
      throw FluidLoadDiverged(what + " = " + dem::format_g6(value) + ": the fluid around the disk diverged",
                              engine_.step_count(), dem::DivergenceError::Where::particle, std::int64_t(d), -1, what,
                              value, where, x, y);
    }
    engine_.set_external_force(d, afx_[d], afy_[d], atq_[d]);
  }
  const double s = seconds_since(t0);
  timers_.hand_over_s += s;
  timers_.forces_s += s;
}

void Coupler::fluid_step() {
  const auto t0 = Clock::now();
  const double links0 = pb_->apply_seconds();
  fluid_.step();
  const double links = pb_->apply_seconds() - links0;  // the disk links run inside the fluid step
  timers_.collide_stream_s += seconds_since(t0) - links;
  timers_.links_s += links;
  timers_.forces_s += links;
  ++timers_.steps;
}

void Coupler::dem_substeps() {
  const auto t0 = Clock::now();
  // Forces held constant over the n DE sub-steps (paper section 2.3).
  engine_.run(opt_.substeps, dt_dem_, opt_.force_dt);
  timers_.dem_s += seconds_since(t0);
  timers_.dem_steps += opt_.substeps;
}

void Coupler::set_substeps(long n) {
  if (n < 1) throw std::invalid_argument("DE sub-steps per LB step must be >= 1");
  opt_.substeps = n;
}

void Coupler::step() {
  map();
  fluid_step();
  hand_over_forces();
  dem_substeps();
}

}  // namespace lbde::coupling
