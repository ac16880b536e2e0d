// Unit tests of the LB-DE coupling (solver/coupling): the momentum exchange is exact for both
// bounce-back schemes (in a periodic box the fluid momentum lost in one LB step equals the impulse of
// the per-step link forces, to round-off), the exact link-circle intersection, the solid map, the
// documented state of uncovered nodes, Galilean consistency of a co-moving disk, determinism.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "coupling/coupler.hpp"
#include "dem/divergence.hpp"
#include "fluid_fixtures.hpp"
#include "lb/equilibrium.hpp"

using namespace lbde;

namespace {
dem::MaterialParams material() {
  dem::MaterialParams m;
  m.kn_over_d = 1e6;
  m.ks_over_kn = 0.4;
  m.friction_deg = 20;
  return m;
}

// Compensated (Neumaier) sum, so that the momentum balance is not hidden by round-off of the sum.
struct ExactSum {
  long double s = 0, c = 0;
  void add(long double v) {
    const long double t = s + v;
    c += std::fabs(s) >= std::fabs(v) ? (s - t) + v : (v - t) + s;
    s = t;
  }
  double value() const { return double(s + c); }
};

// Fluid momentum over the fluid nodes only, lattice units.
void fluid_momentum(const lb::Fluid& f, const coupling::SolidMap& map, double& jx, double& jy) {
  ExactSum sx, sy;
  for (int j = 0; j < f.lattice().ny(); ++j)
    for (int i = 0; i < f.lattice().nx(); ++i) {
      if (map.solid(i, j)) continue;
      double p[9];
      f.populations(i, j, p);
      for (int k = 0; k < 9; ++k) {
        sx.add(p[k] * lb::D2Q9::ex[k]);
        sy.add(p[k] * lb::D2Q9::ey[k]);
      }
    }
  jx = sx.value();
  jy = sy.value();
}
}  // namespace

class CouplingScheme : public ::testing::TestWithParam<coupling::BounceBack> {};

TEST_P(CouplingScheme, MomentumExchangeIsExactForFixedDisks) {
  const units::UnitConverter uc(1e-3, 1e-6, 0.8, 1000.0);
  lb::Fluid fluid(64, 48, lb::make_bgk_sweep(0.8), test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)));
  fluid.init_equilibrium(1.0, 0.02, 0.005);
  dem::Engine engine(material());
  dem::DiskSpec a;
  a.x = 20.3e-3, a.y = 22.1e-3, a.radius = 7.2e-3, a.density = 2650, a.motion = dem::Motion::fixed;
  engine.add_disk(a);
  a.x = 45.0e-3, a.y = 30.7e-3, a.radius = 5.1e-3;
  engine.add_disk(a);
  coupling::CouplingOptions opt;
  opt.bounce_back = GetParam();
  coupling::Coupler c(fluid, engine, uc, opt);
  c.map();
  const long covered_at_start = c.mass_ledger().nodes_covered;
  double jx0, jy0, jx1, jy1;
  for (int s = 0; s < 50; ++s) {
    fluid_momentum(fluid, c.solid_map(), jx0, jy0);
    c.step();
    fluid_momentum(fluid, c.solid_map(), jx1, jy1);
    const auto& pb = c.particle_boundary();
    const double Fx = pb.fx()[0] + pb.fx()[1], Fy = pb.fy()[0] + pb.fy()[1];
    const double scale = std::abs(Fx) + std::abs(Fy);
    ASSERT_GT(scale, 0.0);
    EXPECT_NEAR((jx0 - jx1) - Fx, 0.0, 1e-12 * scale) << "step " << s;
    EXPECT_NEAR((jy0 - jy1) - Fy, 0.0, 1e-12 * scale) << "step " << s;
  }
  EXPECT_EQ(c.mass_ledger().nodes_covered, covered_at_start);  // fixed disks cover nothing more
  EXPECT_EQ(c.mass_ledger().nodes_uncovered, 0);
  EXPECT_GT(c.particle_boundary().links().size(), 50u);
  if (GetParam() == coupling::BounceBack::bouzidi) {
    // The disks are far apart and from the edges: every link has its second fluid node.
    EXPECT_EQ(c.particle_boundary().fallback_links(), 0u);
    for (const auto& L : c.particle_boundary().links()) EXPECT_TRUE(L.interpolated);
  }
}

