#pragma once
// The iteration error of a steady run (run.steady_quantity): the remaining change of a watched
// quantity, extrapolated from the geometric rate of its successive changes between steady checks
// (Ferziger & Peric, Computational Methods for Fluid Dynamics, 3rd ed. 2002, sec. 5.7; Roy &
// Oberkampf, Verification and Validation in Scientific Computing 2010, sec. 7.4), plus the
// amplitude of the period-2 mode that the final state keeps.
#include <cmath>
#include <string>
#include <vector>

#include "io/binary_io.hpp"
#include "scene/scene.hpp"

namespace lbde::sim {

class Model;

// What the monitor knows at the last steady check (summary.json steady_check.iteration_error).
struct SteadyEstimate {
  std::string quantity = "fields";  // run.steady_quantity: fields | torque | column_flux
  long long checks = 0;             // steady checks seen
  double value = NAN;               // torque: sum of the disks' torques [lattice]; column_flux: max_i |F_i - mean F| / mean F
                                    // of the last step's fields; fields: the last residual
  double change = NAN;              // max|q(t) - q(t - check_every)| / scale of the filtered quantity
  double rate = NAN;                // decay per check of the transient: ratio of successive second differences
                                    // (the larger of the last two)
  double remaining = INFINITY;      // estimated max|q(inf) - q(t)| / scale of the transient (geometric tail)
  double drift = NAN;               // change per check that is no transient: change - the transient's share
  double period2 = NAN;             // max|q(t) - 2 q(t-1) + q(t-2)| / 4 / scale: the period-2 mode left in the
                                    // final state (fields: run_loop's max|u(t) - u(t-1)| / 2 / max|m|)
  double estimate = INFINITY;       // remaining + period2: the estimated iteration error of the final q / scale
};

// Samples the quantity at the last three steps of each check interval and estimates, at each check,
// its remaining change. run.steady_quantity = fields: today's rule (the filtered field residual),
// the estimate only reported; torque / column_flux: the run stops when the estimate < run.steady_tol.
class SteadyMonitor {
 public:
  SteadyMonitor() = default;
  // At the start of a run (not of a resumed one: its state comes from the checkpoint).
  void start(const Model& model, const scene::RunSpec& run);
  bool watches_quantity() const { return kind_ != Kind::fields; }
  // After each step s (steady runs): keeps the quantity of the steps that end a check interval.
  void observe(const Model& model, long long s);
  // At a check (s % check_every == 0), after the field residual is in res_residual / res_period2:
  // updates the estimate; returns whether the run is steady.
  bool check(double res_residual, double res_period2, double tol);
  const SteadyEstimate& estimate() const { return est_; }
  const SteadyEstimate& fields_estimate() const { return fields_; }  // the filtered velocity field's, always
  // The whole state, for a checkpoint (a resumed run stops where the uninterrupted one does).
  void save_state(io::BinWriter& w) const;
  void load_state(io::BinReader& r);

 private:
  enum class Kind { fields, torque, column_flux } kind_ = Kind::fields;
  long long every_ = 1;
  std::vector<double> sample(const Model& model) const;
  std::vector<double> last_[3];  // q(t-2), q(t-1), q(t)
  std::vector<double> filtered_before_;
  struct History {  // the last change, second difference and ratio of a sequence of checks
    double change = NAN, second = NAN, ratio = NAN;
    void update(SteadyEstimate& e, double change);
  } hist_, fields_hist_;
  SteadyEstimate est_, fields_;
};

}  // namespace lbde::sim
