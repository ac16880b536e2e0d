// The discrete element and coupling parts of a scene.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "dem/divergence.hpp"
#include "dem/mass_convention.hpp"
#include "scene/dem_scene.hpp"
#include "units/lattice_limits.hpp"

namespace lbde::scene {
namespace {

constexpr double kMaxInitialOverlap = 0.05;  // default dem.max_initial_overlap, of the smaller radius
// dem.max_initial_overlap stays below the overlap at which the engine stops a run as diverged.
const double kOverlapCeiling = dem::DivergenceLimits{}.max_overlap_ratio;
constexpr double kMinDiskNodes = 4.0;        // lattice nodes across a disk (coupled scenes), as the fluid sees it
using units::kMaxDiskSpeed;                 // initial / imposed disk surface speed, in units of C = h/dt

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

std::string disk_key(const ParticleSpec& p, const char* field) { return particle_key(p, field); }
std::string disk_where(const ParticleSpec& p) { return particle_where(p); }

// Two disks overlapping by more than dem.max_initial_overlap of the smaller radius at the start (as for the
// walls): the linear contact law is far outside its range, the stored elastic energy throws the disks
// apart (beyond 50 % the engine stops at step 0 as a divergence). Pairs of which neither disk is free
// exert no motion and are allowed (e.g. a fixed obstacle made of overlapping disks). Sweep over x.
void check_initial_overlaps(TomlReader& r, const std::vector<ParticleSpec>& ps, double limit) {
  std::vector<std::size_t> order(ps.size());
  for (std::size_t k = 0; k < ps.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ps[a].x - ps[a].radius < ps[b].x - ps[b].radius; });
  for (std::size_t ia = 0; ia < order.size(); ++ia) {
    const ParticleSpec& a = ps[order[ia]];
    for (std::size_t ib = ia + 1; ib < order.size(); ++ib) {
      const ParticleSpec& b = ps[order[ib]];
      if (b.x - b.radius > a.x + a.radius) break;  // every later disk starts right of a
      if (a.motion != Motion::free && b.motion != Motion::free) continue;
      const double overlap = a.radius + b.radius - std::hypot(a.x - b.x, a.y - b.y);
      const double rmin = std::min(a.radius, b.radius);
      if (overlap <= limit * rmin * (1.0 + 1e-9)) continue;
      const std::size_t later = std::max(order[ia], order[ib]), earlier = std::min(order[ia], order[ib]);
      const ParticleSpec& q = ps[later];
      r.fail(disk_key(q, "x"), "disk at (" + fmt(q.x) + ", " + fmt(q.y) + ") m" + disk_where(q) + " overlaps disk " +
                                   std::to_string(earlier) + disk_where(ps[earlier]) + " by " + fmt(overlap) + " m = " +
                                   fmt(100 * overlap / rmin) + " % of the smaller radius, more than " +
                                   fmt(100 * limit) +
                                   " % (dem.max_initial_overlap): far beyond the contact law's range; move the "
                                   "disks apart or raise dem.max_initial_overlap (below " + fmt(kOverlapCeiling) + ")");
    }
  }
}

void read_material(TomlReader& r, DemSpec& d) {
  d.kn_over_d = r.required_number("dem.kn_over_d");
  r.require(d.kn_over_d > 0, "dem.kn_over_d", "must be > 0 (got " + fmt(d.kn_over_d) + ")");
  d.ks_over_kn = r.number("dem.ks_over_kn", 0.4);
  r.require(d.ks_over_kn >= 0, "dem.ks_over_kn", "must be >= 0");
  d.friction_deg = r.number("dem.friction_deg", 20.0);
  r.require(d.friction_deg >= 0 && d.friction_deg < 90, "dem.friction_deg", "must be in [0, 90) (got " + fmt(d.friction_deg) + ")");
  d.cn_over_d = r.number("dem.cn_over_d", 0.0);
  r.require(d.cn_over_d <= 0, "dem.cn_over_d", "must be <= 0: tensile cohesion is negative, compression positive (got " + fmt(d.cn_over_d) + ")");
  d.cs_over_d = r.number("dem.cs_over_d", 0.0);
  r.require(d.cs_over_d >= 0, "dem.cs_over_d", "must be >= 0 (got " + fmt(d.cs_over_d) + ")");
  d.restitution = r.number("dem.restitution", 1.0);
  r.require(d.restitution >= 0 && d.restitution <= 1, "dem.restitution", "must be in [0, 1]");
  d.local_damping = r.number("dem.local_damping", 0.0);
  r.require(d.local_damping >= 0 && d.local_damping < 1, "dem.local_damping", "must be in [0, 1)");
}

void read_particle_table(TomlReader& r, std::size_t k, ParticleSpec& p) {
  const std::string b = "particles." + std::to_string(k);
  p.origin = b;
  p.x = r.required_number(b + ".x");
  p.y = r.required_number(b + ".y");
  p.radius = r.required_number(b + ".radius");
  r.require(p.radius > 0, b + ".radius", "must be > 0 (got " + fmt(p.radius) + ")");
  if (auto d = r.number(b + ".density")) {
    p.density = *d;
    p.density_given = true;
    r.require(p.density > 0, b + ".density", "must be > 0");
  }
  p.velocity = r.vec2(b + ".velocity", {0, 0});
  p.omega = r.number(b + ".omega", 0.0);
  p.motion = r.choice(b + ".motion", Motion::free);
}

// The mass and moment of inertia of every disk, and its contact frequency squared w^2 = kn (1/m + r^2/I)
// (the critical step is 2/w, dem/critical_step.cpp) with a margin of 64 for the neighbours and the
// damping factor there, must be ordinary floating-point numbers: a density of 1e-300 kg/m^3 makes
// w^2 overflow, and the critical step then reads as unbounded. Named on the density the disk took.
void check_disk_masses(TomlReader& r, const DemSpec& d) {
  const auto conv = d.mass_convention == MassConvention::sphere ? dem::MassConvention::sphere : dem::MassConvention::disk;
  for (const auto& p : d.particles) {
    const auto mp = dem::mass_properties(conv, p.radius, p.density, d.thickness);
    const double kn = d.kn_over_d * 2.0 * p.radius;  // kn = (kn/d) d with d = 2 r (paper 2.1)
    const double w2 = kn * (1.0 / mp.mass + p.radius * p.radius / mp.inertia);
    if (std::isnormal(mp.mass) && std::isnormal(mp.inertia) && std::isnormal(w2) && std::isfinite(64.0 * w2)) continue;
    const std::string key = p.origin.rfind("particles.", 0) == 0
                                ? (p.density_given ? p.origin + ".density" : "dem.density")
                                : (p.density_given ? "dem.particles_csv" : "dem.density");
    r.fail(key, "disk of radius " + fmt(p.radius) + " m" + disk_where(p) + " with density " + fmt(p.density) +
                    " kg/m^3 has mass " + fmt(mp.mass) + " kg (" + name(d.mass_convention) +
                    " convention) and contact frequency^2 kn (1/m + r^2/I) = " + fmt(w2) +
                    " 1/s^2: outside the floating-point range; give a physical density (or dem.kn_over_d)");
  }
}

}  // namespace