// A disk moving with a uniform flow (fluid at rest in the disk's frame) must neither feel a force
// nor disturb the fluid: f^eq(U) is reproduced exactly by both bounce-back rules (Ladd 1994; Bouzidi
// et al. 2001 with the moving-wall term), by the refill of uncovered nodes (f^eq(rho, V_b)) and the
// links of a digitised disk come in opposite pairs.
TEST_P(CouplingScheme, DiskMovingWithAUniformFlowLeavesItUniform) {
  const units::UnitConverter uc(1e-3, 1e-6, 0.8, 1000.0);
  lb::Fluid fluid(80, 40, lb::make_bgk_sweep(0.8), test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)));
  const double U = 0.03, V = 0.011;  // lattice units
  fluid.init_equilibrium(1.0, U, V);
  dem::Engine engine(material());
  dem::DiskSpec a;
  a.x = 25.3e-3, a.y = 19.6e-3, a.radius = 8.3e-3, a.density = 2650, a.motion = dem::Motion::imposed;
  a.vx = uc.velocity_to_si(U), a.vy = uc.velocity_to_si(V);
  engine.add_disk(a);
  coupling::CouplingOptions opt;
  opt.bounce_back = GetParam();
  coupling::Coupler c(fluid, engine, uc, opt);
  c.map();
  for (int s = 0; s < 200; ++s) {
    c.step();
    const auto& pb = c.particle_boundary();
    EXPECT_NEAR(pb.fx()[0], 0.0, 1e-13) << "step " << s;
    EXPECT_NEAR(pb.fy()[0], 0.0, 1e-13) << "step " << s;
  }
  EXPECT_GT(c.mass_ledger().nodes_uncovered, 100);  // it moved over 6 nodes: many were refilled
  double dmax = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 80; ++i) {
      if (c.solid_map().solid(i, j)) continue;
      const lb::Moments m = fluid.node(i, j);
      dmax = std::max({dmax, std::abs(m.rho - 1.0), std::abs(m.ux - U), std::abs(m.uy - V)});
    }
  EXPECT_LT(dmax, 1e-13);
}

INSTANTIATE_TEST_SUITE_P(BounceBack, CouplingScheme,
                         ::testing::Values(coupling::BounceBack::simple, coupling::BounceBack::bouzidi),
                         [](const auto& info) { return info.param == coupling::BounceBack::simple ? "simple" : "bouzidi"; });

TEST(Coupling, LinkWallFractionIsTheExactCircleCrossing) {
  coupling::DiskGeometry g;
  g.resize(1);
  g.x[0] = 10.37, g.y[0] = 9.81, g.r[0] = 4.63;
  int checked = 0;
  for (int j = 3; j < 18; ++j)
    for (int i = 3; i < 18; ++i)
      for (int k = 1; k < 9; ++k) {
        const double dx = i - g.x[0], dy = j - g.y[0];
        const double sx = dx + lb::D2Q9::ex[k], sy = dy + lb::D2Q9::ey[k];
        if (dx * dx + dy * dy < g.r[0] * g.r[0] || sx * sx + sy * sy >= g.r[0] * g.r[0]) continue;
        const double q = coupling::link_wall_fraction(g, 0, i, j, k);
        ASSERT_GE(q, 0.0);
        ASSERT_LT(q, 1.0);
        // The wall point lies on the circle ...
        const double wx = dx + q * lb::D2Q9::ex[k], wy = dy + q * lb::D2Q9::ey[k];
        EXPECT_NEAR(std::hypot(wx, wy), g.r[0], 1e-12);
        // ... and it is the first crossing: the half-way point of [x_FB, x_wall] is outside.
        const double hx = dx + 0.5 * q * lb::D2Q9::ex[k], hy = dy + 0.5 * q * lb::D2Q9::ey[k];
        EXPECT_GE(std::hypot(hx, hy), g.r[0] - 1e-12);
        ++checked;
      }
  EXPECT_GT(checked, 60);  // every boundary link of the disk (88)
  // A horizontal link from r + 0.25 towards the centre meets the circle after a quarter link.
  g.x[0] = -5.25, g.y[0] = 0.0, g.r[0] = 5.0;  // node (0, 0) 5.25 from the centre; link k = 3 (-x)
  EXPECT_NEAR(coupling::link_wall_fraction(g, 0, 0, 0, 3), 0.25, 1e-14);
}

