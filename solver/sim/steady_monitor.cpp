#include "sim/steady_monitor.hpp"

#include <algorithm>

#include "coupling/coupler.hpp"
#include "sim/model.hpp"

namespace lbde::sim {

namespace {

// The changes between checks, d_k = q_k - q_k-1 = G_k + D: a geometric transient G_k = G_k-1 r
// plus a constant drift D (a quantity that never settles: a closed box whose mass changes). The
// second differences dd_k = d_k - d_k-1 = G_k (1 - 1/r) hold the transient alone, so r = dd_k / dd_k-1,
// G_k = dd_k r / (r - 1), and the transient's remaining change is |G_k| r / (1 - r) = |dd_k| r^2 / (1 - r)^2
// (geometric tail, Ferziger & Peric 2002, sec. 5.7; Aitken's delta^2). Not contracting (r >= 1, or no
// rate yet): noise or a transient not yet geometric; 10 |dd_k|, so that such a run stops only once its
// second differences are a tenth of the tolerance.
double tail(double second, double rate) {
  if (!std::isfinite(second)) return INFINITY;
  if (std::isfinite(rate) && rate < 1.0) return second * rate * rate / ((1.0 - rate) * (1.0 - rate));
  return 10.0 * second;
}

}  // namespace

void SteadyMonitor::start(const Model& model, const scene::RunSpec& run) {
  every_ = std::max(1LL, run.check_every);
  kind_ = run.steady_quantity == "torque" ? Kind::torque
          : run.steady_quantity == "column_flux" ? Kind::column_flux : Kind::fields;
  est_.quantity = run.steady_quantity;
  if (kind_ == Kind::fields || run.mode != scene::RunSpec::Mode::Steady) return;
  last_[0] = last_[1] = last_[2] = sample(model);  // the initial state stands for the steps before 0
}

std::vector<double> SteadyMonitor::sample(const Model& model) const {
  if (kind_ == Kind::torque) {
    const auto* c = model.coupler();
    return c ? c->applied_torque() : std::vector<double>{};
  }
  // column_flux: F_i = sum_j rho u_x over column i (lattice units), the steady mass flux per column
  lb::MacroFields f;
  model.fluid()->fields(f);
  const int nx = model.fluid()->lattice().nx();
  std::vector<double> flux(std::size_t(nx), 0.0);
  for (std::size_t c = 0; c < f.ux.size(); ++c) flux[c % std::size_t(nx)] += f.rho[c] * f.ux[c];
  return flux;
}

void SteadyMonitor::observe(const Model& model, long long s) {
  if (kind_ == Kind::fields) return;
  const long long r = s % every_;
  if (r != 0 && r != every_ - 1 && r != every_ - 2 && every_ > 2) return;
  std::swap(last_[0], last_[1]);
  std::swap(last_[1], last_[2]);
  last_[2] = sample(model);
}

void SteadyMonitor::History::update(SteadyEstimate& e, double now) {
  ++e.checks;
  // `now`: the signed change of the quantity's element that changed most (the field residual: >= 0)
  const double dd = std::isfinite(change) && std::isfinite(now) ? std::abs(now - change) : NAN;
  const double r = std::isfinite(second) && second > 0 && std::isfinite(dd) ? dd / second : NAN;
  e.rate = std::isfinite(ratio) && std::isfinite(r) ? std::max(r, ratio) : NAN;  // a single ratio can dip
  e.change = std::abs(now);
  // before a rate exists (4th check): 10 |d_k|, the tail of a transient decaying by 10x or more per check
  // (a run whose check interval spans > 2 of its decay times, as the scenes' check_every); a state
  // that reproduced itself exactly (d_k = 0) is a fixed point of the iteration: nothing remains.
  e.remaining = e.checks >= 4 ? tail(dd, e.rate) : std::isfinite(now) ? 10.0 * std::abs(now) : INFINITY;
  const double transient = std::isfinite(e.rate) && e.rate < 1.0 ? dd * e.rate / (1.0 - e.rate) : NAN;  // |G_k|
  e.drift = std::isfinite(transient) ? std::max(0.0, std::abs(now) - transient) : NAN;
  e.estimate = e.remaining + (std::isfinite(e.period2) ? e.period2 : 0.0);
  change = now, second = dd, ratio = r;
}

bool SteadyMonitor::check(double res_residual, double res_period2, double tol) {
  // the velocity field: its change max|m(t) - m(t - check_every)| / max|m| is the residual itself
  fields_.value = res_residual, fields_.period2 = res_period2;
  fields_hist_.update(fields_, res_residual);
  if (kind_ == Kind::fields) {
    est_ = fields_;
    return res_residual < tol;  // today's rule; the estimate is reported only
  }
  const auto &a = last_[0], &b = last_[1], &q = last_[2];
  std::vector<double> m(q.size());
  double scale = 0, p2 = 0, change = NAN;
  for (std::size_t i = 0; i < q.size(); ++i) {
    m[i] = 0.25 * (q[i] + 2.0 * b[i] + a[i]);  // the 1-2-1 filter of the steady check: cancels the period-2 mode
    // period-2 amplitude a of q = s + a (-1)^t + (a linear trend): q(t) - 2 q(t-1) + q(t-2) = 4 a (-1)^t
    p2 = std::max(p2, 0.25 * std::abs(q[i] - 2.0 * b[i] + a[i]));
  }
  if (kind_ == Kind::torque) {
    double sum = 0;
    for (double v : m) scale = std::max(scale, std::abs(v));
    for (double v : q) sum += v;
    est_.value = sum;
  } else {  // column_flux: relative to the mean flux; the value is the last step's deviation
    double mean = 0, dev = 0;
    for (double v : q) mean += v;
    mean /= double(std::max<std::size_t>(1, q.size()));
    for (double v : q) dev = std::max(dev, std::abs(v - mean));
    scale = std::abs(mean);
    est_.value = scale > 0 ? dev / scale : INFINITY;
  }
  if (filtered_before_.size() == m.size() && scale > 0) {
    double d = 0;  // the signed change of the element that changed most
    for (std::size_t i = 0; i < m.size(); ++i)
      if (std::abs(m[i] - filtered_before_[i]) > std::abs(d)) d = m[i] - filtered_before_[i];
    change = d / scale;
  }
  est_.period2 = scale > 0 ? p2 / scale : INFINITY;
  filtered_before_ = std::move(m);
  hist_.update(est_, change);
  return est_.checks >= 5 && est_.estimate < tol;
}

namespace {

template <class IO, class E>
void visit_estimate(IO& io, E& e) {
  io.value(e.checks), io.value(e.value), io.value(e.change), io.value(e.rate), io.value(e.remaining);
  io.value(e.drift), io.value(e.period2), io.value(e.estimate);
}

struct Writer {
  io::BinWriter& w;
  template <class T>
  void value(const T& v) { w.put(v); }
};

struct Reader {
  io::BinReader& r;
  template <class T>
  void value(T& v) { v = r.get<T>("the steady-state monitor"); }
};

}  // namespace

void SteadyMonitor::save_state(io::BinWriter& w) const {
  Writer io{w};
  io.value(static_cast<std::int32_t>(kind_)), io.value(every_);
  for (const auto& v : last_) w.vec(v);
  w.vec(filtered_before_);
  for (const History* h : {&hist_, &fields_hist_}) io.value(h->change), io.value(h->second), io.value(h->ratio);
  visit_estimate(io, est_), visit_estimate(io, fields_);
}

void SteadyMonitor::load_state(io::BinReader& r) {
  Reader io{r};
  std::int32_t kind = 0;
  io.value(kind), io.value(every_);
  kind_ = static_cast<Kind>(kind);
  for (auto& v : last_) v = r.vec<double>("the steady-state monitor");
  filtered_before_ = r.vec<double>("the steady-state monitor");
  for (History* h : {&hist_, &fields_hist_}) io.value(h->change), io.value(h->second), io.value(h->ratio);
  visit_estimate(io, est_), visit_estimate(io, fields_);
  fields_.quantity = "fields";
  est_.quantity = kind_ == Kind::torque ? "torque" : kind_ == Kind::column_flux ? "column_flux" : "fields";
}

}  // namespace lbde::sim