std::string particle_key(const ParticleSpec& p, const char* field) {
  return p.origin.rfind("particles.", 0) == 0 ? p.origin + "." + field : "dem.particles_csv";
}
std::string particle_where(const ParticleSpec& p) {
  return p.origin.rfind("particles.", 0) == 0 ? "" : " (" + p.origin + ")";
}

void read_dem(TomlReader& r, Scene& sc) {
  DemSpec& d = sc.dem;
  d.mass_convention = r.choice("dem.mass_convention", MassConvention::disk);
  d.thickness = r.number("dem.thickness", 1.0);
  r.require(d.thickness > 0, "dem.thickness", "must be > 0");
  d.density = r.number("dem.density", 2650.0);
  r.require(d.density > 0, "dem.density", "must be > 0");
  read_material(r, d);
  d.gravity = r.vec2("dem.gravity", {0, 0});
  if (auto dt = r.number("dem.dt")) {
    d.dt = *dt;
    r.require(d.dt > 0, "dem.dt", "must be > 0");
    r.require(!sc.has_fluid, "dem.dt", "a coupled scene sets the DE step with coupling.substeps (dt_DE = dt_LB / n)");
  }
  d.safety = r.number("dem.safety", 0.8);
  r.require(d.safety > 0 && d.safety <= 1, "dem.safety", "must be in (0, 1]");
  d.force_dt = r.boolean("dem.force_dt", false);
  d.max_initial_overlap = r.number("dem.max_initial_overlap", kMaxInitialOverlap);
  r.require(d.max_initial_overlap >= 0 && d.max_initial_overlap < kOverlapCeiling, "dem.max_initial_overlap",
            "must be in [0, " + fmt(kOverlapCeiling) + ") (got " + fmt(d.max_initial_overlap) +
                "; the engine stops a run as diverged at an overlap of " + fmt(kOverlapCeiling) + " of the smaller radius)");
  d.bond_at_start = r.boolean("dem.bond_at_start", false);
  if (d.bond_at_start) {
    d.bond_tolerance = r.number("dem.bond_tolerance", 0.0);
    r.require(d.bond_tolerance >= 0, "dem.bond_tolerance", "must be >= 0");
    d.bond_gap = r.choice("dem.bond_gap", BondGap::paper);
    d.bond_walls = r.boolean("dem.bond_walls", false);
  }
  // Particles: [[particles]] tables and/or a CSV file.
  const std::size_t n = r.table_count("particles");
  for (std::size_t k = 0; k < n; ++k) {
    ParticleSpec p;
    read_particle_table(r, k, p);
    d.particles.push_back(p);
  }
  d.particles_csv = r.string("dem.particles_csv", "", {});
  if (!d.particles_csv.empty()) {
    std::filesystem::path path(d.particles_csv);
    if (path.is_relative()) path = std::filesystem::path(r.file()).parent_path() / path;
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(st))
      r.fail("dem.particles_csv", path.string() + ": no such file");
    if (std::filesystem::is_directory(st))
      r.fail("dem.particles_csv", path.string() + " is a directory, not a particle CSV file");
    for (auto p : read_particles_csv(path.string())) {
      p.density_given = p.density > 0;
      d.particles.push_back(p);
    }
  }
  for (auto& p : d.particles)
    if (p.density == 0) p.density = d.density;
  check_disk_masses(r, d);
  // Walls.
  const std::size_t nw = r.table_count("walls");
  for (std::size_t k = 0; k < nw; ++k) {
    const std::string b = "walls." + std::to_string(k);
    WallSpec w;
    auto pt = r.vec2(b + ".point");
    if (!pt) r.fail(b + ".point", "missing (required)");
    auto nr = r.vec2(b + ".normal");
    if (!nr) r.fail(b + ".normal", "missing (required)");
    const double len = std::hypot((*nr)[0], (*nr)[1]);
    r.require(len > 0, b + ".normal", "must be a non-zero vector");
    w.point = *pt;
    w.normal = {(*nr)[0] / len, (*nr)[1] / len};
    w.velocity = r.vec2(b + ".velocity", {0, 0});
    d.walls.push_back(w);
  }
  // Sinks: removal regions.
  const std::size_t ns = r.table_count("sinks");
  for (std::size_t k = 0; k < ns; ++k) {
    const std::string b = "sinks." + std::to_string(k);
    auto lo = r.vec2(b + ".min"), hi = r.vec2(b + ".max");
    if (!lo) r.fail(b + ".min", "missing (required)");
    if (!hi) r.fail(b + ".max", "missing (required)");
    r.require((*hi)[0] > (*lo)[0] && (*hi)[1] > (*lo)[1], b + ".max", "must lie above and right of sinks." + std::to_string(k) + ".min");
    d.sinks.push_back({*lo, *hi});
  }
  // Geometry checks: every disk inside the domain and clear of the walls.
  const auto& dom = sc.domain;
  for (std::size_t k = 0; k < d.particles.size(); ++k) {
    const auto& p = d.particles[k];
    const std::string key = p.origin.rfind("particles.", 0) == 0 ? p.origin + ".x" : "dem.particles_csv";
    const std::string where = p.origin.rfind("particles.", 0) == 0 ? "" : " (" + p.origin + ")";
    if (!(p.x >= 0 && p.x <= dom.lx && p.y >= 0 && p.y <= dom.ly))
      r.fail(key, "disk centre (" + fmt(p.x) + ", " + fmt(p.y) + ") m lies outside the domain [0, " + fmt(dom.lx) +
                      "] x [0, " + fmt(dom.ly) + "]" + where);
    if (2.0 * p.radius > dom.lx || 2.0 * p.radius > dom.ly)
      r.fail(disk_key(p, "radius"), "disk of radius " + fmt(p.radius) + " m" + where + " is larger than the domain [0, " +
                                        fmt(dom.lx) + "] x [0, " + fmt(dom.ly) + "] m (diameter " + fmt(2.0 * p.radius) +
                                        " m > " + fmt(std::min(dom.lx, dom.ly)) + " m)");
    for (std::size_t w = 0; w < d.walls.size(); ++w) {
      const auto& wl = d.walls[w];
      const double s = (p.x - wl.point[0]) * wl.normal[0] + (p.y - wl.point[1]) * wl.normal[1];
      // A small initial overlap is a prestressed contact; a large one is outside the linear law's range.
      if (s < p.radius * (1.0 - d.max_initial_overlap))
        r.fail(key, "disk of radius " + fmt(p.radius) + " m at (" + fmt(p.x) + ", " + fmt(p.y) + ") overlaps walls." +
                        std::to_string(w) + " by " + fmt(p.radius - s) + " m, more than " +
                        fmt(100 * d.max_initial_overlap) + " % of its radius (dem.max_initial_overlap)" + where);
    }
  }
  check_initial_overlaps(r, d.particles, d.max_initial_overlap);
}

