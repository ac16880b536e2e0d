#pragma once
// Fixed-size blocks for deterministic parallel loops and reductions: the partition into blocks
// does not depend on the thread count, and block results are combined serially in block order,
// so every sum is bitwise identical for any number of threads.
//
// Two ways of running the blocks on several threads:
//  - a session (Workers::session): one OpenMP parallel region around many passes (Engine::run's
//    steps). The calling thread runs the engine's serial code; the other threads of the region
//    wait for a pass and take their share of its blocks as soon as it is posted. A pass then
//    costs one round trip between the cores instead of a fork and a join, which is what makes
//    two threads pay on a thousand disks. A waiting thread spins for a bounded time (kSpinSeconds)
//    and then blocks (futex, through std::atomic::wait), so that a thread whose partner was
//    descheduled (several runs on one machine) gives its core away instead of burning it;
//  - outside a session, an OpenMP parallel loop per pass, only for large passes (a fork and join
//    per pass costs more than it saves on small ones).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace lbde::dem::detail {

// 64: a few hundred disks (the HET's ~500) still split evenly between two threads (with 512, a
// 532-disk packing split 512 / 20 and ran no faster on two threads than on one).
inline constexpr std::size_t kBlock = 64;
/// Outside a session, below this many items a loop runs on the calling thread (a parallel
/// region costs more than it saves, and badly so on an oversubscribed machine). Inside a session a
/// pass of two blocks or more is shared. Neither changes any result.
inline constexpr std::size_t kParallelMinItems = 8192;

/// How long a waiting thread spins before it blocks: longer than the serial gaps between the
/// passes of one DE step (so a pass normally costs no system call), far shorter than a scheduler
/// time slice (so an oversubscribed machine loses little to spinning).
inline constexpr double kSpinSeconds = 50e-6;

inline std::size_t block_count(std::size_t n) { return (n + kBlock - 1) / kBlock; }

inline int effective_threads(int requested) {
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

/// Calls body(block, begin, end) for every block of [0, n) on the calling thread, without entering
/// the OpenMP runtime: an `if (false)` parallel region still costs a GOMP_parallel call with a
/// one-thread team (allocated and freed per loop), several such loops per DE step. Same blocks,
/// same results.
template <class Body>
void serial_blocks(std::size_t n, Body& body) {
  const std::size_t nb = block_count(n);
  for (std::size_t b = 0; b < nb; ++b) body(b, b * kBlock, std::min(n, (b + 1) * kBlock));
}

/// The threads of one engine. Not copyable; owned through a pointer so that the engine can move.
class Workers {
 public:
  explicit Workers(int threads) : threads_(std::max(threads, 1)) {}
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  int threads() const { return threads_; }
  bool in_session() const { return team_ > 1; }

  /// Runs f() on the calling thread while the other threads serve the passes f posts through
  /// for_blocks. Opens the parallel region only if the threads can share a pass of `items`
  /// items (two blocks or more); otherwise calls f() directly. Exceptions of f propagate after
  /// the region closed. Nested calls run f() in the enclosing session.
  template <class F>
  void session(std::size_t items, F&& f) {
    if (in_session() || threads_ < 2 || block_count(items) < 2) {
      f();
      return;
    }
    // no more threads than blocks of items: the others would only wait
    run_session(&call<std::remove_reference_t<F>>, const_cast<void*>(static_cast<const void*>(&f)),
                std::min<std::size_t>(std::size_t(threads_), block_count(items)));
  }

  /// Calls body(block, begin, end) for every block of [0, n); blocks run in parallel. Called by
  /// the session's calling thread only; a body must not call for_blocks itself.
  template <class Body>
  void for_blocks(std::size_t n, Body&& body) {
    const std::size_t nb = block_count(n);
    if (in_session() && nb >= 2) {
      post(&call_block<std::remove_reference_t<Body>>, const_cast<void*>(static_cast<const void*>(&body)), n);
      return;
    }
    if (!in_session() && threads_ > 1 && n >= kParallelMinItems) {
      parallel_loop(n, body);
      return;
    }
    serial_blocks(n, body);
  }

 private:
  using Thunk = void (*)(void*);
  using BlockThunk = void (*)(void*, std::size_t, std::size_t, std::size_t);
  template <class F>
  static void call(void* f) {
    (*static_cast<F*>(f))();
  }
  template <class Body>
  static void call_block(void* b, std::size_t blk, std::size_t begin, std::size_t end) {
    (*static_cast<Body*>(b))(blk, begin, end);
  }

  template <class Body>
  void parallel_loop(std::size_t n, Body& body) {
    const auto nb = static_cast<std::ptrdiff_t>(block_count(n));
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads_)
#endif
    for (std::ptrdiff_t b = 0; b < nb; ++b) {
      const std::size_t begin = static_cast<std::size_t>(b) * kBlock;
      body(static_cast<std::size_t>(b), begin, std::min(n, begin + kBlock));
    }
  }

  void run_session(Thunk f, void* ctx, std::size_t team);
  void post(BlockThunk body, void* ctx, std::size_t n);  // runs the calling thread's share, waits for the rest
  void serve(int rank, std::uint32_t seen);              // the loop of the other threads
  void run_share(int rank);

  int threads_;
  int team_ = 1;  // threads of the open session (1: none)
  // the posted pass, published by `epoch_` (release) and read after it (acquire)
  BlockThunk body_ = nullptr;
  void* ctx_ = nullptr;
  std::size_t n_ = 0;
  std::exception_ptr worker_error_;  // the first exception of another thread's share, rethrown by post
  // 32-bit: the width std::atomic::wait maps onto a futex directly
  alignas(64) std::atomic<std::uint32_t> epoch_{0};
  alignas(64) std::atomic<std::uint32_t> done_{0};
};

/// Calls body(block, begin, end) for every block of [0, n): on the calling thread if w is null.
template <class Body>
void for_blocks(std::size_t n, Workers* w, Body&& body) {
  if (w)
    w->for_blocks(n, body);
  else
    serial_blocks(n, body);
}

}  // namespace lbde::dem::detail
