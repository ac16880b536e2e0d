#include <cmath>
#include <sstream>

#include "scene/scene.hpp"
#include "scene/container_scene.hpp"
#include "scene/dem_scene.hpp"
#include "scene/toml_reader.hpp"
#include "units/unit_converter.hpp"

namespace lbde::scene {
namespace {

constexpr const char* kSides[4] = {"left", "right", "bottom", "top"};

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

void read_domain(TomlReader& r, DomainSpec& d, bool lattice) {
  d.lx = r.required_number("domain.lx");
  d.ly = r.required_number("domain.ly");
  r.require(d.lx > 0, "domain.lx", "must be > 0 (got " + fmt(d.lx) + ")");
  r.require(d.ly > 0, "domain.ly", "must be > 0 (got " + fmt(d.ly) + ")");
  if (!lattice) return;  // a DEM-only scene has no lattice: h, nx, ny are not used
  const int given = int(r.has("domain.h")) + int(r.has("domain.nx")) + int(r.has("domain.ny"));
  if (given != 1) r.fail("domain.h", "give exactly one of domain.h, domain.nx, domain.ny (got " + std::to_string(given) + ")");
  d.resolution_key = r.has("domain.h") ? "domain.h" : r.has("domain.nx") ? "domain.nx" : "domain.ny";
  // Whole number of cells of size h along `len`, or a SceneError on `key` (a length that is no whole
  // number of cells) or on the resolution key the scene gave (too many cells).
  auto cells = [&](double len, const std::string& key) {
    const double c = len / d.h;
    const double rc = std::round(c);
    r.require(rc <= 1000000, d.resolution_key,
              key + " / h = " + fmt(c) + " cells: more than 1e6 along one side");
    r.require(rc >= 1 && std::abs(c - rc) <= 1e-6 * rc, key,
              "length / h = " + fmt(c) + " is not a whole number of cells");
    return int(rc);
  };
  if (auto h = r.number("domain.h")) {
    d.h = *h;
    r.require(d.h > 0, "domain.h", "must be > 0 (got " + fmt(d.h) + ")");
    d.nx = cells(d.lx, "domain.lx");
    d.ny = cells(d.ly, "domain.ly");
  } else if (auto nx = r.integer("domain.nx")) {
    r.require(*nx >= 1 && *nx <= 1000000, "domain.nx", "must be in [1, 1e6] (got " + std::to_string(*nx) + ")");
    d.nx = int(*nx);
    d.h = d.lx / d.nx;
    d.ny = cells(d.ly, "domain.ly");
  } else {
    auto ny = r.integer("domain.ny");
    r.require(*ny >= 1 && *ny <= 1000000, "domain.ny", "must be in [1, 1e6] (got " + std::to_string(*ny) + ")");
    d.ny = int(*ny);
    d.h = d.ly / d.ny;
    d.nx = cells(d.lx, "domain.lx");
  }
  r.require(double(d.nx) * d.ny <= 4e9, d.resolution_key, "lattice of " + std::to_string(d.nx) + " x " +
                                                        std::to_string(d.ny) + " nodes is too large");
}

void read_fluid(TomlReader& r, FluidSpec& f) {
  f.nu = r.required_number("fluid.nu");
  r.require(f.nu > 0, "fluid.nu", "must be > 0 (got " + fmt(f.nu) + ")");
  f.rho0 = r.number("fluid.rho0", 1000.0);
  r.require(f.rho0 > 0, "fluid.rho0", "must be > 0 (got " + fmt(f.rho0) + ")");
  f.velocity = r.vec2("fluid.velocity", {0, 0});
  f.velocity_wave = r.vec2("fluid.velocity_wave", {0, 0});
  f.taylor_green = r.number("fluid.taylor_green", 0.0);
  f.pressure = r.number("fluid.pressure", 0.0);
  f.pressure_gradient = r.vec2("fluid.pressure_gradient", {0, 0});
}

void read_collision(TomlReader& r, CollisionSpec& c) {
  c.model = r.choice("collision.model", CollisionModel::bgk);
  c.lambda = r.required_number("collision.lambda");
  r.require(c.lambda > 0.5, "collision.lambda",
            "must be > 1/2 (got " + fmt(c.lambda) + "; lambda <= 1/2 gives a viscosity <= 0)");
  if (c.model == CollisionModel::trt) {
    c.magic = r.number("collision.magic", 3.0 / 16.0);
    r.require(c.magic > 0, "collision.magic", "must be > 0 (got " + fmt(c.magic) + ")");
  }
}

void read_sides(TomlReader& r, std::array<SideSpec, 4>& sides) {
  for (int s = 0; s < 4; ++s) {
    const std::string base = std::string("boundary.") + kSides[s];
    SideSpec& b = sides[s];
    b.type = r.required_choice<SideType>(base + ".type");
    if (b.type == SideType::moving_wall || b.type == SideType::velocity) {
      auto v = r.vec2(base + ".velocity");
      if (!v) r.fail(base + ".velocity", "missing (required for type \"" + std::string(name(b.type)) + "\")");
      b.velocity = *v;
    }
    if (b.type == SideType::velocity) b.profile = r.choice(base + ".profile", Profile::uniform);
    if (b.type == SideType::pressure) {
      auto p = r.number(base + ".pressure");
      if (!p) r.fail(base + ".pressure", "missing (required for type \"pressure\")");
      b.pressure = *p;
    }
    if (b.type == SideType::moving_wall) {
      const bool vertical = s < 2;  // left/right walls slide along y
      const double normal = vertical ? b.velocity[0] : b.velocity[1];
      r.require(normal == 0.0, base + ".velocity",
                "a moving wall slides along itself: its normal component must be 0 (got " + fmt(normal) + ")");
    }
  }
  // Consistency of the four sides.
  for (int axis = 0; axis < 2; ++axis) {
    const SideSpec &a = sides[2 * axis], &b = sides[2 * axis + 1];
    if ((a.type == SideType::periodic) != (b.type == SideType::periodic))
      r.fail(std::string("boundary.") + kSides[a.type == SideType::periodic ? 2 * axis : 2 * axis + 1] + ".type",
             std::string("periodic needs the opposite side periodic too (") + kSides[2 * axis] + " is \"" +
                 name(a.type) + "\", " + kSides[2 * axis + 1] + " is \"" + name(b.type) + "\")");
  }
  auto open = [](const SideSpec& s) { return s.type == SideType::pressure || s.type == SideType::velocity; };
  for (int v = 0; v < 2; ++v)
    for (int h = 2; h < 4; ++h)
      if (open(sides[v]) && open(sides[h]))
        r.fail(std::string("boundary.") + kSides[h] + ".type",
               std::string("Zou-He sides ") + kSides[v] + " and " + kSides[h] +
                   " meet at a corner, which has no defined closure; make one of them a wall or periodic");
}

// The lattice scales that viscosity, lambda and h give (dt = (lambda - 1/2) h^2 / (3 nu), paper 2.2,
// through the one converter) must be ordinary floating-point numbers: a lambda such as 1e300 gives
// C = h/dt ~ 1e-300 m/s, whose pressure unit rho0 c_s^2 underflows to 0, and every later check would
// read NaN. Named on collision.lambda, the factor of dt that has no physical bound of its own.
void check_lattice_scales(TomlReader& r, const Scene& sc) {
  const units::UnitConverter uc(sc.domain.h, sc.fluid.nu, sc.collision.lambda, sc.fluid.rho0);
  const double dt = uc.dt(), C = uc.lattice_speed(), p_unit = sc.fluid.rho0 * uc.sound_speed() * uc.sound_speed();
  const double f_unit = uc.force_per_depth_to_si(1.0);
  const bool ok = std::isnormal(dt) && std::isnormal(C) && std::isnormal(p_unit) && std::isnormal(f_unit) &&
                  std::isnormal(uc.acceleration_to_lattice(1.0));
  r.require(ok, "collision.lambda",
            "lambda = " + fmt(sc.collision.lambda) + " with fluid.nu = " + fmt(sc.fluid.nu) + " m^2/s and h = " +
                fmt(sc.domain.h) + " m gives dt = (lambda - 1/2) h^2 / (3 nu) = " + fmt(dt) + " s, C = h/dt = " +
                fmt(C) + " m/s, pressure unit rho0 c_s^2 = " + fmt(p_unit) +
                " Pa: lattice scales outside the floating-point range; bring lambda close to 1 (and check fluid.nu and h)");
}

// Pressure levels that are not a lattice state: a Zou-He pressure side, or the initial pressure field
// at a corner of the domain, with lattice density 1 + p / (rho0 c_s^2) <= 0 (c_s = C / sqrt(3),
// C = h / dt = 3 nu / ((lambda - 1/2) h)). The Zou-He closure divides by that density; such a scene
// can only diverge (verification/stability, hard case "Zou-He pressure").
void check_pressure_levels(TomlReader& r, const Scene& sc) {
  const double C = 3.0 * sc.fluid.nu / ((sc.collision.lambda - 0.5) * sc.domain.h);
  const double p_floor = -sc.fluid.rho0 * C * C / 3.0;  // gauge pressure of lattice density 0
  auto density = [&](double p) { return 1.0 + p / (sc.fluid.rho0 * C * C / 3.0); };
  for (int s = 0; s < 4; ++s) {
    const SideSpec& b = sc.sides[s];
    if (b.type != SideType::pressure) continue;
    const std::string key = std::string("boundary.") + kSides[s] + ".pressure";
    r.require(b.pressure > p_floor, key,
              "gauge pressure " + fmt(b.pressure) + " Pa is lattice density " + fmt(density(b.pressure)) +
                  " <= 0 (rho0 c_s^2 = " + fmt(-p_floor) + " Pa): not a fluid state; raise it above " + fmt(p_floor) +
                  " Pa (or raise c_s = h / (sqrt(3) dt) with a smaller collision.lambda or domain.h)");
  }
  const auto& f = sc.fluid;
  for (double x : {0.0, sc.domain.lx})
    for (double y : {0.0, sc.domain.ly}) {
      const double p = f.pressure + f.pressure_gradient[0] * x + f.pressure_gradient[1] * y;
      r.require(p > p_floor, f.pressure_gradient[0] != 0 || f.pressure_gradient[1] != 0 ? "fluid.pressure_gradient"
                                                                                       : "fluid.pressure",
                "initial gauge pressure " + fmt(p) + " Pa at (" + fmt(x) + ", " + fmt(y) + ") m is lattice density " +
                    fmt(density(p)) + " <= 0 (rho0 c_s^2 = " + fmt(-p_floor) +
                    " Pa): not a fluid state; keep the initial pressure above " + fmt(p_floor) + " Pa everywhere");
    }
}

// The adaptive LB step: a Mach bound, or an imposed schedule of step changes (not both).
void read_step_control(TomlReader& r, RunSpec& run) {
  if (auto m = r.number("run.max_mach")) {
    run.max_mach = *m;
    r.require(*m >= 0 && *m < 1, "run.max_mach", "must be in [0, 1): a bound on u/C, or 0 for none (got " + fmt(*m) + ")");
  }
  run.mach_every = r.integer("run.mach_every", 10);
  r.require(run.mach_every >= 1, "run.mach_every", "must be >= 1");
  run.dt_divisions = r.integer("run.dt_divisions", 10);
  r.require(run.dt_divisions >= 1 && run.dt_divisions <= 1000000, "run.dt_divisions", "must be in [1, 1e6]");
  const std::size_t nc = r.table_count("run.step_changes");
  for (std::size_t k = 0; k < nc; ++k) {
    const std::string b = "run.step_changes." + std::to_string(k);
    auto t = r.number(b + ".time");
    auto n = r.integer(b + ".n");
    if (!t) r.fail(b + ".time", "missing (required)");
    if (!n) r.fail(b + ".n", "missing (required)");
    r.require(*t >= 0, b + ".time", "must be >= 0 (got " + fmt(*t) + ")");
    r.require(*n >= 1, b + ".n", "must be >= 1 (got " + std::to_string(*n) + ")");
    r.require(run.step_changes.empty() || *t > run.step_changes.back().time, b + ".time",
              "must be later than the change before it");
    run.step_changes.push_back({*t, *n});
  }
  if (run.max_mach > 0 && nc > 0)
    r.fail("run.step_changes", "give run.max_mach (an adaptive step) or run.step_changes (an imposed one), not both");
}

void read_run(TomlReader& r, RunSpec& run) {
  const int given = int(r.has("run.steps")) + int(r.has("run.time")) + int(r.has("run.steady_tol"));
  if (given != 1) r.fail("run.steps", "give exactly one of run.steps, run.time, run.steady_tol (got " + std::to_string(given) + ")");
  if (auto s = r.integer("run.steps")) {
    run.mode = RunSpec::Mode::Steps;
    run.steps = *s;
    r.require(*s >= 0, "run.steps", "must be >= 0 (got " + std::to_string(*s) + ")");
  } else if (auto t = r.number("run.time")) {
    run.mode = RunSpec::Mode::Time;
    run.time = *t;
    r.require(*t > 0, "run.time", "must be > 0 (got " + fmt(*t) + ")");
  } else {
    run.mode = RunSpec::Mode::Steady;
    run.steady_tol = *r.number("run.steady_tol");
    r.require(run.steady_tol > 0, "run.steady_tol", "must be > 0 (got " + fmt(run.steady_tol) + ")");
    run.check_every = r.integer("run.check_every", 100);
    r.require(run.check_every >= 1, "run.check_every", "must be >= 1");
    run.steady_quantity = r.string("run.steady_quantity", "fields", {"fields", "torque", "column_flux"});
    run.max_steps = r.integer("run.max_steps", 10000000);
    r.require(run.max_steps >= 1, "run.max_steps", "must be >= 1");
  }
  const long long th = r.integer("run.threads", 0);
  r.require(th >= 0 && th <= 1024, "run.threads", "must be in [0, 1024] (got " + std::to_string(th) + ")");
  run.threads = int(th);
  run.divergence_every = r.integer("run.divergence_every", 200);
  r.require(run.divergence_every >= 1, "run.divergence_every", "must be >= 1");
  run.stop_when_empty = r.boolean("run.stop_when_empty", false);
  read_step_control(r, run);
}

void read_output(TomlReader& r, OutputSpec& o) {
  o.vtk = r.boolean("output.vtk", true);
  o.vtk_every = r.integer("output.vtk_every", 0);
  r.require(o.vtk_every >= 0, "output.vtk_every", "must be >= 0");
  o.fields_csv = r.boolean("output.fields_csv", true);
  o.fields_csv_every = r.integer("output.fields_csv_every", 0);
  r.require(o.fields_csv_every >= 0, "output.fields_csv_every", "must be >= 0");
  o.mean_last = r.integer("output.mean_last", 0);
  r.require(o.mean_last >= 0, "output.mean_last", "must be >= 0");
  o.monitor_every = r.integer("output.monitor_every", 100);
  r.require(o.monitor_every >= 0, "output.monitor_every", "must be >= 0");
  o.particles_every = r.integer("output.particles_every", 0);
  r.require(o.particles_every >= 0, "output.particles_every", "must be >= 0");
  o.particle_series_every = r.integer("output.particle_series_every", 0);
  r.require(o.particle_series_every >= 0, "output.particle_series_every", "must be >= 0");
  o.contacts_every = r.integer("output.contacts_every", 0);
  r.require(o.contacts_every >= 0, "output.contacts_every", "must be >= 0");
  o.forces_every = r.integer("output.forces_every", 0);
  r.require(o.forces_every >= 0, "output.forces_every", "must be >= 0");
  o.checkpoint_every = r.integer("output.checkpoint_every", 0);
  r.require(o.checkpoint_every >= 0, "output.checkpoint_every", "must be >= 0");
  o.checkpoint_minutes = r.number("output.checkpoint_minutes", 0.0);
  r.require(o.checkpoint_minutes >= 0, "output.checkpoint_minutes", "must be >= 0");
}

void read_pressure_columns(TomlReader& r, const Scene& sc, OutputSpec& o) {
  o.pressure_columns = r.numbers("output.pressure_columns");
  o.pressure_columns_every = r.integer("output.pressure_columns_every", 0);
  r.require(o.pressure_columns_every >= 0, "output.pressure_columns_every", "must be >= 0");
  if (o.pressure_columns.empty()) return;
  r.require(sc.has_fluid, "output.pressure_columns", "the scene has no [fluid] table: no pressure to write");
  for (double x : o.pressure_columns)
    r.require(x >= 0 && x <= sc.domain.lx, "output.pressure_columns",
              "station x = " + fmt(x) + " m lies outside the domain [0, " + fmt(sc.domain.lx) + "] m");
}

}  // namespace

namespace {
Scene load_scene_table(toml::table root, const std::string& file, const std::vector<std::string>& overrides,
                       const std::vector<std::string>& unsets);
}  // namespace

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides,
                 const std::vector<std::string>& unsets) {
  return load_scene_table(parse_toml_file(file), file, overrides, unsets);
}

