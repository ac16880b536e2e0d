#pragma once
// A copyable owner of an engine's Workers (dem/parallel.hpp): a copy of an engine gets threads of
// its own, with the same count. Keeps omp.h out of the engine's header.
#include <memory>

namespace lbde::dem::detail {

class Workers;

class WorkersHandle {
 public:
  explicit WorkersHandle(int threads = 1);
  ~WorkersHandle();
  WorkersHandle(const WorkersHandle& o);
  WorkersHandle& operator=(const WorkersHandle& o);
  WorkersHandle(WorkersHandle&&) noexcept;
  WorkersHandle& operator=(WorkersHandle&&) noexcept;
  Workers* get() const { return w_.get(); }
  Workers* operator->() const { return w_.get(); }

 private:
  std::unique_ptr<Workers> w_;
};

}  // namespace lbde::dem::detail
