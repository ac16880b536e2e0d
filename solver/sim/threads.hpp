#pragma once
// The one thread setting of a process: decided once, before anything is built, and bounding every
// parallel region (the lattice sweep, the disk links and the DE engine's sessions).
#include <functional>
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

namespace lbde::sim {

/// Keeps a multi-threaded run from collapsing when other processes hold some of the machine's
/// CPUs: a step of N threads synchronises them many times, and a thread that waits for a partner
/// the scheduler has put aside loses a time slice each time. Every `period` seconds poll() counts
/// the runnable threads of other processes (/proc/stat procs_running less this process's runnable
/// threads) and returns the threads to use: the CPUs they leave free, between 1 and the setting.
/// A change needs two polls in a row that agree; when a poll first sees a change, the next one
/// comes after period / 10 (once per change), so that a run started on a busy machine (or meeting a
/// new neighbour) leaves the oversubscribed state within a few steps. Results do not depend on it
/// (the partitions of every parallel loop are fixed), only the speed.
class ThreadGovernor {
 public:
  /// What the governor looks at: a clock in seconds, the runnable threads of other processes
  /// (negative: unknown) and the CPUs this process may use. The default is the machine's; a member
  /// left empty (cpus <= 0) is the machine's too.
  struct Probe {
    std::function<double()> now;
    std::function<int()> others;
    int cpus = 0;
  };
  static Probe machine();

  explicit ThreadGovernor(int max_threads, double period = 0.1, Probe probe = machine());
  /// The threads for the next steps; cheap except when a poll is due (it reads /proc/stat and the
  /// state of each of this process's threads).
  int poll();
  int current() const { return current_; }
  long long reductions() const { return reductions_; }  // times the count went below the setting
  int fewest() const { return fewest_; }

 private:
  int max_, current_, pending_ = -1, fewest_;
  long long reductions_ = 0;
  double period_;
  double next_ = -1e300;  // clock seconds of the next look (the first poll looks)
  Probe probe_;
};

}  // namespace lbde::sim