Scene load_scene_text(const std::string& text, const std::string& file, const std::vector<std::string>& overrides,
                      const std::vector<std::string>& unsets) {
  return load_scene_table(parse_toml_text(text, file), file, overrides, unsets);
}

namespace {
Scene load_scene_table(toml::table root, const std::string& file, const std::vector<std::string>& overrides,
                       const std::vector<std::string>& unsets) {
  for (const auto& k : unsets) remove_key(root, k, file);
  for (const auto& o : overrides) apply_override(root, o, file);
  TomlReader r(root, file);
  r.check_known_keys();
  Scene sc;
  sc.file = file;
  sc.has_fluid = r.has("fluid");
  sc.dem.present = r.has("dem");
  if (!sc.has_fluid && !sc.dem.present)
    r.fail("fluid", "the scene has neither a [fluid] nor a [dem] table: nothing to simulate");
  read_domain(r, sc.domain, sc.has_fluid);
  if (sc.has_fluid) {
    read_fluid(r, sc.fluid);
    read_collision(r, sc.collision);
    sc.acceleration = r.vec2("force.acceleration", {0, 0});
    read_sides(r, sc.sides);
    check_lattice_scales(r, sc);
    check_pressure_levels(r, sc);
  }
  if (sc.dem.present) read_dem(r, sc);
  if (sc.dem.present && sc.has_fluid) read_coupling(r, sc);
  read_container(r, sc);
  read_run(r, sc.run);
  r.require(sc.run.steady_quantity != "torque" || (sc.dem.present && sc.has_fluid), "run.steady_quantity",
            "\"torque\" watches the hydrodynamic torque on the disks: the scene has no disks in a fluid");
  if (!sc.has_fluid)
    r.require(sc.run.mode != RunSpec::Mode::Steady, "run.steady_tol", "a DEM-only scene has no steady-state test; give run.steps or run.time");
  if (!sc.dem.present)
    r.require(!sc.run.stop_when_empty, "run.stop_when_empty", "the scene has no [dem] table: no disk can leave it");
  if (!sc.has_fluid && sc.run.adaptive())
    r.fail(sc.run.max_mach > 0 ? "run.max_mach" : "run.step_changes",
           "a DEM-only scene has no LB step to adapt (the DE step is dem.dt)");
  read_output(r, sc.output);
  read_pressure_columns(r, sc, sc.output);
  r.finish();
  sc.resolved = r.resolved();
  return sc;
}

}  // namespace

}  // namespace lbde::scene
