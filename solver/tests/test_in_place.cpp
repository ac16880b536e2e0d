// The in-place AA storage (Storage::in_place) against the two-lattice push scheme: the same bits
// at every step, for every boundary operator and their corners, with and without a body force,
// with one and several threads; checkpoints taken in either AA layout; the switch back to two
// lattices when a boundary without an in-place form is added.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>

#include "fluid_fixtures.hpp"

using namespace lbde;
using namespace lbde::lb;

namespace {

using Bcs = std::vector<std::unique_ptr<Boundary>>;

struct Scene {
  const char* name;
  int nx, ny;
  bool trt;
  double gx, gy;
  std::function<Bcs(int, int)> bcs;
};

std::unique_ptr<Fluid> build(const Scene& s, Storage storage) {
  auto sweep = s.trt ? make_trt_sweep(0.9, 3.0 / 16) : make_bgk_sweep(0.7);
  auto f = std::make_unique<Fluid>(s.nx, s.ny, std::move(sweep), s.bcs(s.nx, s.ny), s.gx, s.gy, storage);
  // A non-uniform start, so that every direction carries a different value.
  f->init_equilibrium([&](int i, int j, double& rho, double& ux, double& uy) {
    rho = 1.0 + 0.01 * std::sin(0.7 * i + 0.3 * j);
    ux = 0.02 * std::cos(0.5 * j + 0.1 * i);
    uy = 0.015 * std::sin(0.4 * i - 0.2 * j);
  });
  return f;
}

::testing::AssertionResult same(const Fluid& a, const Fluid& b) {
  for (int j = 0; j < a.lattice().ny(); ++j)
    for (int i = 0; i < a.lattice().nx(); ++i) {
      double fa[9], fb[9];
      a.populations(i, j, fa);
      b.populations(i, j, fb);
      if (std::memcmp(fa, fb, sizeof fa) != 0)
        return ::testing::AssertionFailure() << "node " << i << "," << j << " differs after " << a.steps() << " steps";
    }
  return ::testing::AssertionSuccess();
}

Bcs zou_he_velocity(Side side, int length, double u) {
  Bcs v;
  v.push_back(std::make_unique<ZouHeBoundary>(
      ZouHeBoundary::velocity(side, std::vector<double>(length, u), std::vector<double>(length, 0.0))));
  return v;
}

std::vector<Scene> setups() {
  std::vector<Scene> v;
  v.push_back({"doubly periodic, BGK, forced", 24, 18, false, 1e-5, -2e-6,
               [](int, int) { return test::boundaries(std::make_unique<PeriodicBoundary>(true, true)); }});
  v.push_back({"doubly periodic, TRT", 17, 20, true, 0.0, 0.0,
               [](int, int) { return test::boundaries(std::make_unique<PeriodicBoundary>(true, true)); }});
  v.push_back({"periodic x, walls (bottom at rest, top moving), forced", 20, 14, false, 2e-5, 0.0, [](int, int) {
                 return test::boundaries(std::make_unique<PeriodicBoundary>(true, false),
                                         std::make_unique<WallBoundary>(Side::Bottom),
                                         std::make_unique<WallBoundary>(Side::Top, 0.02, 0.0));
               }});
  v.push_back({"periodic y, walls left and right (moving)", 13, 22, true, 0.0, 1e-5, [](int, int) {
                 return test::boundaries(std::make_unique<PeriodicBoundary>(false, true),
                                         std::make_unique<WallBoundary>(Side::Left, 0.0, 0.01),
                                         std::make_unique<WallBoundary>(Side::Right, 0.0, -0.01));
               }});
  v.push_back({"Zou-He pressure ends, walls (top moving), forced", 26, 12, true, 1e-5, 0.0, [](int, int) {
                 return test::boundaries(std::make_unique<ZouHeBoundary>(ZouHeBoundary::pressure(Side::Left, 1.003)),
                                         std::make_unique<ZouHeBoundary>(ZouHeBoundary::pressure(Side::Right, 1.0)),
                                         std::make_unique<WallBoundary>(Side::Bottom),
                                         std::make_unique<WallBoundary>(Side::Top, 0.01, 0.0));
               }});
  v.push_back({"Zou-He velocity inlet bottom, pressure top, walls", 14, 25, false, 0.0, 0.0, [](int nx, int) {
                 Bcs b;
                 b.push_back(std::make_unique<ZouHeBoundary>(ZouHeBoundary::velocity(
                     Side::Bottom, std::vector<double>(nx, 0.003), std::vector<double>(nx, 0.02))));
                 b.push_back(std::make_unique<ZouHeBoundary>(ZouHeBoundary::pressure(Side::Top, 1.0)));
                 b.push_back(std::make_unique<WallBoundary>(Side::Left));
                 b.push_back(std::make_unique<WallBoundary>(Side::Right));
                 return b;
               }});
  v.push_back({"walls all round, top moving (cavity)", 16, 16, false, 0.0, 0.0, [](int, int) {
                 return test::boundaries(std::make_unique<WallBoundary>(Side::Left), std::make_unique<WallBoundary>(Side::Right),
                                         std::make_unique<WallBoundary>(Side::Bottom),
                                         std::make_unique<WallBoundary>(Side::Top, 0.05, 0.0));
               }});
  // Large enough for the threaded sweep (>= 16384 nodes).
  v.push_back({"doubly periodic 160 x 128 (threaded sweep), forced", 160, 128, false, 1e-6, 1e-6,
               [](int, int) { return test::boundaries(std::make_unique<PeriodicBoundary>(true, true)); }});
  v.push_back({"channel 150 x 120 (threaded sweep), velocity inlet", 150, 120, true, 0.0, 0.0, [](int, int ny) {
                 Bcs b = zou_he_velocity(Side::Left, ny, 0.01);
                 b.push_back(std::make_unique<ZouHeBoundary>(ZouHeBoundary::pressure(Side::Right, 1.0)));
                 b.push_back(std::make_unique<WallBoundary>(Side::Bottom));
                 b.push_back(std::make_unique<WallBoundary>(Side::Top));
                 return b;
               }});
  return v;
}

}  // namespace

