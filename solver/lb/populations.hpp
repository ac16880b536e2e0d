#pragma once
// Distribution functions f_i stored as a structure of arrays: one contiguous, 64-byte aligned array
// per direction over the padded lattice, in two copies (current state and the one being streamed
// to) or, for the in-place scheme, one.
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>

#include "lb/lattice.hpp"

namespace lbde::lb {

class Populations {
 public:
  // copies = 2: the current state and the one being streamed to; copies = 1: the current state
  // only (the in-place AA scheme); the second copy is then allocated by ensure_two().
  explicit Populations(const Lattice& lat, int copies = 2)
      : n_(lat.padded_size()), a_(allocate(D2Q9::Q * n_)), b_(copies > 1 ? allocate(D2Q9::Q * n_) : nullptr) {}
  std::size_t padded_size() const { return n_; }
  bool two() const { return bool(b_); }
  void ensure_two() {
    if (!b_) b_ = allocate(D2Q9::Q * n_);
  }
  // Component k of the current state / of the state being written (two copies only).
  double* cur(int k) { return a_.get() + k * n_; }
  const double* cur(int k) const { return a_.get() + k * n_; }
  double* next(int k) { return b_.get() + k * n_; }
  double* cur_base() { return a_.get(); }
  const double* next_base() const { return b_.get(); }
  double* next_base() { return b_.get(); }
  const double* cur_base() const { return a_.get(); }
  void swap() { std::swap(a_, b_); }

 private:
  struct Free {
    void operator()(double* p) const { std::free(p); }
  };
  using Buffer = std::unique_ptr<double[], Free>;
  static Buffer allocate(std::size_t count) {
    const std::size_t bytes = ((count * sizeof(double) + 63) / 64) * 64;
    auto* p = static_cast<double*>(std::aligned_alloc(64, bytes));
    if (!p) throw std::bad_alloc();
    for (std::size_t i = 0; i < count; ++i) p[i] = 0.0;  // first touch; the halo starts defined
    return Buffer(p);
  }
  std::size_t n_;
  Buffer a_, b_;
};

}  // namespace lbde::lb
