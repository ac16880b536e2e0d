#include "sim/threads.hpp"

#include <omp.h>

#include <cstdlib>

namespace lbde::sim {

ThreadSetting decide_threads(int cli, int scene) {
  if (cli > 0) return {cli, "--threads"};
  if (scene > 0) return {scene, "run.threads"};
  const char* env = std::getenv("OMP_NUM_THREADS");
  // omp_get_max_threads() is OMP_NUM_THREADS (its first level) when it is set and valid, else
  // the number of CPUs in the affinity mask
  return {omp_get_max_threads(), env && *env ? "OMP_NUM_THREADS" : "machine"};
}

void apply_threads(const ThreadSetting& s) {
  omp_set_dynamic(0);
  omp_set_num_threads(s.threads);
}

}  // namespace lbde::sim