TEST(InPlace, AutomaticStorageChoosesInPlaceForDomainBoundaries) {
  for (const Scene& s : setups()) {
    EXPECT_TRUE(build(s, Storage::automatic)->in_place()) << s.name;
    EXPECT_FALSE(build(s, Storage::two_lattice)->in_place()) << s.name;
  }
}

TEST(InPlace, SameBitsAsTwoLatticesAtEveryStep) {
  for (const Scene& s : setups()) {
    SCOPED_TRACE(s.name);
    auto aa = build(s, Storage::in_place), two = build(s, Storage::two_lattice);
    ASSERT_TRUE(aa->in_place());
    ASSERT_FALSE(two->in_place());
    const int steps = s.nx * s.ny > 10000 ? 21 : 151;  // odd: ends in the swapped layout
    for (int n = 0; n < steps; ++n) {
      aa->step();
      two->step();
      ASSERT_TRUE(same(*aa, *two));
    }
    // Moments, totals and the divergence scan read either layout.
    MacroFields ma, mb;
    aa->fields(ma);
    two->fields(mb);
    EXPECT_EQ(ma.rho, mb.rho);
    EXPECT_EQ(ma.ux, mb.ux);
    double m1, x1, y1, m2, x2, y2;
    aa->totals(m1, x1, y1);
    two->totals(m2, x2, y2);
    EXPECT_EQ(m1, m2);
    EXPECT_EQ(x1, x2);
    EXPECT_EQ(aa->first_unbounded(0.5, nullptr), two->first_unbounded(0.5, nullptr));
    EXPECT_EQ(aa->first_unbounded(1e-4, nullptr), two->first_unbounded(1e-4, nullptr));
  }
}

TEST(InPlace, CheckpointInEitherLayoutResumesBitwise) {
  const Scene s = setups()[4];
  for (int at : {40, 41}) {  // natural and swapped layout at the save
    auto ref = build(s, Storage::in_place);
    for (int n = 0; n < 100; ++n) ref->step();
    auto first = build(s, Storage::in_place);
    for (int n = 0; n < at; ++n) first->step();
    std::stringstream buf;
    first->save_state(buf);
    auto resumed = build(s, Storage::in_place);
    resumed->load_state(buf);
    for (int n = at; n < 100; ++n) resumed->step();
    EXPECT_TRUE(same(*ref, *resumed)) << "saved after " << at << " steps";
    std::stringstream again;
    first->save_state(again);
    auto other = build(s, Storage::two_lattice);
    EXPECT_THROW(other->load_state(again), std::runtime_error);  // the storage is part of the state
  }
}

namespace {
// A boundary operator without an in-place form that does nothing (stands for the disk links).
struct NoOpBoundary final : Boundary {
  void apply(const Lattice&, double*, double, double) override {}
  BoundaryStage stage() const override { return BoundaryStage::Open; }
  std::string describe() const override { return "no-op"; }
};
}  // namespace

TEST(InPlace, AddingABoundaryWithoutInPlaceFormSwitchesToTwoLattices) {
  const Scene s = setups()[2];
  for (int at : {10, 11}) {
    auto aa = build(s, Storage::automatic), two = build(s, Storage::two_lattice);
    for (int n = 0; n < at; ++n) {
      aa->step();
      two->step();
    }
    aa->add_boundary(std::make_unique<NoOpBoundary>());
    two->add_boundary(std::make_unique<NoOpBoundary>());
    EXPECT_FALSE(aa->in_place());
    EXPECT_TRUE(same(*aa, *two));
    for (int n = 0; n < 30; ++n) {
      aa->step();
      two->step();
    }
    EXPECT_TRUE(same(*aa, *two));
  }
  auto forced = build(s, Storage::in_place);
  EXPECT_THROW(forced->add_boundary(std::make_unique<NoOpBoundary>()), std::invalid_argument);
  Bcs b;
  b.push_back(std::make_unique<NoOpBoundary>());
  EXPECT_THROW(Fluid(8, 8, make_bgk_sweep(0.8), std::move(b), 0.0, 0.0, Storage::in_place), std::invalid_argument);
}

TEST(InPlace, SetEquilibriumInTheSwappedLayout) {
  const Scene s = setups()[0];
  auto aa = build(s, Storage::in_place), two = build(s, Storage::two_lattice);
  aa->step();  // swapped
  two->step();
  aa->set_equilibrium(3, 0, 1.02, 0.01, -0.02);  // an edge node: some of its populations sit in the halo
  two->set_equilibrium(3, 0, 1.02, 0.01, -0.02);
  EXPECT_TRUE(same(*aa, *two));
  for (int n = 0; n < 5; ++n) {
    aa->step();
    two->step();
  }
  EXPECT_TRUE(same(*aa, *two));
}
