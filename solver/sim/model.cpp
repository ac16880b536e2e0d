#include "sim/model.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dem/divergence.hpp"
#include "scene/dem_scene.hpp"
#include "scene/scene_error.hpp"
#include "sim/fluid_setup.hpp"

namespace lbde::sim {
namespace {
std::string fmt6(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

Model::~Model() = default;

Model::Model(const scene::Scene& sc, int threads) : scene_(sc) {
  if (sc.has_fluid) {
    uc_ = std::make_unique<units::UnitConverter>(make_converter(sc));
    fluid_ = make_fluid(sc, *uc_);
    dt_ = uc_->dt();
    if (sc.container.present) {
      coupling::ContainerGeometry g;
      // Node (i, j) sits at ((i + 1/2) h, (j + 1/2) h): index coordinate = x / h - 1/2.
      g.x = uc_->length_to_lattice(sc.container.centre[0]) - 0.5;
      g.y = uc_->length_to_lattice(sc.container.centre[1]) - 0.5;
      g.r = uc_->length_to_lattice(sc.container.radius);
      g.omega = sc.container.omega * uc_->dt();  // rad per LB step
      const auto scheme = sc.container.bounce_back == scene::BounceBack::bouzidi ? coupling::BounceBack::bouzidi
                                                                               : coupling::BounceBack::simple;
      try {
        container_ = &static_cast<coupling::ContainerBoundary&>(
            fluid_->add_boundary(std::make_unique<coupling::ContainerBoundary>(fluid_->lattice(), g, scheme)));
      } catch (const std::invalid_argument& e) {
        throw scene::SceneError(sc.file, "container.radius", e.what());
      }
    }
  }
  if (sc.dem.present) build_engine(threads);
  if (fluid_ && engine_) {
    coupling::CouplingOptions opt;
    opt.radius_factor = sc.coupling.radius_factor;
    opt.thickness = sc.coupling.thickness;
    opt.average_two_steps = sc.coupling.average_two_steps;
    opt.bounce_back = sc.coupling.bounce_back == scene::BounceBack::bouzidi ? coupling::BounceBack::bouzidi : coupling::BounceBack::simple;
    opt.force_dt = sc.dem.force_dt;
    opt.wall_density_rho0 = sc.coupling.wall_density_rho0;
    const auto crit = engine_->critical_time_step();
    long n = long(sc.coupling.substeps);
    // Fewest sub-steps with dt_LB / n <= safety x critical step (paper 2.3: dt = n dt_DE).
    if (n == 0) n = std::isfinite(crit.dt_allowed) ? std::max(1L, long(std::ceil(dt_ / crit.dt_allowed))) : 1L;
    opt.substeps = n;
    try {
      coupler_ = std::make_unique<coupling::Coupler>(*fluid_, *engine_, *uc_, opt);
    } catch (const std::invalid_argument& e) {
      throw scene::SceneError(sc.file, "coupling.substeps", e.what());
    }
    coupler_->map();
    dt_dem_ = coupler_->dt_dem();
    dem_info_["substeps"] = n;
    dem_info_["dt"] = dt_dem_;
  } else if (engine_) {
    dt_ = dt_dem_;
  }
  update_solid_mask();
  if (fluid_ && sc.run.adaptive()) build_step_control();
}

// The adaptive LB step: dt_unit = dt_DE (coupled: the scene's step is n_max = coupling.substeps DE
// steps, paper 2.3) or the scene's step / run.dt_divisions (fluid only).
void Model::build_step_control() {
  const long long n_max = coupler_ ? coupler_->options().substeps : scene_.run.dt_divisions;
  unit_dt_ = coupler_ ? coupler_->dt_dem() : dt_ / double(n_max);
  for (std::size_t k = 0; k < scene_.run.step_changes.size(); ++k)
    if (scene_.run.step_changes[k].n > n_max)
      throw scene::SceneError(scene_.file, "run.step_changes." + std::to_string(k) + ".n",
                              "the LB step can be at most the scene's own, " + std::to_string(n_max) + " units (" +
                                  (coupler_ ? "coupling.substeps DE steps" : "run.dt_divisions") + "), got " +
                                  std::to_string(scene_.run.step_changes[k].n));
  uc_built_ = std::make_unique<units::UnitConverter>(*uc_);
  control_ = std::make_unique<StepControl>(scene_.run, n_max, unit_dt_);
  adapt_step();  // the schedule's change at t = 0, or a first look at the initial state
}

const std::int32_t* Model::fluid_skip() const { return solid_mask(); }

const std::int32_t* Model::solid_mask() const {
  if (coupler_ && container_) return solid_.data();
  if (coupler_) return coupler_->solid_map().owners().data();
  if (container_) return container_->mask().data();
  return nullptr;
}

void Model::update_solid_mask() {
  if (!(coupler_ && container_)) return;
  const auto& disks = coupler_->solid_map().owners();
  const auto& outside = container_->mask();
  solid_.resize(disks.size());
  for (std::size_t c = 0; c < disks.size(); ++c) solid_[c] = disks[c] >= 0 ? disks[c] : outside[c];
}

bool Model::reached_time(double t) const {
  if (!control_) return steps_ >= std::llround(t / dt_);
  return ticks_ >= std::llround(t / unit_dt_);
}

void Model::set_step_parameters(long long n) {
  const double scale = double(n) / double(control_->n_max());
  *uc_ = uc_built_->rescaled(scale);
  dt_ = uc_->dt();
  fluid_->set_time_scale(scale, fluid_->sweep().with_lambda(uc_->lambda()));
  if (coupler_) coupler_->set_substeps(long(n));
}

void Model::set_lb_step(long long n) {
  if (!control_) throw std::logic_error("Model::set_lb_step: the scene has a fixed LB step");
  if (n < 1 || n > control_->n_max()) throw std::invalid_argument("Model::set_lb_step: n out of [1, n_max]");
  if (n == control_->n()) return;
  const double s = double(n) / double(control_->n());  // dt' / dt
  const double scale = double(n) / double(control_->n_max());
  // Density deviations scale about 1 where a pressure side fixes the level (its p = 0 is rho = 1),
  // about the mean density elsewhere (a closed or periodic box keeps its mass exactly).
  bool pressure_side = false;
  for (const auto& b : scene_.sides) pressure_side = pressure_side || b.type == scene::SideType::pressure;
  const double rho_ref = pressure_side ? 1.0 : fluid_->mean_density(fluid_skip());
  *uc_ = uc_built_->rescaled(scale);
  dt_ = uc_->dt();
  fluid_->rescale_time(s, scale, fluid_->sweep().with_lambda(uc_->lambda()), rho_ref, fluid_skip());
  if (coupler_) coupler_->set_substeps(long(n));
  control_->changed(n);
}

void Model::adapt_step() {
  long long want = control_->n();
  if (!control_->bounded()) {
    want = control_->scheduled(time());
  } else if (pending_n_ > 0) {
    want = pending_n_;
  } else if (control_->look_due(steps_)) {
    const double mach = fluid_->max_speed(fluid_skip());  // u / C, lattice units
    want = control_->after_look(mach);
    if (control_->warn_now(mach))
      std::fprintf(stderr,
                   "lbde: warning: step %lld: u/C = %.3g above run.max_mach = %.3g at the smallest LB step (n = 1, "
                   "dt = %.6g s): the bound cannot be held (recorded in summary.json adaptive_step)\n",
                   steps_, mach, scene_.run.max_mach, unit_dt_);
  }
  if (want == control_->n()) {
    pending_n_ = 0;
    return;
  }
  if (fluid_->swapped()) {  // the AA pattern's swapped layout: change after the next (odd) sweep
    pending_n_ = want;
    return;
  }
  pending_n_ = 0;
  set_lb_step(want);
}

void Model::build_engine(int threads) {
  const auto& d = scene_.dem;
  dem::MaterialParams m;
  m.kn_over_d = d.kn_over_d;
  m.ks_over_kn = d.ks_over_kn;
  m.friction_deg = d.friction_deg;
  m.cn_over_d = d.cn_over_d;
  m.cs_over_d = d.cs_over_d;
  m.restitution = d.restitution;
  m.local_damping = d.local_damping;
  dem::EngineOptions o;
  o.mass_convention = d.mass_convention == scene::MassConvention::sphere ? dem::MassConvention::sphere : dem::MassConvention::disk;
  o.thickness = d.thickness;
  o.dt_safety = d.safety;
  o.num_threads = threads;
  engine_ = std::make_unique<dem::Engine>(m, o);
  engine_->set_gravity(d.gravity[0], d.gravity[1]);
  for (const auto& w : d.walls) {
    dem::Wall wl;
    wl.px = w.point[0], wl.py = w.point[1], wl.nx = w.normal[0], wl.ny = w.normal[1];
    wl.vx = w.velocity[0], wl.vy = w.velocity[1];
    engine_->add_wall(wl);
  }
  for (const auto& p : d.particles) {
    dem::DiskSpec s;
    s.x = p.x, s.y = p.y, s.radius = p.radius, s.density = p.density;
    s.vx = p.velocity[0], s.vy = p.velocity[1], s.omega = p.omega;
    switch (p.motion) {
      case scene::Motion::free: s.motion = dem::Motion::free; break;
      case scene::Motion::fixed: s.motion = dem::Motion::fixed; break;
      case scene::Motion::imposed: s.motion = dem::Motion::imposed; break;
    }
    engine_->add_disk(s);
  }
  if (d.bond_at_start) {
    dem::BondOptions bo;
    bo.gap_mode = d.bond_gap == scene::BondGap::stress_free ? dem::GapBond::stress_free : dem::GapBond::paper;
    bo.include_walls = d.bond_walls;
    const auto rep = engine_->bond_touching(d.bond_tolerance, bo);
    dem_info_["bonds_created"] = rep.created;
    dem_info_["bonds_beyond_strength"] = rep.beyond_strength;
  }
  const auto crit = engine_->critical_time_step();
  dem_info_["particles"] = engine_->size();
  dem_info_["mass_convention"] = scene::name(d.mass_convention);
  dem_info_["dt_crit"] = std::isfinite(crit.dt_crit) ? nlohmann::json(crit.dt_crit) : nlohmann::json(nullptr);
  dem_info_["dt_allowed"] = std::isfinite(crit.dt_allowed) ? nlohmann::json(crit.dt_allowed) : nlohmann::json(nullptr);
  if (!fluid_) {
    if (d.dt > 0) {
      dt_dem_ = d.dt;
      if (!d.force_dt && dt_dem_ > crit.dt_allowed)
        throw scene::SceneError(scene_.file, "dem.dt",
                                "DE step " + fmt6(dt_dem_) + " s exceeds the allowed " + fmt6(crit.dt_allowed) +
                                    " s (" + fmt6(d.safety) + " x the critical step " + fmt6(crit.dt_crit) +
                                    " s): lower dem.dt (or set dem.force_dt = true to run it anyway)");
    } else {
      if (!std::isfinite(crit.dt_allowed))
        throw scene::SceneError(scene_.file, "dem.dt", "no contact stiffness bounds the DE step here: give dem.dt");
      dt_dem_ = crit.dt_allowed;
    }
    dem_info_["dt"] = dt_dem_;
    check_initial_steps();
  }
}

// DEM-only scenes: a free disk whose initial speed carries it across more than the engine's divergence
// limit of its radius in one step (|v| dt > f r), or turns it by more than f radians (|omega| r dt > f r),
// would stop the run as diverged at step 1: refused as input, on the key that gave the speed.
void Model::check_initial_steps() const {
  const double f = dem::DivergenceLimits{}.max_step_displacement_ratio;
  for (const auto& p : scene_.dem.particles) {
    if (p.motion != scene::Motion::free) continue;
    const double v = std::hypot(p.velocity[0], p.velocity[1]);
    if (v * dt_dem_ > f * p.radius)
      throw scene::SceneError(scene_.file, scene::particle_key(p, "velocity"),
                              "disk of radius " + fmt6(p.radius) + " m" + scene::particle_where(p) + " moves |v| dt = " +
                                  fmt6(v) + " m/s x " + fmt6(dt_dem_) + " s = " + fmt6(v * dt_dem_) +
                                  " m in one DE step, more than " + fmt6(f) +
                                  " of its radius (the engine's divergence limit): lower the speed below " +
                                  fmt6(f * p.radius / dt_dem_) + " m/s (or dem.dt)");
    if (std::abs(p.omega) * p.radius * dt_dem_ > f * p.radius)
      throw scene::SceneError(scene_.file, scene::particle_key(p, "omega"),
                              "disk of radius " + fmt6(p.radius) + " m" + scene::particle_where(p) +
                                  " turns |omega| r dt = " + fmt6(std::abs(p.omega) * p.radius * dt_dem_) +
                                  " m in one DE step (dt = " + fmt6(dt_dem_) + " s), more than " + fmt6(f) +
                                  " of its radius (the engine's divergence limit): lower |omega| below " +
                                  fmt6(f / dt_dem_) + " rad/s (or dem.dt)");
  }
}

std::size_t Model::free_disks() const {
  std::size_t n = 0;
  if (engine_)
    for (std::size_t i = 0; i < engine_->size(); ++i) n += engine_->motion(i) == dem::Motion::free;
  return n;
}

void Model::apply_sinks() {
  const auto& sinks = scene_.dem.sinks;
  const auto x = engine_->x(), y = engine_->y(), m = engine_->mass();
  for (std::size_t i = 0; i < engine_->size(); ++i) {
    if (engine_->motion(i) != dem::Motion::free) continue;
    for (const auto& s : sinks)
      if (x[i] >= s.min[0] && x[i] <= s.max[0] && y[i] >= s.min[1] && y[i] <= s.max[1]) {
        removals_.push_back({steps_, time(), m[i], x[i], y[i], i});
        removed_mass_ += m[i];
        engine_->remove_disk(i);
        break;
      }
  }
}

void Model::step() {
  if (coupler_) {
    coupler_->step();
    update_solid_mask();
  }
  else if (fluid_)
    fluid_->step();
  else
    engine_->step(dt_dem_, scene_.dem.force_dt);
  ++steps_;
  if (control_) ticks_ += control_->n();
  if (engine_ && !scene_.dem.sinks.empty()) apply_sinks();
  if (control_) adapt_step();
}

}  // namespace lbde::sim
