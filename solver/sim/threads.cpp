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

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace lbde::sim {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

int runnable_on_machine() {  // /proc/stat: "procs_running N" (this process's runnable threads included)
  std::ifstream f("/proc/stat");
  std::string key;
  long long v = 0;
  while (f >> key) {
    if (key == "procs_running" && f >> v) return int(v);
    f.ignore(1 << 16, '\n');
  }
  return -1;
}

int runnable_here() {  // this process's threads in state R (/proc/self/task/*/stat, third field)
  int n = 0;
  std::error_code ec;
  for (const auto& t : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream f(t.path() / "stat");
    std::string line;
    std::getline(f, line);
    const auto close = line.rfind(')');  // the name, in parentheses, may hold spaces
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'R') ++n;
  }
  return n;
}

}  // namespace

ThreadGovernor::Probe ThreadGovernor::machine() {
  Probe p;
  p.now = now_s;
  p.others = [] {
    const int all = runnable_on_machine();
    return all < 0 ? -1 : std::max(0, all - runnable_here());
  };
  cpu_set_t set;
  p.cpus = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : omp_get_num_procs();
  return p;
}

ThreadGovernor::ThreadGovernor(int max_threads, double period, Probe probe)
    : max_(std::max(1, max_threads)), current_(max_), fewest_(max_), period_(period), probe_(std::move(probe)) {
  if (!probe_.now || !probe_.others || probe_.cpus <= 0) {
    Probe m = machine();
    if (!probe_.now) probe_.now = std::move(m.now);
    if (!probe_.others) probe_.others = std::move(m.others);
    if (probe_.cpus <= 0) probe_.cpus = m.cpus;
  }
}

int ThreadGovernor::poll() {
  if (max_ < 2) return current_;
  const double t = probe_.now();
  if (t < next_) return current_;
  const int others = probe_.others();
  const bool was_pending = pending_ >= 0;
  if (others >= 0) {
    const int want = std::clamp(probe_.cpus - others, 1, max_);
    if (want == current_) {
      pending_ = -1;
    } else if (want == pending_) {  // the second poll in a row that says so
      if (want < current_) ++reductions_;
      current_ = want;
      fewest_ = std::min(fewest_, want);
      pending_ = -1;
    } else {
      pending_ = want;
    }
  }
  next_ = t + (pending_ >= 0 && !was_pending ? 0.1 * period_ : period_);  // a new change: look again soon
  return current_;
}

}  // namespace lbde::sim