// Uncovered nodes start as f^eq(mean density of the fluid neighbours that were fluid before this
// update, surface velocity V_b = v + omega x r of the disk that left) -- the documented rule of
// Coupler::refill -- and the mass ledger books that density and momentum.
TEST(Coupling, UncoveredNodesStartAtEquilibriumWithTheDiskSurfaceVelocity) {
  const units::UnitConverter uc(1e-3, 1e-6, 0.8, 1000.0);
  lb::Fluid fluid(40, 30, lb::make_bgk_sweep(0.8), test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)));
  fluid.init_equilibrium([](int i, int j, double& r, double& ux, double& uy) {
    r = 1.0 + 0.01 * std::sin(0.3 * i) * std::cos(0.2 * j);  // a density field to average
    ux = 0.01, uy = -0.004;
  });
  dem::Engine engine(material());
  dem::DiskSpec a;
  a.x = 15.2e-3, a.y = 14.7e-3, a.radius = 5.4e-3, a.density = 2650, a.motion = dem::Motion::imposed;
  a.vx = 1e-4, a.vy = -2e-4, a.omega = 3.0;
  engine.add_disk(a);
  coupling::CouplingOptions opt;
  coupling::Coupler c(fluid, engine, uc, opt);
  c.map();
  const coupling::SolidMap before = c.solid_map();
  lb::MacroFields f0;
  fluid.fields(f0);
  engine.set_position(0, 16.9e-3, 13.4e-3);  // jump by more than a node: a crescent is uncovered
  const auto ledger0 = c.mass_ledger();
  c.map();
  const auto& map = c.solid_map();
  const auto& g = c.geometry();
  int uncovered = 0;
  double mass = 0, jx = 0;
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 40; ++i) {
      if (!(before.solid(i, j) && !map.solid(i, j))) continue;
      double rho = 0;
      int n = 0;
      for (int k = 1; k < 9; ++k) {
        const int ni = i + lb::D2Q9::ex[k], nj = j + lb::D2Q9::ey[k];
        if (map.solid(ni, nj) || before.solid(ni, nj)) continue;  // solid now, or uncovered with it
        rho += f0.rho[std::size_t(ni) + 40u * nj];
        ++n;
      }
      rho = n ? rho / n : 1.0;
      double ux, uy;
      g.surface_velocity(0, i, j, ux, uy);
      double p[9];
      fluid.populations(i, j, p);
      for (int k = 0; k < 9; ++k) EXPECT_NEAR(p[k], lb::equilibrium(k, rho, ux, uy), 1e-15) << i << "," << j;
      mass += rho;
      jx += rho * ux;
      ++uncovered;
    }
  EXPECT_GT(uncovered, 5);
  EXPECT_EQ(c.mass_ledger().nodes_uncovered - ledger0.nodes_uncovered, uncovered);
  EXPECT_NEAR(c.mass_ledger().uncovered - ledger0.uncovered, mass, 1e-12);
  EXPECT_NEAR(c.mass_ledger().jx_uncovered - ledger0.jx_uncovered, jx, 1e-14);
  EXPECT_GT(c.mass_ledger().nodes_covered, ledger0.nodes_covered);
}

// Same input, same thread count: bitwise the same forces and fluid (free disks, moving, covering and
// uncovering nodes, both schemes).
TEST(Coupling, CoupledRunsAreBitwiseReproducible) {
  auto run = [](coupling::BounceBack bb, lb::Storage storage, std::vector<double>& out) {
    const units::UnitConverter uc(1e-3, 1e-6, 0.8, 1000.0);
    lb::Fluid fluid(60, 40, lb::make_bgk_sweep(0.8), test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)),
                    0.0, 0.0, storage);
    fluid.init_equilibrium(1.0, 0.04, 0.01);
    dem::Engine engine(material());
    dem::DiskSpec a;
    a.x = 15.1e-3, a.y = 20.3e-3, a.radius = 5.2e-3, a.density = 1200;
    engine.add_disk(a);
    a.x = 33.4e-3, a.y = 18.2e-3, a.radius = 4.1e-3;
    engine.add_disk(a);
    coupling::CouplingOptions opt;
    opt.bounce_back = bb;
    opt.substeps = 4;
    opt.force_dt = true;  // the disks never touch: no contact bounds the DE step
    coupling::Coupler c(fluid, engine, uc, opt);
    c.map();
    EXPECT_EQ(fluid.in_place(), storage == lb::Storage::in_place);  // the disk links have an in-place form
    for (int s = 0; s < 301; ++s) {  // odd: the in-place fluid ends in its swapped layout
      c.step();
      out.push_back(c.step_fx()[0]);
      out.push_back(c.step_fy()[1]);
      out.push_back(c.step_torque()[0]);
    }
    lb::MacroFields f;
    fluid.fields(f);
    out.insert(out.end(), f.ux.begin(), f.ux.end());
    EXPECT_GT(c.mass_ledger().nodes_uncovered, 0);
  };
  for (auto bb : {coupling::BounceBack::simple, coupling::BounceBack::bouzidi}) {
    std::vector<double> a, b, c;
    run(bb, lb::Storage::in_place, a);
    run(bb, lb::Storage::in_place, b);
    run(bb, lb::Storage::two_lattice, c);  // the in-place (AA) and two-lattice schemes: the same bits
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), c.size());
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));  // exact, not approximate
    EXPECT_TRUE(std::equal(a.begin(), a.end(), c.begin()));
  }
}

