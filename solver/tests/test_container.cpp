// Unit tests of the circular container (coupling/container_boundary.*, scene [container]): its links
// and wall distances against direct geometry, the exact momentum exchange, mass conservation of a
// closed container at rest, a container at rest keeping fluid at rest, the same bits in place and
// with two lattices, and the scene's container keys (errors, --set, a fluid-only model).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>

#include <unistd.h>

#include "coupling/container_boundary.hpp"
#include "fluid_fixtures.hpp"
#include "scene/scene.hpp"
#include "scene/scene_error.hpp"
#include "sim/model.hpp"

using namespace lbde;

namespace {
constexpr int kN = 34;
const coupling::ContainerGeometry kGeom{16.37, 16.81, 14.23, 0.0};

struct Box {
  std::unique_ptr<lb::Fluid> fluid;
  coupling::ContainerBoundary* wall = nullptr;
};

Box make_box(const coupling::ContainerGeometry& g, coupling::BounceBack scheme, lb::Storage storage = lb::Storage::automatic) {
  Box b;
  b.fluid = std::make_unique<lb::Fluid>(kN, kN, lb::make_bgk_sweep(0.8),
                                        test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)), 0.0, 0.0,
                                        storage);
  b.wall = &static_cast<coupling::ContainerBoundary&>(
      b.fluid->add_boundary(std::make_unique<coupling::ContainerBoundary>(b.fluid->lattice(), g, scheme)));
  return b;
}

// A swirling, compressible initial state inside the circle (rest outside).
void init_swirl(lb::Fluid& f, const coupling::ContainerGeometry& g) {
  f.init_equilibrium([&](int i, int j, double& rho, double& ux, double& uy) {
    const double dx = i - g.x, dy = j - g.y, s = std::exp(-(dx * dx + dy * dy) / 40.0);
    rho = 1.0 + 0.01 * s * std::cos(0.3 * i);
    ux = -0.03 * dy * s / 4 + 0.01 * s;
    uy = 0.03 * dx * s / 4;
  });
}

// Mass and momentum over the fluid nodes (inside the circle), compensated sums (long double).
void totals(const lb::Fluid& f, const coupling::ContainerBoundary& w, double& m, double& jx, double& jy) {
  long double sm = 0, sx = 0, sy = 0;
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      if (!w.fluid(i, j)) continue;
      double p[9];
      f.populations(i, j, p);
      for (int k = 0; k < 9; ++k) {
        sm += p[k];
        sx += (long double)p[k] * lb::D2Q9::ex[k];
        sy += (long double)p[k] * lb::D2Q9::ey[k];
      }
    }
  m = double(sm), jx = double(sx), jy = double(sy);
}
}  // namespace

class ContainerScheme : public ::testing::TestWithParam<coupling::BounceBack> {};
INSTANTIATE_TEST_SUITE_P(BounceBack, ContainerScheme,
                         ::testing::Values(coupling::BounceBack::simple, coupling::BounceBack::bouzidi),
                         [](const auto& info) { return info.param == coupling::BounceBack::simple ? "simple" : "bouzidi"; });

// Every link (fluid node strictly inside, neighbour along e_k not) once, none other; its q the
// crossing of the link with the circle found by bisection on |x + s e_k - c| = r.
TEST_P(ContainerScheme, LinksAndWallDistancesMatchDirectGeometry) {
  const Box b = make_box(kGeom, GetParam());
  std::set<std::tuple<int, int, int>> expect;
  const auto inside = [](double x, double y) {
    const double dx = x - kGeom.x, dy = y - kGeom.y;
    return dx * dx + dy * dy < kGeom.r * kGeom.r;
  };
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i)
      for (int k = 1; k < 9; ++k)
        if (inside(i, j) && !inside(i + lb::D2Q9::ex[k], j + lb::D2Q9::ey[k])) expect.insert({i, j, k});
  ASSERT_EQ(b.wall->links().size(), expect.size());
  EXPECT_GT(expect.size(), 200u);
  double worst = 0;
  for (const auto& L : b.wall->links()) {
    EXPECT_TRUE(expect.count({L.i, L.j, L.k})) << L.i << " " << L.j << " " << L.k;
    if (GetParam() == coupling::BounceBack::simple) {
      EXPECT_EQ(L.q, 0.5);
      continue;
    }
    ASSERT_TRUE(L.interpolated);  // a circle of radius 14: every second node is fluid
    double lo = 0, hi = 1;        // inside at s = 0, outside at s = 1
    for (int it = 0; it < 200; ++it) {
      const double s = 0.5 * (lo + hi);
      (inside(L.i + s * lb::D2Q9::ex[L.k], L.j + s * lb::D2Q9::ey[L.k]) ? lo : hi) = s;
    }
    worst = std::max(worst, std::abs(L.q - 0.5 * (lo + hi)));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(b.wall->fallback_links(), 0u);
}