void read_coupling(TomlReader& r, Scene& sc) {
  CouplingSpec& c = sc.coupling;
  c.radius_factor = r.number("coupling.radius_factor", 1.0);
  r.require(c.radius_factor > 0 && c.radius_factor <= 1, "coupling.radius_factor", "must be in (0, 1] (got " + fmt(c.radius_factor) + ")");
  c.substeps = r.integer("coupling.substeps", 0);
  r.require(c.substeps >= 0, "coupling.substeps", "must be >= 0 (0: automatic)");
  c.average_two_steps = r.boolean("coupling.average_two_steps", true);
  c.bounce_back = r.choice("coupling.bounce_back", BounceBack::simple);
  c.wall_density_rho0 = r.string("coupling.wall_density", "local", {"local", "rho0"}) == "rho0";
  c.thickness = r.number("coupling.thickness", sc.dem.thickness);
  r.require(c.thickness > 0, "coupling.thickness", "must be > 0");
  // Disks the lattice cannot carry (verification/stability, hard cases). C = h / dt = 3 nu / ((lambda - 1/2) h).
  const double h = sc.domain.h;
  const double C = 3.0 * sc.fluid.nu / ((sc.collision.lambda - 0.5) * h);
  for (const auto& p : sc.dem.particles) {
    // Fewer than kMinDiskNodes nodes across (as the fluid sees it): the no-slip surface is not resolved,
    // and a disk under one node covers no node at all, so that the fluid does not see it.
    const double nodes = 2.0 * p.radius * c.radius_factor / h;
    if (nodes < kMinDiskNodes)
      r.fail(disk_key(p, "radius"),
             "disk of radius " + fmt(p.radius) + " m" + disk_where(p) + " is " + fmt(nodes) +
                 " lattice nodes across as the fluid sees it (2 r coupling.radius_factor / h, h = " + fmt(h) +
                 " m), fewer than " + fmt(kMinDiskNodes) + ": its boundary is not resolved; refine domain.h to at most " +
                 fmt(2.0 * p.radius * c.radius_factor / kMinDiskNodes) + " m or enlarge the disk");
    if (p.motion == Motion::fixed) continue;
    // Surface speed above kMaxDiskSpeed x C: the moving bounce-back's error grows as (u/C)^2 and near 0.5 C
    // the fluid diverges. Only the initial / imposed speed is known here.
    const double speed = std::hypot(p.velocity[0], p.velocity[1]) + std::abs(p.omega) * p.radius;
    if (speed > kMaxDiskSpeed * C)
      r.fail(disk_key(p, p.origin.rfind("particles.", 0) == 0 && p.velocity[0] == 0 && p.velocity[1] == 0 ? "omega" : "velocity"),
             "disk surface speed |v| + |omega| r = " + fmt(speed) + " m/s" + disk_where(p) + " is " + fmt(speed / C) +
                 " C, above " + fmt(kMaxDiskSpeed) + " C (lattice speed C = h/dt = " + fmt(C) +
                 " m/s): beyond the coupling's low-Mach range; lower the disk speed below " + fmt(kMaxDiskSpeed * C) +
                 " m/s or raise C = 3 nu / ((lambda - 1/2) h) with a smaller collision.lambda or domain.h");
  }
}

}  // namespace lbde::scene
