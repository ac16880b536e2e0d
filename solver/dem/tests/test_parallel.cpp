// dem/parallel.hpp: a session's passes run every block exactly once, on both threads; exceptions
// of either thread end the session cleanly; a 1200-disk packing (below the threshold of the
// per-pass OpenMP loops, so only the session shares its passes) gives the same bits with 1 and 2
// threads, through run() and through step().
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <vector>

#include "dem/engine.hpp"
#include "dem/parallel.hpp"
#include "test_helpers.hpp"

using namespace lbde::dem;
using lbde::dem::detail::kBlock;
using lbde::dem::detail::Workers;

namespace {

int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

}  // namespace

TEST(Parallel, SessionRunsEveryBlockOnceOnBothThreads) {
  Workers w(2);
  const std::size_t n = 7 * kBlock + 100;  // 8 blocks, the last one short
  std::vector<int> hits(n, 0);
  std::vector<int> owner(detail::block_count(n), -1);
  int passes = 0;
  w.session(n, [&] {
    EXPECT_TRUE(w.in_session() || w.threads() < 2);
    for (int pass = 0; pass < 50; ++pass, ++passes)
      w.for_blocks(n, [&](std::size_t blk, std::size_t b, std::size_t e) {
        owner[blk] = thread_id();
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      });
  });
  EXPECT_FALSE(w.in_session());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i], passes) << "item " << i;
#ifdef _OPENMP
  if (omp_get_max_threads() >= 2 && omp_get_thread_limit() >= 2) {
    const std::set<int> who(owner.begin(), owner.end());
    EXPECT_EQ(who.size(), 2u) << "the other thread took no blocks";
    EXPECT_EQ(owner.front(), 0);  // the calling thread takes the first share
    EXPECT_EQ(owner.back(), 1);
  }
#endif
}

TEST(Parallel, ExceptionsOfEitherThreadEndTheSession) {
  Workers w(2);
  const std::size_t n = 4 * kBlock;
  for (const std::size_t bad_block : {std::size_t{0}, std::size_t{3}}) {  // the caller's share, the other's
    bool caught = false;
    try {
      w.session(n, [&] {
        w.for_blocks(n, [&](std::size_t blk, std::size_t, std::size_t) {
          if (blk == bad_block) throw std::runtime_error("block failed");
        });
        ADD_FAILURE() << "for_blocks did not rethrow";
      });
    } catch (const std::runtime_error& e) {
      caught = std::string(e.what()) == "block failed";
    }
    EXPECT_TRUE(caught) << "block " << bad_block;
    EXPECT_FALSE(w.in_session());
  }
  // both shares fail in one pass: one exception propagates, and none is left for a later pass
  EXPECT_THROW(w.session(n, [&] {
    w.for_blocks(n, [&](std::size_t blk, std::size_t, std::size_t) {
      if (blk == 0 || blk == 3) throw std::runtime_error("both failed");
    });
  }), std::runtime_error);
  EXPECT_NO_THROW(w.session(n, [&] { w.for_blocks(n, [](std::size_t, std::size_t, std::size_t) {}); }));
  EXPECT_THROW(w.session(n, [] { throw std::logic_error("serial part failed"); }), std::logic_error);
  std::atomic<int> blocks{0};  // the workers still serve a new session
  w.session(n, [&] { w.for_blocks(n, [&](std::size_t, std::size_t, std::size_t) { ++blocks; }); });
  EXPECT_EQ(blocks.load(), 4);
}

namespace {

std::vector<double> small_packing(int threads, bool single_steps) {
  MaterialParams m = test_util::basic_material(1e8, 0.4, 25.0, -20.0, 20.0);  // weak bonds: some break
  m.restitution = 0.5;
  EngineOptions o;
  o.num_threads = threads;
  Engine e(m, o);
  test_util::add_hex_packing(e, 40, 30, 0.005, 2650.0, -0.05, 0.08, 3);  // 1200 disks: 19 blocks
  e.bond_touching(0.0);
  e.add_wall(Wall::bottom(-0.01));
  e.set_gravity(0.0, -9.81);
  for (std::size_t i = 0; i < e.size(); i += 5) e.set_velocity(i, 0.2, -0.4);
  const double dt = 0.5 * e.critical_time_step().dt_allowed;
  if (single_steps)
    for (int s = 0; s < 400; ++s) e.step(dt);
  else
    e.run(400, dt);
  std::vector<double> s;
  for (auto span : {e.x(), e.y(), e.vx(), e.vy(), e.omega(), e.force_x(), e.torque()}) s.insert(s.end(), span.begin(), span.end());
  const auto en = e.energies();
  s.insert(s.end(), {en.kinetic(), en.elastic(), en.dissipated_viscous, double(en.n_bonds), e.wall_force_y(0)});
  EXPECT_GT(en.bonds_broken_shear + en.bonds_broken_tensile, 0);
  return s;
}

}  // namespace

TEST(Parallel, SmallPackingSameBitsWithOneAndTwoThreads) {
  static_assert(40 * 30 < detail::kParallelMinItems);
  const auto ref = small_packing(1, false);
  EXPECT_TRUE(test_util::bitwise_equal(ref, small_packing(2, false))) << "run(), 2 threads";
  EXPECT_TRUE(test_util::bitwise_equal(ref, small_packing(2, true))) << "step(), 2 threads";
  EXPECT_TRUE(test_util::bitwise_equal(ref, small_packing(1, true))) << "step(), 1 thread";
}
