#include "sim/fluid_setup.hpp"

#include <algorithm>
#include <cmath>

#include "lb/boundary_periodic.hpp"
#include "lb/boundary_wall.hpp"
#include "lb/boundary_zou_he.hpp"

namespace lbde::sim {

units::UnitConverter make_converter(const scene::Scene& sc) {
  return units::UnitConverter(sc.domain.h, sc.fluid.nu, sc.collision.lambda, sc.fluid.rho0);
}

LatticeParams lattice_params(const scene::Scene& sc, const units::UnitConverter& uc) {
  LatticeParams p;
  p.nx = sc.domain.nx;
  p.ny = sc.domain.ny;
  p.h = uc.h();
  p.dt = uc.dt();
  p.C = uc.lattice_speed();
  p.cs = uc.sound_speed();
  p.tau = sc.collision.lambda;
  p.nu_lattice = uc.nu_lattice();
  if (sc.collision.model == scene::CollisionModel::trt) p.tau_minus = 0.5 + sc.collision.magic / (sc.collision.lambda - 0.5);
  auto consider = [&](double u, const std::string& from) {
    if (std::abs(u) > p.u_ref) {
      p.u_ref = std::abs(u);
      p.u_ref_from = from;
    }
  };
  consider(std::hypot(sc.fluid.velocity[0], sc.fluid.velocity[1]) +
               std::hypot(sc.fluid.velocity_wave[0], sc.fluid.velocity_wave[1]) +
               std::abs(sc.fluid.taylor_green) * std::max(1.0, sc.domain.ly / sc.domain.lx), "fluid.velocity");
  const char* names[4] = {"left", "right", "bottom", "top"};
  for (int s = 0; s < 4; ++s) {
    const auto& b = sc.sides[s];
    if (b.type == scene::SideType::moving_wall || b.type == scene::SideType::velocity)
      consider(std::hypot(b.velocity[0], b.velocity[1]), std::string("boundary.") + names[s] + ".velocity");
  }
  if (sc.container.present) consider(sc.container.omega * sc.container.radius, "container.omega (wall speed)");
  // Plane Poiseuille centre-line estimate u = g H^2 / (8 nu) across the walls (White 2006, eq. 3-34).
  const double nu = sc.fluid.nu;
  consider(std::abs(sc.acceleration[0]) * sc.domain.ly * sc.domain.ly / (8 * nu), "force.acceleration (Poiseuille estimate)");
  consider(std::abs(sc.acceleration[1]) * sc.domain.lx * sc.domain.lx / (8 * nu), "force.acceleration (Poiseuille estimate)");
  // Pressure-driven channel: u = (dP / L) H^2 / (8 rho0 nu).
  if (sc.sides[0].type == scene::SideType::pressure && sc.sides[1].type == scene::SideType::pressure)
    consider(std::abs(sc.sides[0].pressure - sc.sides[1].pressure) / sc.domain.lx * sc.domain.ly * sc.domain.ly /
                 (8 * sc.fluid.rho0 * nu), "pressure drop left-right (Poiseuille estimate)");
  if (sc.sides[2].type == scene::SideType::pressure && sc.sides[3].type == scene::SideType::pressure)
    consider(std::abs(sc.sides[2].pressure - sc.sides[3].pressure) / sc.domain.ly * sc.domain.lx * sc.domain.lx /
                 (8 * sc.fluid.rho0 * nu), "pressure drop bottom-top (Poiseuille estimate)");
  p.mach = p.u_ref / p.C;
  // Re = u_ref L / nu with the scene's characteristic length: a disk's diameter when the scene has
  // disks (the largest), else the domain height ly (the channel height of a flow along x).
  p.reynolds_length = sc.domain.ly;
  p.reynolds_length_from = "domain.ly";
  if (sc.dem.present) {
    const scene::ParticleSpec* big = nullptr;
    for (const auto& d : sc.dem.particles)
      if (!big || d.radius > big->radius) big = &d;
    if (big) {
      p.reynolds_length = 2.0 * big->radius;
      p.reynolds_length_from = "diameter of the largest disk (" + big->origin + ")";
    }
  }
  p.reynolds = p.u_ref * p.reynolds_length / nu;
  return p;
}

std::unique_ptr<lb::Fluid> make_fluid(const scene::Scene& sc, const units::UnitConverter& uc) {
  const int nx = sc.domain.nx, ny = sc.domain.ny;
  std::unique_ptr<lb::CollideStream> sweep =
      sc.collision.model == scene::CollisionModel::trt ? lb::make_trt_sweep(sc.collision.lambda, sc.collision.magic)
                                  : lb::make_bgk_sweep(sc.collision.lambda);
  std::vector<std::unique_ptr<lb::Boundary>> bcs;
  const bool px = sc.sides[0].type == scene::SideType::periodic, py = sc.sides[2].type == scene::SideType::periodic;
  if (px || py) bcs.push_back(std::make_unique<lb::PeriodicBoundary>(px, py));
  const double gx = uc.acceleration_to_lattice(sc.acceleration[0]);
  const double gy = uc.acceleration_to_lattice(sc.acceleration[1]);
  for (int s = 0; s < 4; ++s) {
    const auto side = static_cast<lb::Side>(s);
    const auto& b = sc.sides[s];
    const double vx = uc.velocity_to_lattice(b.velocity[0]), vy = uc.velocity_to_lattice(b.velocity[1]);
    switch (b.type) {
    case scene::SideType::periodic:
      break;  // the one PeriodicBoundary above
    case scene::SideType::wall:
      bcs.push_back(std::make_unique<lb::WallBoundary>(side));
      break;
    case scene::SideType::moving_wall:
      bcs.push_back(std::make_unique<lb::WallBoundary>(side, vx, vy));
      break;
    case scene::SideType::pressure:
      bcs.push_back(std::make_unique<lb::ZouHeBoundary>(
          lb::ZouHeBoundary::pressure(side, uc.pressure_to_density(b.pressure))));
      break;
    case scene::SideType::velocity: {
      const lb::Lattice lat(nx, ny);
      const lb::SideFrame fr(side, lat);
      std::vector<double> ux(fr.length, vx), uy(fr.length, vy);
      if (b.profile == scene::Profile::parabolic)
        for (int k = 0; k < fr.length; ++k) {
          const double s01 = (k + 0.5) / fr.length;  // node position along the side / L
          const double shape = 4.0 * s01 * (1.0 - s01);  // 4 s (L - s) / L^2
          ux[k] *= shape;
          uy[k] *= shape;
        }
      bcs.push_back(std::make_unique<lb::ZouHeBoundary>(lb::ZouHeBoundary::velocity(side, ux, uy)));
      break;
    }
    }
  }
  auto fluid = std::make_unique<lb::Fluid>(nx, ny, std::move(sweep), std::move(bcs), gx, gy);
  const auto& fl = sc.fluid;
  const double ux0 = uc.velocity_to_lattice(fl.velocity[0]), uy0 = uc.velocity_to_lattice(fl.velocity[1]);
  const double ax = uc.velocity_to_lattice(fl.velocity_wave[0]), ay = uc.velocity_to_lattice(fl.velocity_wave[1]);
  const double two_pi = 2.0 * std::acos(-1.0);
  const double tg = fl.taylor_green, tg_lat = uc.velocity_to_lattice(tg);
  const double a = two_pi / sc.domain.lx, b = two_pi / sc.domain.ly;
  fluid->init_equilibrium([&](int i, int j, double& rho, double& ux, double& uy) {
    const double x = uc.length_to_si(i + 0.5), y = uc.length_to_si(j + 0.5);
    double p = fl.pressure + fl.pressure_gradient[0] * x + fl.pressure_gradient[1] * y;
    // Shear wave u_x = A_x sin(k y): an exact Navier-Stokes solution decaying as exp(-nu k^2 t).
    ux = ux0 + ax * std::sin(two_pi * (j + 0.5) / ny);
    uy = uy0 + ay * std::sin(two_pi * (i + 0.5) / nx);
    if (tg != 0.0) {  // Taylor & Green (1937): u = U (sin ax cos by, -(a/b) cos ax sin by)
      ux += tg_lat * std::sin(a * x) * std::cos(b * y);
      uy -= tg_lat * (a / b) * std::cos(a * x) * std::sin(b * y);
      p += 0.25 * fl.rho0 * tg * tg * (std::cos(2 * a * x) + (a / b) * (a / b) * std::cos(2 * b * y));  // balances u.grad u
    }
    rho = uc.pressure_to_density(p);
  });
  return fluid;
}

}  // namespace lbde::sim
