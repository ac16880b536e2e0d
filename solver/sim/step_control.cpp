#include "sim/step_control.hpp"

#include <algorithm>
#include <cmath>

namespace lbde::sim {

StepControl::StepControl(const scene::RunSpec& run, long long n_max, double unit_dt)
    : bound_(run.max_mach), every_(run.mach_every), schedule_(run.step_changes), unit_dt_(unit_dt), n_max_(n_max),
      n_(n_max), n_min_(n_max) {}

long long StepControl::after_look(double mach) {
  ++looks_;
  if (!std::isfinite(mach)) return n_;  // the divergence scan reports it
  mach_max_ = std::max(mach_max_, mach);
  if (mach > bound_) ++over_;
  if (mach > kLowerAbove * bound_) {
    if (n_ == 1) return 1;
    const long long to = std::max(1LL, (long long)std::floor(double(n_) * kLowerTo * bound_ / mach));
    last_lower_look_ = looks_;
    return std::min(to, n_ - 1);
  }
  if (n_ < n_max_ && looks_ - last_lower_look_ > kLockLooks) {
    const double room = mach > 0 ? double(n_) * kRaiseTo * bound_ / mach : double(n_max_);  // fluid at rest: any n
    const long long to = room >= double(n_max_) ? n_max_ : (long long)std::floor(room);
    if (to > n_) return to;
  }
  return n_;
}

long long StepControl::scheduled(double t) const {
  long long n = n_max_;
  // A change is due from the first step that starts at or after its time (half a unit of slack for
  // the round-off of summed steps).
  for (const auto& c : schedule_)
    if (t >= c.time - 0.5 * unit_dt_) n = c.n;
  return n;
}

void StepControl::changed(long long n) {
  if (n == n_) return;
  n_ = n;
  ++changes_;
  n_min_ = std::min(n_min_, n);
}

bool StepControl::warn_now(double mach) {
  if (warned_ || n_ != 1 || !(mach > bound_)) return false;
  warned_ = true;
  return true;
}

void StepControl::save_state(io::BinWriter& w) const {
  w.put(n_), w.put(last_lower_look_), w.put(looks_), w.put(changes_), w.put(n_min_), w.put(over_);
  w.put(mach_max_), w.put(std::uint8_t(warned_));
}

void StepControl::load_state(io::BinReader& r) {
  const char* what = "the adaptive step's state";
  n_ = r.get<long long>(what), last_lower_look_ = r.get<long long>(what), looks_ = r.get<long long>(what);
  changes_ = r.get<long long>(what), n_min_ = r.get<long long>(what), over_ = r.get<long long>(what);
  mach_max_ = r.get<double>(what), warned_ = r.get<std::uint8_t>(what) != 0;
}

}  // namespace lbde::sim