// The fluid's momentum change in one step is minus the force the links give the wall, to round-off
// (Ladd 1994: F = (f_k + f_o) e_k is the momentum through the link), the wall rotating.
TEST_P(ContainerScheme, MomentumExchangeIsExact) {
  coupling::ContainerGeometry g = kGeom;
  g.omega = 0.004;
  Box b = make_box(g, GetParam());
  init_swirl(*b.fluid, g);
  double m0, x0, y0, m1, x1, y1;
  for (int s = 0; s < 20; ++s) b.fluid->step();
  totals(*b.fluid, *b.wall, m0, x0, y0);
  b.fluid->step();
  totals(*b.fluid, *b.wall, m1, x1, y1);
  EXPECT_GT(std::abs(b.wall->torque()), 1e-4);
  EXPECT_NEAR(x1 - x0, -b.wall->fx(), 1e-13);
  EXPECT_NEAR(y1 - y0, -b.wall->fy(), 1e-13);
  EXPECT_NEAR(m1 - m0, b.wall->link_mass(), 1e-13);
}

// A closed container at rest, simple bounce-back: each link returns exactly what it took (link mass
// 0 at every step), and the fluid's mass over 2000 steps of a swirling, compressible flow changes
// only by the collision's round-off, below steps x eps relative (measured 1.4e-13 < 4.4e-13).
TEST(Container, ClosedContainerAtRestConservesMass) {
  Box b = make_box(kGeom, coupling::BounceBack::simple);
  init_swirl(*b.fluid, kGeom);
  double m0, jx, jy, m1;
  totals(*b.fluid, *b.wall, m0, jx, jy);
  for (int s = 0; s < 2000; ++s) {
    b.fluid->step();
    ASSERT_EQ(b.wall->link_mass(), 0.0);
  }
  totals(*b.fluid, *b.wall, m1, jx, jy);
  EXPECT_LT(std::abs(m1 / m0 - 1), 2000 * std::numeric_limits<double>::epsilon());
}

// A container at rest with the fluid at rest: the fluid stays at rest (both schemes, both storages).
TEST_P(ContainerScheme, ContainerAtRestKeepsFluidAtRest) {
  for (auto storage : {lb::Storage::two_lattice, lb::Storage::in_place}) {
    Box b = make_box(kGeom, GetParam(), storage);
    b.fluid->init_equilibrium(1.0, 0.0, 0.0);
    for (int s = 0; s < 300; ++s) b.fluid->step();
    double worst_u = 0, worst_rho = 0;
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        if (!b.wall->fluid(i, j)) continue;
        const lb::Moments m = b.fluid->node(i, j);
        worst_u = std::max(worst_u, std::hypot(m.ux, m.uy));
        worst_rho = std::max(worst_rho, std::abs(m.rho - 1));
      }
    EXPECT_LT(worst_u, 1e-15);
    EXPECT_LT(worst_rho, 1e-14);
    EXPECT_LT(std::abs(b.wall->torque()), 1e-14);
  }
}

// The rotating container gives the same bits in place (AA pattern, fill_ghosts) and with two lattices.
TEST_P(ContainerScheme, InPlaceAndTwoLatticesGiveTheSameBits) {
  coupling::ContainerGeometry g = kGeom;
  g.omega = -0.003;
  Box a = make_box(g, GetParam(), lb::Storage::two_lattice), c = make_box(g, GetParam(), lb::Storage::in_place);
  ASSERT_TRUE(c.fluid->in_place());
  init_swirl(*a.fluid, g);
  init_swirl(*c.fluid, g);
  for (int s = 0; s < 50; ++s) {
    a.fluid->step();
    c.fluid->step();
    ASSERT_EQ(a.wall->torque(), c.wall->torque()) << "step " << s;
  }
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      if (!a.wall->fluid(i, j)) continue;
      double p[9], q[9];
      a.fluid->populations(i, j, p);
      c.fluid->populations(i, j, q);
      for (int k = 0; k < 9; ++k) ASSERT_EQ(p[k], q[k]);
    }
}

