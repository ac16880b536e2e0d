// The collide-stream sweep's two store paths write the same bits everywhere (nodes and halo), and
// the LB state after N steps is bitwise identical with 1 and 2 threads (fluid alone and coupled).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "bench/scenes.hpp"
#include "lb/collide_stream.hpp"
#include "lb/equilibrium.hpp"
#include "lb/populations.hpp"

using namespace lbde;

namespace {

void set_threads(int t) {
#ifdef _OPENMP
  omp_set_num_threads(t);
#else
  (void)t;
#endif
}

// One sweep from a random off-equilibrium state (halo included) into an array filled with a sentinel,
// so that the comparison also covers every entry the sweep must leave alone.
std::vector<double> sweep_once(const lb::CollideStream& sweep, const lb::Lattice& lat, double gx, double gy) {
  lb::Populations pop(lat);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  const std::size_t n = lat.padded_size();
  for (std::size_t p = 0; p < n; ++p) {
    double feq[lb::D2Q9::Q];
    lb::equilibria(1.0 + u(rng), u(rng), u(rng), feq);
    for (int k = 0; k < lb::D2Q9::Q; ++k) {
      pop.cur(k)[p] = feq[k] * (1.0 + u(rng));
      pop.next(k)[p] = -7.25;  // sentinel
    }
  }
  sweep.run(lat, pop.cur_base(), pop.next_base(), gx, gy);
  std::vector<double> out(pop.next_base(), pop.next_base() + lb::D2Q9::Q * n);
  return out;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(Sweep, StreamingStoresWriteTheSameBitsAsOrdinaryStores) {
  // Widths around the chunk (256 nodes) and cache line (8 doubles) sizes, and odd heights.
  const int sizes[][2] = {{1, 1}, {2, 3}, {7, 5}, {8, 8}, {9, 4}, {15, 3}, {16, 2}, {31, 7},
                          {255, 3}, {256, 4}, {257, 5}, {300, 6}, {513, 3}, {1030, 2}};
  for (const auto& sz : sizes) {
    const lb::Lattice lat(sz[0], sz[1]);
    for (const bool trt : {false, true})
      for (const bool forced : {false, true}) {
        const double gx = forced ? 1e-5 : 0.0, gy = forced ? -2e-6 : 0.0;
        const auto ord = trt ? lb::make_trt_sweep(0.9, 3.0 / 16, lb::StoreMode::ordinary)
                             : lb::make_bgk_sweep(0.9, lb::StoreMode::ordinary);
        const auto nt = trt ? lb::make_trt_sweep(0.9, 3.0 / 16, lb::StoreMode::streaming)
                            : lb::make_bgk_sweep(0.9, lb::StoreMode::streaming);
        ASSERT_FALSE(ord->streaming(lat));
        ASSERT_TRUE(nt->streaming(lat));
        EXPECT_TRUE(bitwise_equal(sweep_once(*ord, lat, gx, gy), sweep_once(*nt, lat, gx, gy)))
            << sz[0] << " x " << sz[1] << (trt ? " TRT" : " BGK") << (forced ? " forced" : "");
      }
  }
}

TEST(Sweep, RunTimeIsaGivesTheSameBitsAsTheBaseline) {
  // The AVX2 variant (chosen at run time on CPUs with AVX2) does the baseline's operations per lane.
  const lb::Lattice lat(203, 9);
  for (const bool trt : {false, true})
    for (const bool forced : {false, true})
      for (const auto mode : {lb::StoreMode::ordinary, lb::StoreMode::streaming}) {
        const double gx = forced ? 1e-5 : 0.0, gy = forced ? 3e-6 : 0.0;
        const auto a = trt ? lb::make_trt_sweep(0.7, 0.25, mode, lb::KernelIsa::baseline)
                           : lb::make_bgk_sweep(0.7, mode, lb::KernelIsa::baseline);
        const auto b = trt ? lb::make_trt_sweep(0.7, 0.25, mode) : lb::make_bgk_sweep(0.7, mode);
        EXPECT_TRUE(bitwise_equal(sweep_once(*a, lat, gx, gy), sweep_once(*b, lat, gx, gy)))
            << b->isa() << (trt ? " TRT" : " BGK") << (forced ? " forced" : "");
      }
}

TEST(Sweep, TrafficModelCountsWriteAllocate) {
  // 9 reads + 9 writes of 8 B per node; ordinary stores add the write-allocate read (216 B).
  const lb::Lattice lat(1000, 50);
  const double cells = double(lat.cells());
  const double nt = lb::sweep_traffic(lat, true).total() / cells;
  const double ord = lb::sweep_traffic(lat, false).total() / cells;
  EXPECT_GE(nt, 144.0);
  EXPECT_LT(nt, 146.0);  // the partial head and tail lines of each row are written ordinarily
  EXPECT_GE(ord, 216.0);
  EXPECT_LT(ord, 218.0);
  const double aa = lb::sweep_traffic_in_place(lat).total() / cells;  // read once, written back once
  EXPECT_GE(aa, 144.0);
  EXPECT_LT(aa, 146.0);
}

TEST(Determinism, FluidStepsBitwiseIdenticalWithOneAndTwoThreads) {
  // 256 x 128 = 32768 nodes: above the sweep's threading threshold; both store paths of the
  // two-lattice sweep and the in-place (AA) one, ending in its swapped layout (31 steps).
  using lb::Storage;
  using lb::StoreMode;
  const std::pair<StoreMode, Storage> schemes[] = {{StoreMode::ordinary, Storage::two_lattice},
                                                   {StoreMode::streaming, Storage::two_lattice},
                                                   {StoreMode::automatic, Storage::in_place}};
  for (const auto& [mode, storage] : schemes) {
    auto a = bench::make_channel(256, 128, mode, storage), b = bench::make_channel(256, 128, mode, storage);
    ASSERT_EQ(a->fluid->in_place(), storage == Storage::in_place);
    set_threads(1);
    for (int s = 0; s < 31; ++s) a->step();
    set_threads(2);
    for (int s = 0; s < 31; ++s) b->step();
    EXPECT_TRUE(bench::same_state(*a, *b));
    auto c = bench::make_periodic(256, 128, "trt", mode, lb::KernelIsa::automatic, storage);
    auto d = bench::make_periodic(256, 128, "trt", mode, lb::KernelIsa::automatic, storage);
    set_threads(1);
    for (int s = 0; s < 31; ++s) c->step();
    set_threads(2);
    for (int s = 0; s < 31; ++s) d->step();
    EXPECT_TRUE(bench::same_state(*c, *d));
  }
  set_threads(1);
}

TEST(Determinism, InPlaceAndTwoLatticesGiveTheSameBits) {
  set_threads(2);
  auto a = bench::make_channel(256, 128, lb::StoreMode::streaming, lb::Storage::two_lattice);
  auto b = bench::make_channel(256, 128, lb::StoreMode::automatic, lb::Storage::in_place);
  for (int s = 0; s < 31; ++s) {
    a->step();
    b->step();
  }
  EXPECT_TRUE(bench::same_state(*a, *b));
  set_threads(1);
}

TEST(Determinism, CoupledStepsBitwiseIdenticalWithOneAndTwoThreads) {
  auto a = bench::make_het(300, 100, 1), b = bench::make_het(300, 100, 2);
  ASSERT_GT(a->free_disks(), 100u);
  set_threads(1);
  for (int s = 0; s < 5; ++s) a->step();
  set_threads(2);
  for (int s = 0; s < 5; ++s) b->step();
  EXPECT_TRUE(bench::same_state(*a, *b));
  set_threads(1);
}
