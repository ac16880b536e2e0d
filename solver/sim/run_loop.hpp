#pragma once
// The time loop of a fluid run: steps until the scene's stopping rule holds (step count, physical
// time or steady state), feeding the reporters and watching for divergence.
#include <csignal>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sim/model.hpp"
#include "sim/reporters.hpp"
#include "sim/snapshot.hpp"
#include "sim/steady_monitor.hpp"

namespace lbde::sim {

struct RunResult {
  long long steps = 0;
  double time = 0;           // s simulated
  double wall_time_s = 0;    // the whole loop, outputs included
  double step_time_s = 0;    // time spent in LB steps only
  double mlups = 0;          // million lattice-node updates per second of step time (0 without a lattice)
  double steps_per_s = 0;    // model steps per second of step time
  bool converged = false;    // steady runs
  double residual = -1;      // last steady residual, on filtered fields (-1 if never checked)
  double period2 = -1;       // period-2 amplitude / max|u| at the last steady check (-1 if never checked)
  bool interrupted = false;  // ended early on request (SIGINT / SIGTERM)
  // Coupled runs: the fastest disk surface speed |v| + |omega| r seen, in units of C = h/dt, and the
  // first step and disk at which it reached units::kMaxDiskSpeed (-1: never).
  double disk_speed_max = 0;
  long long disk_fast_step = -1, disk_fast_disk = -1;
  SteadyEstimate steady, steady_fields;  // steady runs: estimated iteration errors at the last check (sim/steady_monitor.hpp)
};

// A run that went numerically wrong: where, what, and what to change.
class Diverged : public std::runtime_error {
 public:
  Diverged(long long step, std::string where, std::string quantity, std::string suggestion);
  long long step;
  std::string where, quantity, suggestion;
  // Structured location, when known: kind ("node", "particle", "contact", "wall_contact", "system"),
  // the node or disk index, the other disk or wall of a contact, and the offending value.
  std::string kind;
  long long index = -1, other = -1;
  double value = 0;
};

// Everything the loop keeps between steps, beyond the model and the reporters: what a checkpoint
// stores so that a resumed run continues bitwise as if never stopped.
struct LoopState {
  bool started = false;    // the reporters have seen the initial state
  RunResult res;           // the run's figures so far (wall and step times add up over resumes)
  lb::MacroFields before;  // steady runs: the filtered fields m of the last steady-state check
  lb::MacroFields prev1, prev2;  // steady runs: the fields one and two steps before the next check
  bool main_done = false;  // the stopping rule held; the output.mean_last phase follows
  FieldMean mean;          // output.mean_last: the running sum of the snapshots
  SteadyMonitor monitor;   // steady runs: run.steady_quantity's history (sim/steady_monitor.hpp)
  void save_state(io::BinWriter& w) const;
  void load_state(io::BinReader& r);
};

struct LoopOptions {
  // Progress on stderr, both phases: off; terminal: one line rewritten (\r) every second; lines: a
  // line every `progress_every_s` seconds (stderr not a terminal: a log); step, simulated time,
  // steps/s and the estimated time left.
  enum class Progress { off, terminal, lines };
  Progress progress = Progress::off;
  double progress_every_s = 10.0;
  const volatile std::sig_atomic_t* stop = nullptr;  // set (by a signal handler) to end the run cleanly
  // Checkpoints: every `checkpoint_every` steps and/or `checkpoint_seconds` of wall time (0: off), and
  // when a stop is requested; `checkpoint` writes one (the model and reporters are the loop's own).
  long long checkpoint_every = 0;
  double checkpoint_seconds = 0;
  std::function<void(const LoopState&)> checkpoint;
  // Called after every step of both phases (lbde run: the thread governor, sim/threads.hpp).
  std::function<void()> after_step;
};

// Steps until the stopping rule holds, the reporters observing every step. A stop request ends the
// run after the reporters' regular observation, a checkpoint and a final observation (last = true).
// `state` is fresh or loaded from a checkpoint (then the loop continues where it was).
RunResult run_loop(Model& model, const scene::RunSpec& run, const std::vector<std::unique_ptr<Reporter>>& reporters,
                   const LoopOptions& opt, LoopState& state);
RunResult run_loop(Model& model, const scene::RunSpec& run, const std::vector<std::unique_ptr<Reporter>>& reporters,
                   const LoopOptions& opt);
// The output.mean_last phase: `steps` more steps (counted from where the main loop ended), their
// fields summed in state.mean, with the same checkpoints and stop requests. Returns false if stopped.
bool run_mean_phase(Model& model, long long steps, const LoopOptions& opt, LoopState& state);

}  // namespace lbde::sim
