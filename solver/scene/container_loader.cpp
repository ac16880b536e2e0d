#include <cmath>
#include <sstream>

#include "scene/container_scene.hpp"
#include "units/lattice_limits.hpp"

namespace lbde::scene {
namespace {
std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}
}  // namespace

void read_container(TomlReader& r, Scene& sc) {
  ContainerSpec& c = sc.container;
  c.present = r.has("container");
  if (!c.present) return;
  r.require(sc.has_fluid, "container", "a container holds fluid: the scene has no [fluid] table");
  c.centre = {r.required_number("container.x"), r.required_number("container.y")};
  c.radius = r.required_number("container.radius");
  c.omega = r.number("container.omega", 0.0);
  c.bounce_back = r.choice("container.bounce_back", BounceBack::simple);
  r.require(c.radius > 0, "container.radius", "must be > 0 (got " + fmt(c.radius) + ")");
  const double h = sc.domain.h, lx = sc.domain.lx, ly = sc.domain.ly;
  const double x = c.centre[0], y = c.centre[1], R = c.radius;
  // Every fluid node's neighbours must be on the lattice: the circle stays h inside each side.
  const auto inside = [&](double lo, double hi, double len) { return lo >= h * (1 - 1e-9) && hi <= len - h * (1 - 1e-9); };
  // the centre's key when the centre itself is not h inside the box, else the radius's
  r.require(inside(x - R, x + R, lx), inside(x, x, lx) ? "container.radius" : "container.x",
            "circle of centre x = " + fmt(x) + " m and radius " + fmt(R) + " m spans x in [" + fmt(x - R) + ", " +
                fmt(x + R) + "] m: it must lie inside the box [0, " + fmt(lx) + "] m, h = " + fmt(h) + " m from each side");
  r.require(inside(y - R, y + R, ly), inside(y, y, ly) ? "container.radius" : "container.y",
            "circle of centre y = " + fmt(y) + " m and radius " + fmt(R) + " m spans y in [" + fmt(y - R) + ", " +
                fmt(y + R) + "] m: it must lie inside the box [0, " + fmt(ly) + "] m, h = " + fmt(h) + " m from each side");
  r.require(R >= 2 * h, "container.radius", "radius " + fmt(R) + " m is under 2 lattice steps (h = " + fmt(h) + " m)");
  // Wall speed |omega| R against C = h / dt = 3 nu / ((lambda - 1/2) h): the moving bounce-back is a
  // low-Mach boundary (paper eq. 6; units/lattice_limits.hpp).
  const double C = 3.0 * sc.fluid.nu / ((sc.collision.lambda - 0.5) * h);
  r.require(std::abs(c.omega) * R <= units::kMaxDiskSpeed * C, "container.omega",
            "wall speed |omega| R = " + fmt(std::abs(c.omega) * R) + " m/s is " + fmt(std::abs(c.omega) * R / C) +
                " C, above " + fmt(units::kMaxDiskSpeed) + " C (C = h/dt = " + fmt(C) + " m/s)");
  // The container's links ignore the disks: every disk starts 2 h inside the wall.
  for (std::size_t k = 0; k < sc.dem.particles.size(); ++k) {
    const ParticleSpec& p = sc.dem.particles[k];
    const double gap = R - std::hypot(p.x - x, p.y - y) - p.radius;
    r.require(gap >= 2 * h, p.origin.rfind("particles.", 0) == 0 ? p.origin + ".x" : std::string("dem.particles_csv"),
              "disk at (" + fmt(p.x) + ", " + fmt(p.y) + ") m (" + p.origin + ") is " + fmt(gap) +
                  " m from the container wall, under 2 h = " + fmt(2 * h) + " m");
  }
}

}  // namespace lbde::scene
