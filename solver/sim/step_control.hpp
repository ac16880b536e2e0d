#pragma once
// The choice of the adaptive LB step (run.max_mach, run.step_changes): dt_LB = n dt_unit with an
// integer n in [1, n_max]. Decides n only; Model::set_lb_step carries the state across a change.
//
// With a Mach bound B (u/C, paper: M = v_max / C <= 0.1), after a controller of the kind Thuerey et
// al. (Computers & Fluids, 2006) use for an adaptive LB step: a look at M every `every` steps;
// M > 0.95 B lowers n to floor(n 0.85 B / M) (at least by one: the state must leave the bound);
// M below the bound with room lets n rise, to floor(n 0.8 B / M) (capped at n_max), but not within
// `lock` looks of a lowering; the gap between 0.8 B and 0.95 B keeps n from chattering. Lattice speeds
// scale with n, so a change from n to n' moves M to M n' / n.
#include <cstdint>
#include <vector>

#include "io/binary_io.hpp"
#include "scene/scene.hpp"

namespace lbde::sim {

class StepControl {
 public:
  static constexpr double kLowerAbove = 0.95;  // x B: lower n above it
  static constexpr double kLowerTo = 0.85;     // x B: the Mach number a lowering aims at
  static constexpr double kRaiseTo = 0.8;      // x B: a raise may not aim higher
  static constexpr int kLockLooks = 10;        // looks after a lowering without a raise

  // `n_max`: the scene's own step in units; `unit_dt`: dt_unit [s].
  StepControl(const scene::RunSpec& run, long long n_max, double unit_dt);

  long long n() const { return n_; }
  long long n_max() const { return n_max_; }
  bool bounded() const { return bound_ > 0; }
  // Whether u/C is to be looked at after step `step`.
  bool look_due(long long step) const { return bound_ > 0 && step % every_ == 0; }
  // The n from the next step on, after a look at u/C = `mach` (with the current n).
  long long after_look(double mach);
  // Imposed schedule: the n for the step that starts at time `t` [s] (the current n when no change is due).
  long long scheduled(double t) const;
  // Records that n became `n` (every change goes through here).
  void changed(long long n);
  // The bound could not be held at n = 1 (the first time only: the caller warns).
  bool warn_now(double mach);

  // Statistics for summary.json.
  long long changes() const { return changes_; }
  long long n_min_seen() const { return n_min_; }
  double mach_max_seen() const { return mach_max_; }
  long long looks_over_bound() const { return over_; }

  void save_state(io::BinWriter& w) const;
  void load_state(io::BinReader& r);

 private:
  double bound_ = 0;
  long long every_ = 10;
  std::vector<scene::RunSpec::StepChange> schedule_;
  double unit_dt_;
  long long n_max_, n_;
  long long last_lower_look_ = -1000000, looks_ = 0;
  long long changes_ = 0, n_min_, over_ = 0;
  double mach_max_ = 0;
  bool warned_ = false;
};

}  // namespace lbde::sim