// The disk links fused into the in-place sweep (lb::RowFusedBoundary::apply_rows, run as soon as a disk's
// rows are swept, by whichever thread) against the same links after the sweep: the same bits, with
// 1 and 2 threads, on a lattice large enough for the threaded sweep (thread seams cross disks).
TEST(Coupling, LinksFusedIntoTheSweepGiveTheSameBitsAsAfterIt) {
  auto run = [](bool fused, int threads, coupling::BounceBack bb, std::vector<double>& out) {
    omp_set_num_threads(threads);
    const units::UnitConverter uc(1e-3, 1e-6, 0.8, 1000.0);
    lb::Fluid fluid(200, 120, lb::make_bgk_sweep(0.8),
                    test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)), 0.0, 0.0,
                    lb::Storage::in_place);
    fluid.set_row_fusion(fused);
    ASSERT_GE(fluid.lattice().cells(), 16384);  // the sweep runs threaded
    fluid.init_equilibrium(1.0, 0.03, 0.012);
    dem::Engine engine(material());
    for (int d = 0; d < 21; ++d) {  // three rows of disks, the middle one across the thread seam (row 60)
      dem::DiskSpec a;
      a.x = 15.3e-3 + 24e-3 * (d % 7), a.y = (30.2e-3 + 0.3e-3 * (d % 3)) * (1 + d / 7), a.radius = 4.5e-3;
      a.density = 1500, a.vx = 1e-4 * (d % 3), a.vy = -1e-4 * (d % 2), a.omega = 0.02 * (d % 4);
      engine.add_disk(a);
    }
    coupling::CouplingOptions opt;
    opt.bounce_back = bb;
    opt.substeps = 2;
    opt.force_dt = true;
    coupling::Coupler c(fluid, engine, uc, opt);
    for (int s = 0; s < 41; ++s) {
      c.step();
      for (std::size_t d = 0; d < engine.size(); ++d) {
        out.push_back(c.step_fx()[d]);
        out.push_back(c.step_fy()[d]);
        out.push_back(c.step_torque()[d]);
      }
    }
    lb::MacroFields f;
    fluid.fields(f);
    out.insert(out.end(), f.ux.begin(), f.ux.end());
    out.insert(out.end(), f.rho.begin(), f.rho.end());
  };
  const int saved = omp_get_max_threads();
  for (auto bb : {coupling::BounceBack::simple, coupling::BounceBack::bouzidi}) {
    std::vector<double> after, fused1, fused2;
    run(false, 1, bb, after);
    run(true, 1, bb, fused1);
    run(true, 2, bb, fused2);
    ASSERT_EQ(after.size(), fused1.size());
    ASSERT_EQ(after.size(), fused2.size());
    EXPECT_TRUE(std::equal(after.begin(), after.end(), fused1.begin()));
    EXPECT_TRUE(std::equal(after.begin(), after.end(), fused2.begin()));
  }
  omp_set_num_threads(saved);
}

