#include "dem/parallel.hpp"

#include "dem/workers_handle.hpp"

#include <chrono>
#include <utility>

namespace lbde::dem::detail {

namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

/// Waits until `a` no longer holds `old`: spins for at most kSpinSeconds, then blocks in
/// std::atomic::wait (a futex on Linux) until a notify. Returns the new value (acquire).
std::uint32_t wait_change(const std::atomic<std::uint32_t>& a, std::uint32_t old) {
  using Clock = std::chrono::steady_clock;
  std::uint32_t v = a.load(std::memory_order_acquire);
  if (v != old) return v;
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kSpinSeconds));
  for (unsigned k = 1;; ++k) {
    cpu_relax();
    v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    if ((k & 63u) == 0 && Clock::now() >= until) break;
  }
  for (;;) {
    a.wait(old, std::memory_order_acquire);
    v = a.load(std::memory_order_acquire);
    if (v != old) return v;
  }
}

}  // namespace

void Workers::run_share(int rank) {
  // contiguous shares in rank order, as OpenMP's static schedule: a thread keeps the same disks
  // from pass to pass (their data stay in its cache)
  const std::size_t nb = block_count(n_);
  const std::size_t per = (nb + static_cast<std::size_t>(team_) - 1) / static_cast<std::size_t>(team_);
  const std::size_t b0 = std::min(nb, per * static_cast<std::size_t>(rank)), b1 = std::min(nb, b0 + per);
  for (std::size_t b = b0; b < b1; ++b) body_(ctx_, b, b * kBlock, std::min(n_, (b + 1) * kBlock));
}

void Workers::post(BlockThunk body, void* ctx, std::size_t n) {
  body_ = body;
  ctx_ = ctx;
  n_ = n;
  done_.store(0, std::memory_order_relaxed);  // every thread reported the previous pass
  epoch_.fetch_add(1, std::memory_order_release);
  epoch_.notify_all();
  std::exception_ptr mine;
  try {
    run_share(0);
  } catch (...) {
    mine = std::current_exception();
  }
  const auto others = static_cast<std::uint32_t>(team_ - 1);
  for (std::uint32_t d = done_.load(std::memory_order_acquire); d != others;)  // the pass ends on every thread
    d = wait_change(done_, d);
  // taken in any case: a worker's exception must not surface in a later pass
  const std::exception_ptr theirs = std::exchange(worker_error_, nullptr);
  if (mine) std::rethrow_exception(mine);
  if (theirs) std::rethrow_exception(theirs);
}

void Workers::serve(int rank, std::uint32_t seen) {
  for (;;) {
    seen = wait_change(epoch_, seen);
    if (!body_) return;  // the session ended
    try {
      run_share(rank);
    } catch (...) {
#ifdef _OPENMP
#pragma omp critical(lbde_dem_workers_error)
#endif
      if (!worker_error_) worker_error_ = std::current_exception();
    }
    done_.fetch_add(1, std::memory_order_release);
    done_.notify_one();  // the posting thread
  }
}

void Workers::run_session(Thunk f, void* ctx, std::size_t team) {
  std::exception_ptr error;
  const std::uint32_t start = epoch_.load(std::memory_order_relaxed);
#ifdef _OPENMP
#pragma omp parallel num_threads(static_cast<int>(team))
#endif
  {
#ifdef _OPENMP
    const int rank = omp_get_thread_num();
#else
    const int rank = 0;
    (void)team;
#endif
    if (rank == 0) {
#ifdef _OPENMP
      team_ = omp_get_num_threads();
#endif
      try {
        f(ctx);
      } catch (...) {
        error = std::current_exception();
      }
      if (team_ > 1) {  // end of session: an empty pass
        body_ = nullptr;
        epoch_.fetch_add(1, std::memory_order_release);
        epoch_.notify_all();
      }
      team_ = 1;
    } else {
      serve(rank, start);  // `start`, read before the region: a pass posted before this thread arrives is not missed
    }
  }
  if (error) std::rethrow_exception(error);
}

WorkersHandle::WorkersHandle(int threads) : w_(std::make_unique<Workers>(threads)) {}
WorkersHandle::~WorkersHandle() = default;
WorkersHandle::WorkersHandle(const WorkersHandle& o) : w_(std::make_unique<Workers>(o.w_ ? o.w_->threads() : 1)) {}
WorkersHandle& WorkersHandle::operator=(const WorkersHandle& o) {
  if (this != &o) w_ = std::make_unique<Workers>(o.w_ ? o.w_->threads() : 1);
  return *this;
}
WorkersHandle::WorkersHandle(WorkersHandle&&) noexcept = default;
WorkersHandle& WorkersHandle::operator=(WorkersHandle&&) noexcept = default;

}  // namespace lbde::dem::detail
