// Checkpoint/restart of the fluid: run(n); save; load into a fresh fluid; run(m) is bitwise
// identical to run(n + m), and a damaged state is refused.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <vector>

#include "fluid_fixtures.hpp"

using namespace lbde;
using namespace lbde::lb;

namespace {
std::unique_ptr<Fluid> channel() {
  auto f = std::make_unique<Fluid>(
      24, 12, make_trt_sweep(0.9, 0.25),
      test::boundaries(std::make_unique<ZouHeBoundary>(ZouHeBoundary::pressure(Side::Left, 1.003)),
                       std::make_unique<ZouHeBoundary>(ZouHeBoundary::pressure(Side::Right, 1.0)),
                       std::make_unique<WallBoundary>(Side::Bottom), std::make_unique<WallBoundary>(Side::Top, 0.01, 0.0)),
      1e-5, 0.0);
  f->init_equilibrium(1.0, 0.0, 0.0);
  return f;
}

void expect_same(const Fluid& a, const Fluid& b) {
  for (int j = 0; j < a.lattice().ny(); ++j)
    for (int i = 0; i < a.lattice().nx(); ++i) {
      double fa[9], fb[9];
      a.populations(i, j, fa);
      b.populations(i, j, fb);
      ASSERT_EQ(std::memcmp(fa, fb, sizeof fa), 0) << "node " << i << "," << j;
    }
  EXPECT_EQ(a.steps(), b.steps());
}
}  // namespace

TEST(FluidState, RestartIsBitwiseIdentical) {
  auto ref = channel();
  for (int s = 0; s < 700; ++s) ref->step();
  auto first = channel();
  for (int s = 0; s < 300; ++s) first->step();
  std::stringstream buf;
  first->save_state(buf);
  auto resumed = channel();
  resumed->load_state(buf);
  for (int s = 0; s < 400; ++s) resumed->step();
  expect_same(*ref, *resumed);
}

TEST(FluidState, DamagedStateIsRefused) {
  auto f = channel();
  std::stringstream buf;
  f->save_state(buf);
  const std::string full = buf.str();
  std::stringstream truncated(full.substr(0, full.size() / 2));
  EXPECT_THROW(channel()->load_state(truncated), std::runtime_error);
  std::string bad = full;
  bad[0] ^= 0x5a;
  std::stringstream corrupt(bad);
  EXPECT_THROW(channel()->load_state(corrupt), std::runtime_error);
  Fluid other(10, 12, make_bgk_sweep(0.8), test::boundaries(std::make_unique<PeriodicBoundary>(true, true)));
  std::stringstream again(full);
  EXPECT_THROW(other.load_state(again), std::runtime_error);
}

// row_moments (the monitors' and fields' one pass per row) gives node(i, j)'s bits in either layout
// of the in-place storage (after an odd and after an even number of steps), with a body force.
TEST(FluidState, RowMomentsAreNodeMomentsBitwise) {
  auto f = channel();
  for (int steps : {37, 38}) {
    while (f->steps() < steps) f->step();
    std::vector<Moments> row(static_cast<std::size_t>(f->lattice().nx()));
    for (int j = 0; j < f->lattice().ny(); ++j) {
      f->row_moments(j, row.data());
      for (int i = 0; i < f->lattice().nx(); ++i) {
        const Moments m = f->node(i, j);
        ASSERT_EQ(std::memcmp(&m, &row[std::size_t(i)], sizeof m), 0) << "node " << i << "," << j << " step " << steps;
      }
    }
  }
}