// The moving-wall term's density from the sweep's density field (Fluid::keep_density) against the
// links' own sum of the FB node's populations: the same force and torque to round-off, on moving,
// spinning disks (a wrong node or layout in either would differ at the size of the term itself).
TEST(Coupling, DensityFieldOfTheSweepIsTheFbNodesDensity) {
  struct Setup {
    units::UnitConverter uc{1e-3, 1e-6, 0.8, 1000.0};
    lb::Fluid fluid{80, 60, lb::make_bgk_sweep(0.8), test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true))};
    dem::Engine engine{material()};
    std::unique_ptr<coupling::Coupler> c;
    explicit Setup(bool field) {
      std::mt19937 gen(3);
      std::uniform_real_distribution<double> noise(-0.02, 0.02);
      fluid.init_equilibrium([&](int, int, double& rho, double& ux, double& uy) {
        rho = 1.0 + noise(gen), ux = 0.02 + noise(gen), uy = noise(gen);
      });
      dem::DiskSpec a;
      a.x = 30.3e-3, a.y = 28.7e-3, a.radius = 8.2e-3, a.density = 1500, a.vx = 2e-3, a.vy = -1e-3, a.omega = 0.4;
      engine.add_disk(a);
      coupling::CouplingOptions opt;
      opt.substeps = 2;
      opt.force_dt = true;
      c = std::make_unique<coupling::Coupler>(fluid, engine, uc, opt);
      EXPECT_NE(fluid.density(), nullptr);  // the coupler keeps the field
      if (!field) const_cast<coupling::ParticleBoundary&>(c->particle_boundary()).set_density(nullptr);
    }
  };
  Setup with(true), without(false);
  for (int s = 0; s < 8; ++s) {
    with.c->step();
    without.c->step();
    const double fx = with.c->step_fx()[0], fy = with.c->step_fy()[0], tq = with.c->step_torque()[0];
    EXPECT_NEAR(without.c->step_fx()[0], fx, 1e-12 * std::abs(fx) + 1e-18) << s;
    EXPECT_NEAR(without.c->step_fy()[0], fy, 1e-12 * std::abs(fy) + 1e-18) << s;
    EXPECT_NEAR(without.c->step_torque()[0], tq, 1e-12 * std::abs(tq) + 1e-18) << s;
    EXPECT_GT(std::abs(tq), 0.0);
  }
}

TEST(Coupling, TimersCountEveryPart) {
  const units::UnitConverter uc(1e-3, 1e-6, 0.8, 1000.0);
  lb::Fluid fluid(40, 30, lb::make_bgk_sweep(0.8), test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)));
  fluid.init_equilibrium(1.0, 0.02, 0.0);
  dem::Engine engine(material());
  dem::DiskSpec a;
  a.x = 15e-3, a.y = 15e-3, a.radius = 5e-3, a.density = 2650;
  engine.add_disk(a);
  coupling::CouplingOptions opt;
  opt.substeps = 3;
  opt.force_dt = true;  // a single disk: no contact bounds the DE step
  coupling::Coupler c(fluid, engine, uc, opt);
  for (int s = 0; s < 20; ++s) c.step();
  const auto& t = c.timers();
  EXPECT_EQ(t.steps, 20);
  EXPECT_EQ(t.dem_steps, 60);
  for (double v : {t.map_s, t.collide_stream_s, t.forces_s, t.dem_s}) EXPECT_GT(v, 0.0);
}

// Fluid that turned non-finite next to a free disk (before any lattice check saw it) is a
// divergence of the run at that disk, not bad input: the DE's "external force must be finite"
// must never be what a diverging run reports.
TEST(Coupling, NonFiniteFluidLoadOnAFreeDiskIsADivergenceAtThatDisk) {
  const units::UnitConverter uc(1e-3, 1e-6, 0.8, 1000.0);
  lb::Fluid fluid(40, 30, lb::make_bgk_sweep(0.8), test::boundaries(std::make_unique<lb::PeriodicBoundary>(true, true)));
  fluid.init_equilibrium([](int i, int j, double& r, double& ux, double& uy) {
    r = (i == 20 && j == 14) ? std::numeric_limits<double>::quiet_NaN() : 1.0;  // an FB node of the disk
    ux = 0.0, uy = 0.0;
  });
  dem::Engine engine(material());
  dem::DiskSpec a;
  a.x = 15e-3, a.y = 15e-3, a.radius = 5e-3, a.density = 2650;
  engine.add_disk(a);
  coupling::CouplingOptions opt;
  opt.force_dt = true;  // a single disk: no contact bounds the DE step
  coupling::Coupler c(fluid, engine, uc, opt);
  try {
    c.step();
    FAIL() << "a non-finite load was handed to the DEM";
  } catch (const coupling::FluidLoadDiverged& e) {  // a dem::DivergenceError of the fluid
    EXPECT_EQ(e.where(), dem::DivergenceError::Where::particle);
    EXPECT_EQ(e.index(), 0);
    EXPECT_FALSE(std::isfinite(e.value()));
    EXPECT_NE(e.quantity().find("hydrodynamic"), std::string::npos) << e.quantity();
    EXPECT_DOUBLE_EQ(e.x(), 15e-3);
    EXPECT_DOUBLE_EQ(e.y(), 15e-3);
    EXPECT_EQ(e.object(), "disk 0 at (0.015, 0.015) m");
    EXPECT_NE(std::string(e.what()).find("hydrodynamic force x [N] = "), std::string::npos) << e.what();
  }
}

