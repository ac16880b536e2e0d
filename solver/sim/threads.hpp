#pragma once
// The one thread setting of a process: decided once, before anything is built, and bounding every
// parallel region (the lattice sweep, the disk links and the DE engine's sessions).
#include <string>

namespace lbde::sim {

struct ThreadSetting {
  int threads = 1;
  std::string source;  // "--threads", "run.threads", "OMP_NUM_THREADS" or "machine"
};

/// --threads N (cli > 0), else run.threads (scene > 0), else OMP_NUM_THREADS, else the CPUs this
/// process may run on (OpenMP's default, which follows the affinity mask).
ThreadSetting decide_threads(int cli, int scene);

/// Makes `s` the thread count of every later OpenMP region of the calling thread (and of the
/// engines built with s.threads), without dynamic adjustment.
void apply_threads(const ThreadSetting& s);

}  // namespace lbde::sim