// --- the scene's [container] ------------------------------------------------------------------
namespace {
const char* kScene = R"(
[domain]
lx = 1e-3
ly = 1e-3
nx = 20
[fluid]
nu = 1e-6
[collision]
lambda = 0.8
[boundary.left]
type = "wall"
[boundary.right]
type = "wall"
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[container]
x = 5e-4
y = 5e-4
radius = 4e-4
omega = 2.0
[run]
steps = 3
)";
std::string scene_file() {
  // one file per process: test runs of two build trees (CI, a sanitizer build) may share the temp folder
  const auto path = std::filesystem::temp_directory_path() / ("lbde_container_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << kScene;
  return path.string();
}
std::string message(const std::vector<std::string>& o) {
  try {
    scene::load_scene(scene_file(), o);
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Container, SceneErrorsNameFileKeyAndReason) {
  const std::string f = scene_file();
  EXPECT_EQ(message({}), "no error");
  const std::string r0 = message({"container.radius=0"});
  EXPECT_EQ(r0.rfind(f + ": key 'container.radius': must be > 0", 0), 0u) << r0;
  EXPECT_NE(message({"container.radius=-1e-4"}).find("key 'container.radius': must be > 0"), std::string::npos);
  // 5e-4 + 4.6e-4 > 1e-3 - h (h = 5e-5): the circle leaves the box
  const std::string out = message({"container.radius=4.6e-4"});
  EXPECT_NE(out.find("key 'container.radius'"), std::string::npos) << out;
  EXPECT_NE(out.find("must lie inside the box"), std::string::npos) << out;
  EXPECT_NE(message({"container.x=2e-4"}).find("key 'container.radius'"), std::string::npos);
  EXPECT_NE(message({"container.y=-1e-4"}).find("key 'container.y'"), std::string::npos);
  EXPECT_NE(message({"container.radius=\"big\""}).find("key 'container.radius': expected a number"), std::string::npos);
  EXPECT_NE(message({"container.bounce_back=\"ladd\""}).find("key 'container.bounce_back'"), std::string::npos);
  EXPECT_NE(message({"container.omega=1e6"}).find("key 'container.omega'"), std::string::npos);
  EXPECT_NE(message({"container.colour=1"}).find("key 'container.colour': unknown key"), std::string::npos);
}

TEST(Container, SetReachesTheContainerKeysAndAFluidOnlyModelHasNoParticles) {
  const scene::Scene sc = scene::load_scene(scene_file(), {"container.omega=-1.5", "container.bounce_back=bouzidi"});
  ASSERT_TRUE(sc.container.present);
  EXPECT_DOUBLE_EQ(sc.container.omega, -1.5);
  EXPECT_EQ(sc.container.bounce_back, scene::BounceBack::bouzidi);
  sim::Model model(sc);
  EXPECT_EQ(model.engine(), nullptr);
  EXPECT_EQ(model.coupler(), nullptr);
  ASSERT_NE(model.container(), nullptr);
  EXPECT_NEAR(model.container()->geometry().r, 8.0, 1e-12);                    // 4e-4 m / 5e-5 m
  EXPECT_NEAR(model.container()->geometry().omega, -1.5 * model.dt(), 1e-18);  // rad per LB step
  EXPECT_EQ(model.solid_mask(), model.container()->mask().data());
  for (int s = 0; s < 3; ++s) model.step();
  EXPECT_GT(model.container()->torque(), 0.0);  // the fluid resists the clockwise wall: its torque on it is counter-clockwise
}

// A disk rotating inside a rotating container (a coupled model): the state saved after 40 steps and
// loaded into another model continues with the same bits (the container's links come from the
// scene; the solid mask of disks and container is rebuilt on load).
TEST(Container, CoupledModelWithContainerRoundTripContinuesBitwise) {
  const std::string extra = R"(
[dem]
kn_over_d = 1.0e4
[[particles]]
x = 5e-4
y = 5e-4
radius = 1.5e-4
omega = 3.0
motion = "imposed"
[coupling]
bounce_back = "bouzidi"
)";
  const scene::Scene sc = scene::load_scene_text(std::string(kScene) + extra, "test.toml", {"container.bounce_back=bouzidi"});
  sim::Model a(sc);
  ASSERT_NE(a.coupler(), nullptr);
  ASSERT_NE(a.container(), nullptr);
  for (int s = 0; s < 40; ++s) a.step();
  std::stringstream state(std::ios::in | std::ios::out | std::ios::binary);
  a.save_state(state);
  sim::Model b(sc);
  b.step();
  b.load_state(state);
  const auto same = [&] {
    const int nx = a.fluid()->lattice().nx(), ny = a.fluid()->lattice().ny();
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = std::size_t(i) + std::size_t(nx) * j;
        ASSERT_EQ(a.solid_mask()[c], b.solid_mask()[c]);
        if (a.solid_mask()[c] >= 0) continue;
        double p[9], q[9];
        a.fluid()->populations(i, j, p);
        b.fluid()->populations(i, j, q);
        for (int k = 0; k < 9; ++k) ASSERT_EQ(p[k], q[k]) << i << " " << j << " " << k;
      }
  };
  same();
  for (int s = 0; s < 40; ++s) a.step(), b.step();
  same();
  EXPECT_EQ(a.container()->torque(), b.container()->torque());
  EXPECT_NE(a.container()->torque(), 0.0);
  // the disk's nodes are solid in the combined mask, the container's outside too
  const int nx = a.fluid()->lattice().nx();
  EXPECT_GE(a.solid_mask()[std::size_t(nx / 2) + std::size_t(nx) * (nx / 2)], 0);
  EXPECT_GE(a.solid_mask()[0], 0);
}