TEST(Coupling, SolidMapCoversExactlyTheNodesInsideTheDisk) {
  coupling::SolidMap map(20, 20);
  coupling::DiskGeometry g;
  g.resize(1);
  g.x[0] = 9.3, g.y[0] = 10.6, g.r[0] = 4.2;
  std::vector<coupling::NodeChange> ch;
  map.update(g, ch);
  int inside = 0;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const bool in = std::hypot(i - 9.3, j - 10.6) < 4.2;
      EXPECT_EQ(map.solid(i, j), in);
      inside += in;
    }
  EXPECT_EQ(int(ch.size()), inside);
  g.x[0] += 1.0;  // moving one node: the changes are the two crescents
  map.update(g, ch);
  int covered = 0, uncovered = 0;
  for (const auto& c : ch) (c.after >= 0 ? covered : uncovered)++;
  EXPECT_GT(covered, 0);
  EXPECT_EQ(covered, uncovered);  // same shape shifted by a whole node
}

// The map after any sequence of moves equals a fresh brute-force map (lowest index wins where disks
// overlap), and the reported changes are exactly the nodes whose owner differs, row-major.
TEST(Coupling, SolidMapUpdatesMatchABruteForceMap) {
  const int nx = 50, ny = 40;
  coupling::SolidMap map(nx, ny);
  coupling::DiskGeometry g;
  g.resize(6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> X(3, nx - 4), Y(3, ny - 4), R(1.5, 6.0), D(-1.3, 1.3);
  for (std::size_t d = 0; d < g.size(); ++d) g.x[d] = X(rng), g.y[d] = Y(rng), g.r[d] = R(rng);
  std::vector<coupling::NodeChange> ch;
  std::vector<std::int32_t> prev(std::size_t(nx) * ny, -1);
  for (int move = 0; move < 30; ++move) {
    if (move == 12) g.active[2] = 0;  // a disk removed (eroded) is unmapped
    map.update(g, ch);
    std::vector<std::int32_t> brute(std::size_t(nx) * ny, -1);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (std::size_t d = 0; d < g.size(); ++d)
          if (g.active[d] && std::hypot(i - g.x[d], j - g.y[d]) < g.r[d]) {
            brute[std::size_t(i) + std::size_t(nx) * j] = std::int32_t(d);
            break;
          }
    EXPECT_EQ(map.owners(), brute) << "move " << move;
    std::size_t expected = 0;
    for (std::size_t c = 0; c < brute.size(); ++c) expected += brute[c] != prev[c];
    EXPECT_EQ(ch.size(), expected);
    for (std::size_t k = 0; k < ch.size(); ++k) {
      const std::size_t c = std::size_t(ch[k].i) + std::size_t(nx) * ch[k].j;
      EXPECT_EQ(ch[k].before, prev[c]);
      EXPECT_EQ(ch[k].after, brute[c]);
      if (k > 0) {
        EXPECT_LT(std::size_t(ch[k - 1].i) + std::size_t(nx) * ch[k - 1].j, c);
      }
    }
    prev = brute;
    for (std::size_t d = 0; d < g.size(); ++d) {
      g.x[d] = std::clamp(g.x[d] + D(rng), 2.0, nx - 3.0);
      g.y[d] = std::clamp(g.y[d] + D(rng), 2.0, ny - 3.0);
    }
  }
}

// The incremental map (disks that moved less than their margin are not re-marked) gives the owners
// and the changes of a full re-map after every update: overlapping disks, moves from 1e-13 to a
// few nodes, disks at rest, circles through nodes (a margin of zero), a disk removed and back.
TEST(Coupling, IncrementalSolidMapEqualsAFullReMap) {
  const int nx = 60, ny = 50;
  coupling::SolidMap inc(nx, ny), full(nx, ny);
  full.set_incremental(false);
  coupling::DiskGeometry g;
  g.resize(40);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> X(4, nx - 5), Y(4, ny - 5), R(1.5, 5.0), U(0, 1);
  for (std::size_t d = 0; d < g.size(); ++d) g.x[d] = X(rng), g.y[d] = Y(rng), g.r[d] = R(rng);
  g.x[0] = 20.0, g.y[0] = 20.0, g.r[0] = 3.0;  // nodes (23, 20), (20, 23), ... lie on the circle
  std::vector<coupling::NodeChange> ci, cf;
  long skipped_possible = 0;
  for (int move = 0; move < 200; ++move) {
    if (move == 50) g.active[5] = 0;
    if (move == 120) g.active[5] = 1;
    inc.update(g, ci);
    full.update(g, cf);
    ASSERT_EQ(inc.owners(), full.owners()) << "update " << move;
    ASSERT_EQ(ci.size(), cf.size()) << "update " << move;
    for (std::size_t k = 0; k < ci.size(); ++k) {
      EXPECT_EQ(ci[k].i, cf[k].i);
      EXPECT_EQ(ci[k].j, cf[k].j);
      EXPECT_EQ(ci[k].before, cf[k].before);
      EXPECT_EQ(ci[k].after, cf[k].after);
    }
    for (std::size_t d = 0; d < g.size(); ++d) {
      const double u = U(rng);
      // most disks creep (down to round-off size), some rest, a few jump
      const double step = u < 0.2 ? 0.0 : u < 0.9 ? std::pow(10.0, -13.0 + 11.0 * U(rng)) : 2.0 * U(rng);
      skipped_possible += step < 1e-3;
      const double a = 6.283185307179586 * U(rng);
      g.x[d] = std::clamp(g.x[d] + step * std::cos(a), 3.0, nx - 4.0);
      g.y[d] = std::clamp(g.y[d] + step * std::sin(a), 3.0, ny - 4.0);
    }
    if (move % 40 == 39) g.r[3] *= 1.0 + 1e-6;  // a radius change moves the circle too
  }
  EXPECT_GT(skipped_possible, 1000);
}

// The incremental link rebuild (only disks near a change are rescanned) finds exactly the links of a
// full rebuild, with the same order, wall distances and fallbacks, after any sequence of moves.
TEST(Coupling, IncrementalLinkRebuildEqualsAFullRebuild) {
  const int nx = 48, ny = 40;
  const lb::Lattice lat(nx, ny);
  coupling::SolidMap map(nx, ny);
  coupling::DiskGeometry g;
  g.resize(7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> X(6, nx - 7), Y(6, ny - 7), R(2.0, 5.0), D(-0.45, 0.45);
  for (std::size_t d = 0; d < g.size(); ++d) g.x[d] = X(rng), g.y[d] = Y(rng), g.r[d] = R(rng);
  std::vector<coupling::NodeChange> ch;
  coupling::ParticleBoundary inc(map, g, coupling::BounceBack::bouzidi);
  for (int move = 0; move < 60; ++move) {
    map.update(g, ch);
    inc.rebuild_links(lat, ch);
    coupling::ParticleBoundary full(map, g, coupling::BounceBack::bouzidi);
    full.rebuild_links(lat, ch);  // first call: every disk scanned
    const auto inc_links = inc.links(), full_links = full.links();
    ASSERT_EQ(inc_links.size(), full_links.size()) << "move " << move;
    ASSERT_EQ(inc.link_count(), inc_links.size());
    for (std::size_t k = 0; k < full_links.size(); ++k) {
      const auto &a = inc_links[k], &b = full_links[k];
      EXPECT_TRUE(a.p == b.p && a.k == b.k && a.disk == b.disk && a.q == b.q && a.interpolated == b.interpolated &&
                  a.second_fluid == b.second_fluid)
          << "move " << move << " link " << k;
    }
    EXPECT_EQ(inc.fallback_links(), full.fallback_links());
    for (std::size_t d = 0; d < g.size(); ++d) {
      g.x[d] = std::clamp(g.x[d] + D(rng), 5.0, nx - 6.0);
      g.y[d] = std::clamp(g.y[d] + D(rng), 5.0, ny - 6.0);
    }
  }
}
