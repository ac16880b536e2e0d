#include "bench/scenes.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>

#include "coupling/particle_boundary.hpp"
#include "lb/boundary_periodic.hpp"
#include "lb/boundary_wall.hpp"
#include "lb/boundary_zou_he.hpp"
#include "lb/equilibrium.hpp"
#include "scene/scene.hpp"

namespace lbde::bench {
namespace {

using Boundaries = std::vector<std::unique_ptr<lb::Boundary>>;

// The paper's contact parameters (section 2.4), with Cundall local damping for a packing at rest.
dem::MaterialParams paper_material() {
  dem::MaterialParams m;
  m.kn_over_d = 150e6;
  m.ks_over_kn = 0.4;
  m.friction_deg = 20.0;
  m.cn_over_d = -1.01;
  m.cs_over_d = 1.01;
  m.local_damping = 0.2;
  return m;
}

// Parabolic profile through nodes at y = (j + 1/2) h between walls at 0 and H = ny h:
// u(y) = 4 U_max y (H - y) / H^2   (plane Poiseuille flow; Schaefer & Turek 1996 inflow)
std::vector<double> parabola(int ny, double u_max) {
  std::vector<double> u(static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j) {
    const double y = j + 0.5;
    u[std::size_t(j)] = 4.0 * u_max * y * (ny - y) / (double(ny) * ny);
  }
  return u;
}

// Sub-steps as the model chooses them: the fewest n with dt_LB / n <= dt_allowed (paper 2.3).
long substeps_for(const dem::Engine& e, double dt_lb) {
  const auto crit = e.critical_time_step();
  return std::isfinite(crit.dt_allowed) ? std::max(1L, long(std::ceil(dt_lb / crit.dt_allowed))) : 1L;
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

std::unique_ptr<Scene> make_from_scene(const std::string& name, const std::string& file,
                                       const std::vector<std::string>& overrides, int threads) {
  auto s = std::make_unique<Scene>();
  s->name = name;
  const scene::Scene sc = scene::load_scene(file, overrides);
  s->model = std::make_unique<sim::Model>(sc, threads);
  s->fluid = s->model->fluid();
  s->engine = s->model->engine();
  s->coupler = s->model->coupler();
  s->uc = s->model->units();
  if (!s->fluid) throw std::invalid_argument(file + ": the benchmark times scenes with a fluid");
  return s;
}

void Scene::step() {
  if (model) {
    model->step();
    return;
  }
  if (coupler)
    coupler->step();
  else
    fluid->step();
}

std::size_t Scene::free_disks() const {
  if (!engine) return 0;
  std::size_t n = 0;
  for (std::size_t d = 0; d < engine->size(); ++d) n += engine->motion(d) == dem::Motion::free;
  return n;
}

std::unique_ptr<Scene> make_periodic(int nx, int ny, const std::string& collision, lb::StoreMode mode,
                                     lb::KernelIsa isa, lb::Storage storage) {
  auto s = std::make_unique<Scene>();
  s->name = "periodic_" + collision;
  auto sweep = collision == "trt" ? lb::make_trt_sweep(0.8, 3.0 / 16, mode, isa) : lb::make_bgk_sweep(0.8, mode, isa);
  Boundaries b;
  b.push_back(std::make_unique<lb::PeriodicBoundary>(true, true));
  s->fluid = s->own(std::make_unique<lb::Fluid>(nx, ny, std::move(sweep), std::move(b), 0.0, 0.0, storage));
  // A small shear wave keeps the state off equilibrium (values do not change the cost).
  s->fluid->init_equilibrium([&](int, int j, double& rho, double& ux, double& uy) {
    rho = 1.0;
    ux = 0.01 * std::sin(2.0 * std::numbers::pi * (j + 0.5) / ny);
    uy = 0.0;
  });
  return s;
}

std::unique_ptr<Scene> make_channel(int nx, int ny, lb::StoreMode mode, lb::Storage storage) {
  auto s = std::make_unique<Scene>();
  s->name = "channel";
  Boundaries b;
  b.push_back(std::make_unique<lb::WallBoundary>(lb::Side::Bottom));
  b.push_back(std::make_unique<lb::WallBoundary>(lb::Side::Top));
  b.push_back(std::make_unique<lb::ZouHeBoundary>(
      lb::ZouHeBoundary::velocity(lb::Side::Left, parabola(ny, 0.05), std::vector<double>(std::size_t(ny), 0.0))));
  b.push_back(std::make_unique<lb::ZouHeBoundary>(lb::ZouHeBoundary::pressure(lb::Side::Right, 1.0)));
  s->fluid = s->own(std::make_unique<lb::Fluid>(nx, ny, lb::make_bgk_sweep(0.8, mode), std::move(b), 0.0, 0.0, storage));
  s->fluid->init_equilibrium(1.0, 0.0, 0.0);
  return s;
}

std::unique_ptr<Scene> make_drag(int diameter_nodes, lb::StoreMode mode) {
  // Schaefer & Turek (1996), benchmark 2D-1: H = 0.41 m, L = 2.2 m, D = 0.1 m at (0.2, 0.2),
  // U_max = 0.3 m/s, nu = 1e-3 m^2/s, rho = 1 (here 1000 kg/m^3; the drag coefficient is unchanged).
  constexpr double H = 0.41, L = 2.2, D = 0.1, cx = 0.2, cy = 0.2, u_max = 0.3, nu = 1e-3;
  const double h = D / diameter_nodes;
  // Lattice Mach number kept at u_lat = U_max dt / h = 0.05 with dt = (lambda - 1/2) h^2 / (3 nu)
  // (paper section 2.2): lambda = 1/2 + 3 nu u_lat / (U_max h).
  const double lambda = 0.5 + 3.0 * nu * 0.05 / (u_max * h);
  auto s = std::make_unique<Scene>();
  s->name = "drag";
  s->uc = s->own(std::make_unique<units::UnitConverter>(h, nu, lambda, 1000.0));
  const int nx = int(std::lround(L / h)), ny = int(std::lround(H / h));
  Boundaries b;
  b.push_back(std::make_unique<lb::WallBoundary>(lb::Side::Bottom));
  b.push_back(std::make_unique<lb::WallBoundary>(lb::Side::Top));
  b.push_back(std::make_unique<lb::ZouHeBoundary>(lb::ZouHeBoundary::velocity(
      lb::Side::Left, parabola(ny, s->uc->velocity_to_lattice(u_max)), std::vector<double>(std::size_t(ny), 0.0))));
  b.push_back(std::make_unique<lb::ZouHeBoundary>(lb::ZouHeBoundary::pressure(lb::Side::Right, 1.0)));
  s->fluid = s->own(std::make_unique<lb::Fluid>(nx, ny, lb::make_bgk_sweep(lambda, mode), std::move(b)));
  s->fluid->init_equilibrium(1.0, 0.0, 0.0);
  s->engine = s->own(std::make_unique<dem::Engine>(paper_material()));
  dem::DiskSpec disk;
  disk.x = cx, disk.y = cy, disk.radius = 0.5 * D, disk.density = 2650.0, disk.motion = dem::Motion::fixed;
  s->engine->add_disk(disk);
  coupling::CouplingOptions opt;
  opt.substeps = substeps_for(*s->engine, s->uc->dt());
  s->coupler = s->own(std::make_unique<coupling::Coupler>(*s->fluid, *s->engine, *s->uc, opt));
  s->coupler->map();
  return s;
}

std::unique_ptr<Scene> make_het(int nx, int ny, int dem_threads) {
  // Grains as in the paper (section 2.4): mean radius 2.53e-4 m, density 2650 kg/m^3; water.
  constexpr double r_mean = 2.53e-4, nu = 1e-6, rho0 = 1000.0, dp = 0.2;  // dp: paper's pressure drop [Pa]
  const double h = 2.0 * r_mean / 10.0;  // 10 nodes across a grain
  const double lx = nx * h, ly = ny * h;
  auto s = std::make_unique<Scene>();
  s->name = "het";
  s->uc = s->own(std::make_unique<units::UnitConverter>(h, nu, 0.8, rho0));
  Boundaries b;
  b.push_back(std::make_unique<lb::WallBoundary>(lb::Side::Bottom));
  b.push_back(std::make_unique<lb::WallBoundary>(lb::Side::Top));
  b.push_back(std::make_unique<lb::ZouHeBoundary>(
      lb::ZouHeBoundary::pressure(lb::Side::Left, s->uc->pressure_to_density(dp))));
  b.push_back(std::make_unique<lb::ZouHeBoundary>(lb::ZouHeBoundary::pressure(lb::Side::Right, 1.0)));
  s->fluid = s->own(std::make_unique<lb::Fluid>(nx, ny, lb::make_bgk_sweep(0.8), std::move(b)));
  s->fluid->init_equilibrium(1.0, 0.0, 0.0);

  dem::EngineOptions eo;
  eo.num_threads = dem_threads;
  s->engine = s->own(std::make_unique<dem::Engine>(paper_material(), eo));
  s->engine->add_wall(dem::Wall::bottom(0.0));
  s->engine->add_wall(dem::Wall::top(ly));
  // Hexagonal packing over the middle 60 % of the length, with a hole of a quarter of the height
  // along the axis; radii r (1 + u), u uniform in [-0.05, 0]: every neighbour within a 0.1 r gap.
  std::mt19937 gen(2024);
  std::uniform_real_distribution<double> u(-0.05, 0.0);
  const double sx = 2.0 * r_mean, sy = std::sqrt(3.0) * r_mean;
  const double x0 = 0.2 * lx, x1 = 0.8 * lx, hole = 0.25 * ly;
  for (int row = 0;; ++row) {
    const double y = r_mean + row * sy;
    if (y + r_mean > ly) break;
    if (std::abs(y - 0.5 * ly) < 0.5 * hole + r_mean) continue;
    for (double x = x0 + r_mean + (row % 2) * r_mean; x + r_mean <= x1; x += sx)
      s->engine->add_disk(x, y, r_mean * (1.0 + u(gen)), 2650.0);
  }
  dem::BondOptions bo;
  bo.gap_mode = dem::GapBond::stress_free;
  bo.include_walls = true;
  s->engine->bond_touching(0.1 * r_mean + 1e-9 * r_mean, bo);
  coupling::CouplingOptions opt;
  opt.radius_factor = 0.9;  // fluid passes between touching grains
  opt.substeps = substeps_for(*s->engine, s->uc->dt());
  s->coupler = s->own(std::make_unique<coupling::Coupler>(*s->fluid, *s->engine, *s->uc, opt));
  s->coupler->map();
  return s;
}

std::unique_ptr<dem::Engine> make_bonded_packing(long n_disks, int threads) {
  dem::EngineOptions o;
  o.num_threads = threads;
  auto e = std::make_unique<dem::Engine>(paper_material(), o);
  const int nx = int(std::lround(std::sqrt(double(n_disks))));
  const int ny = int((n_disks + nx - 1) / nx);
  const double r = 2.53e-4, s = 2.0 * r;
  std::mt19937 gen(42);
  // radii r (1 + u), u in [-1e-3, 0]: neighbours have gaps in [0, 2e-3 r]; bonding gaps up to
  // 1.18e-3 r (stress-free) bonds about 2/3 of the 6 neighbours -> coordination about 4, unloaded.
  std::uniform_real_distribution<double> u(-1.0e-3, 0.0);
  long added = 0;
  for (int j = 0; j < ny && added < n_disks; ++j)
    for (int i = 0; i < nx && added < n_disks; ++i, ++added)
      e->add_disk(s * (i + 0.5 * (j % 2)), s * std::sqrt(3.0) / 2.0 * j, r * (1.0 + u(gen)), 2650.0);
  dem::BondOptions bo;
  bo.gap_mode = dem::GapBond::stress_free;
  e->bond_touching(1.18e-3 * r, bo);
  return e;
}

SplitStepper::SplitStepper(Scene& s) : s_(s), shadow_(s.fluid->lattice()) {
  const lb::Lattice& lat = s.fluid->lattice();
  double feq[lb::D2Q9::Q];
  lb::equilibria(1.0, 0.01, 0.0, feq);  // the shadow's values do not change the cost
  for (int k = 0; k < lb::D2Q9::Q; ++k)
    for (std::size_t p = 0; p < lat.padded_size(); ++p) shadow_.cur(k)[p] = shadow_.next(k)[p] = feq[k];
}

StepSplit SplitStepper::step() {
  using Clock = std::chrono::steady_clock;
  StepSplit r;
  lb::Fluid& f = *s_.fluid;
  const lb::Lattice& lat = f.lattice();
  const auto links_s = [&] { return s_.coupler ? s_.coupler->particle_boundary().apply_seconds() : 0.0; };
  // The phases of coupling::Coupler::step(), called as they are.
  coupling::Coupler* c = s_.coupler;
  const auto t0 = Clock::now();
  if (c) c->map();
  const auto t1 = Clock::now();
  const double l0 = links_s();
  c ? c->fluid_step() : f.step();
  const auto t2 = Clock::now();
  r.links = links_s() - l0;
  if (c) c->hand_over_forces();
  const auto t3 = Clock::now();
  if (c) c->dem_substeps();
  const auto t4 = Clock::now();
  r.mapping = seconds(t0, t1);
  r.fluid_step = seconds(t1, t2);
  r.forces = seconds(t2, t3);
  r.dem = seconds(t3, t4);
  // The domain boundaries alone, on the shadow (their cost does not depend on the values), in the
  // scheme's alternation: after an even AA sweep the ghost fill, else apply().
  double* target = f.in_place() ? shadow_.cur_base() : shadow_.next_base();
  for (const auto& b : f.boundaries()) {
    if (dynamic_cast<const coupling::ParticleBoundary*>(b.get()) != nullptr) continue;
    const auto a = Clock::now();
    if (f.in_place() && !shadow_odd_)
      b->fill_ghosts(lat, target, f.gx(), f.gy());
    else
      b->apply(lat, target, f.gx(), f.gy());
    r.boundaries += seconds(a, Clock::now());
  }
  shadow_odd_ = !shadow_odd_;
  r.collide_stream = std::max(0.0, r.fluid_step - r.links - r.boundaries);
  return r;
}

bool same_state(const Scene& a, const Scene& b) {
  const lb::Lattice& la = a.fluid->lattice();
  const lb::Lattice& lb_ = b.fluid->lattice();
  if (la.nx() != lb_.nx() || la.ny() != lb_.ny()) return false;
  double fa[lb::D2Q9::Q], fb[lb::D2Q9::Q];
  for (int j = 0; j < la.ny(); ++j)
    for (int i = 0; i < la.nx(); ++i) {
      a.fluid->populations(i, j, fa);
      b.fluid->populations(i, j, fb);
      if (std::memcmp(fa, fb, sizeof fa) != 0) return false;
    }
  if (bool(a.engine) != bool(b.engine)) return false;
  if (!a.engine) return true;
  if (a.engine->size() != b.engine->size()) return false;
  const auto eq = [](std::span<const double> x, std::span<const double> y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
  };
  return eq(a.engine->x(), b.engine->x()) && eq(a.engine->y(), b.engine->y()) && eq(a.engine->vx(), b.engine->vx()) &&
         eq(a.engine->vy(), b.engine->vy()) && eq(a.engine->omega(), b.engine->omega()) &&
         eq(a.engine->theta(), b.engine->theta());
}

}  // namespace lbde::bench
