#include "sim/run_loop.hpp"

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "coupling/coupler.hpp"
#include "units/lattice_limits.hpp"

namespace lbde::sim {

Diverged::Diverged(long long s, std::string w, std::string q, std::string sug)
    : std::runtime_error("diverged at step " + std::to_string(s) + " at " + w + ": " + q + "; " + sug),
      step(s), where(std::move(w)), quantity(std::move(q)), suggestion(std::move(sug)) {}

namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kFluidRemedy = "lower the Mach number (velocities, forcing, pressure drop) or raise lambda";

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Scans for the first fluid node whose state is not finite or runs away (|u| >= C); throws Diverged.
void check_state(const Model& model) {
  const lb::Fluid& fluid = *model.fluid();
  const auto& uc = *model.units();
  const auto& lat = fluid.lattice();
  // |u| < C (lattice speed 1) and rho > 0 at every fluid node; solid nodes are never read back.
  const long long bad = fluid.first_unbounded(1.0, model.solid_mask());
  if (bad < 0) return;
  const int i = int(bad % lat.nx()), j = int(bad / lat.nx());
  const lb::Moments m = fluid.node(i, j);
  const double u = std::hypot(m.ux, m.uy);
  const bool finite = std::isfinite(m.rho) && std::isfinite(u);
  std::ostringstream where, what;
  where << "node (" << i << ", " << j << ") x = " << uc.length_to_si(i + 0.5) << " m, y = "
        << uc.length_to_si(j + 0.5) << " m";
  if (finite)
    what << "runaway state (lattice density " << m.rho << ", |u|/C = " << u << ")";
  else
    what << "non-finite density or velocity";
  Diverged d(model.steps(), where.str(), what.str(), kFluidRemedy);
  d.kind = "node";
  d.index = (long long)j * lat.nx() + i;
  d.value = finite ? u : NAN;
  throw d;
}

// Coupled runs, every step (O(disks)): a disk whose centre left the lattice (the coupling maps disks
// inside it only) stops the run; so does a disk surface speed at or above kStopDiskSpeed x C. A speed
// at or above kMaxDiskSpeed x C (the moving bounce-back's low-Mach range, as the pre-run check of the
// scene) is recorded in `res` and warned about once on stderr.
void check_disks(const Model& model, RunResult& res) {
  if (!model.coupler() || !model.engine()) return;
  const auto& e = *model.engine();
  const auto& uc = *model.units();
  const auto& lat = model.fluid()->lattice();
  const double lx = uc.length_to_si(lat.nx()), ly = uc.length_to_si(lat.ny());
  const double C = uc.h() / uc.dt();  // lattice speed (paper 2.2)
  const auto x = e.x(), y = e.y(), vx = e.vx(), vy = e.vy(), om = e.omega(), r = e.radius();
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e.motion(i) == dem::Motion::inactive) continue;
    const bool inside = x[i] >= 0.0 && x[i] <= lx && y[i] >= 0.0 && y[i] <= ly;  // false for NaN
    // |v| as sqrt(vx^2 + vy^2), not hypot (several times dearer, every step for every disk): no
    // speed comes near the overflow of the squares, and a non-finite one fails the check either way.
    const double speed = (std::sqrt(vx[i] * vx[i] + vy[i] * vy[i]) + std::abs(om[i]) * r[i]) / C;
    if (inside && speed < units::kStopDiskSpeed) {
      res.disk_speed_max = std::max(res.disk_speed_max, speed);
      if (speed >= units::kMaxDiskSpeed && res.disk_fast_step < 0) {
        res.disk_fast_step = model.steps(), res.disk_fast_disk = (long long)i;
        std::fprintf(stderr,
                     "lbde: warning: step %lld: disk %zu at x = %g m, y = %g m moves at %g C (|v| + |omega| r), "
                     "above %g C: outside the coupling's low-Mach range from here on (recorded in summary.json)\n",
                     model.steps(), i, x[i], y[i], speed, units::kMaxDiskSpeed);
      }
      continue;
    }
    std::ostringstream where, what;
    where << "disk " << i << " at x = " << x[i] << " m, y = " << y[i] << " m";
    std::string hint;
    if (!inside) {
      what << "disk left the lattice [0, " << lx << "] x [0, " << ly << "] m";
      hint = "the coupling maps disks inside the lattice only: add a [[sinks]] region where disks leave, or walls";
    } else {
      what << "disk surface speed |v| + |omega| r = " << speed * C << " m/s = " << speed << " C, at or above "
           << units::kStopDiskSpeed << " C";
      hint = "far beyond the coupling's low-Mach range: lower the driving (pressure drop, velocities, forces) or lambda";
    }
    Diverged d(model.steps(), where.str(), what.str(), hint);
    d.kind = "particle";
    d.index = (long long)i;
    d.value = inside ? speed : NAN;
    throw d;
  }
}

// Steady-state check (run.steady_tol) on the mean of the two-step means at t and t - 1,
// m(t) = (u(t) + 2 u(t-1) + u(t-2)) / 4 (the binomial 1-2-1 filter: a steady field passes unchanged, a
// mode of frequency w is multiplied by cos^2(w/2), so that the lattice's undamped, nearly period-2
// "staggered" mode at w = pi + e is reduced to (e/2)^2 of its amplitude). m is written into `now`;
// returns max|m - m_before| / max|m| and sets `period2` to max|u(t) - u(t-1)| / 2 / max|m|, the
// amplitude of the period-2 mode that the filter removed.
double steady_residual(lb::MacroFields& now, const lb::MacroFields& prev1, const lb::MacroFields& prev2,
                       const lb::MacroFields& before, double& period2) {
  double dmax = 0, umax = 0, amax = 0;
  for (std::size_t c = 0; c < now.ux.size(); ++c) {
    const double mx = 0.25 * (now.ux[c] + 2.0 * prev1.ux[c] + prev2.ux[c]);
    const double my = 0.25 * (now.uy[c] + 2.0 * prev1.uy[c] + prev2.uy[c]);
    amax = std::max(amax, 0.5 * std::hypot(now.ux[c] - prev1.ux[c], now.uy[c] - prev1.uy[c]));
    now.ux[c] = mx, now.uy[c] = my;
    now.rho[c] = 0.25 * (now.rho[c] + 2.0 * prev1.rho[c] + prev2.rho[c]);
    dmax = std::max(dmax, std::hypot(mx - before.ux[c], my - before.uy[c]));
    umax = std::max(umax, std::hypot(mx, my));
  }
  if (umax == 0.0) {
    period2 = amax == 0.0 ? 0.0 : INFINITY;
    return dmax == 0.0 ? 0.0 : INFINITY;
  }
  period2 = amax / umax;
  return dmax / umax;
}

// Steady runs: after step s, keep u(s) as u(t-1) (and the previous one as u(t-2)) of the next check
// at t = s + 1 or s + 2.
void keep_previous(const Model& model, long long s, long long check, LoopState& st) {
  if ((s + 1) % check != 0 && (s + 2) % check != 0) return;
  std::swap(st.prev2, st.prev1);
  model.fluid()->fields(st.prev1);
}

// Steady runs with an adaptive step: after a change of the LB step by s = dt'/dt the kept fields are in
// the old step's lattice units; their velocities x s (u_lattice = u dt / h) compare with the new ones.
void rescale_kept(LoopState& st, double s) {
  for (auto* m : {&st.before, &st.prev1, &st.prev2})
    for (std::size_t c = 0; c < m->ux.size(); ++c) m->ux[c] *= s, m->uy[c] *= s;
}

// When the next checkpoint is due: every `every` steps, or `seconds` of wall time after the last one.
class CheckpointClock {
 public:
  explicit CheckpointClock(const LoopOptions& opt) : opt_(opt), last_(Clock::now()) {}
  bool due(long long step) {
    if (!opt_.checkpoint) return false;
    const bool d = (opt_.checkpoint_every > 0 && step % opt_.checkpoint_every == 0) ||
                   (opt_.checkpoint_seconds > 0 && seconds_since(last_) >= opt_.checkpoint_seconds);
    if (d) last_ = Clock::now();
    return d;
  }

 private:
  const LoopOptions& opt_;
  Clock::time_point last_;
};

bool stop_requested(const LoopOptions& opt) { return opt.stop && *opt.stop; }

// The progress report of a phase (LoopOptions::progress): `phase` names it, steps count from 0 at
// its start (or the run's, for the main phase) to `total`; `rate` is steps per second of stepping.
class ProgressReport {
 public:
  ProgressReport(const LoopOptions& opt, const char* phase)
      : mode_(opt.progress), every_(opt.progress == LoopOptions::Progress::terminal ? 1.0 : opt.progress_every_s),
        phase_(phase), last_(Clock::now()) {}
  bool due() const { return mode_ != LoopOptions::Progress::off && seconds_since(last_) > every_; }
  void show(long long step, long long total, double t, double rate, const std::string& extra = "") {
    last_ = Clock::now();
    const double eta = rate > 0 ? double(total - step) / rate : 0.0;
    const bool term = mode_ == LoopOptions::Progress::terminal;
    std::fprintf(stderr, "%s%sstep %lld / %lld  t = %.4g s  %.1f steps/s  ETA %.0f s%s%s", term ? "\r" : "lbde: ", phase_,
                 step, total, t, rate, eta, extra.c_str(), term ? "" : "\n");
    std::fflush(stderr);
    shown_ = true;
  }
  void end() {  // the terminal line is erased at the end of its phase
    if (shown_ && mode_ == LoopOptions::Progress::terminal) std::fprintf(stderr, "\r%120s\r", "");
    shown_ = false;
  }

 private:
  LoopOptions::Progress mode_;
  double every_;
  const char* phase_;
  Clock::time_point last_;
  bool shown_ = false;
};

}  // namespace

RunResult run_loop(Model& model, const scene::RunSpec& run, const std::vector<std::unique_ptr<Reporter>>& reporters,
                   const LoopOptions& opt) {
  LoopState state;
  return run_loop(model, run, reporters, opt, state);
}

RunResult run_loop(Model& model, const scene::RunSpec& run, const std::vector<std::unique_ptr<Reporter>>& reporters,
                   const LoopOptions& opt, LoopState& st) {
  RunResult& res = st.res;
  res.steady = st.monitor.estimate(), res.steady_fields = st.monitor.fields_estimate();
  if (st.main_done) return res;  // resumed in the output.mean_last phase
  long long target = run.steps;
  // run.time: the step count it rounds to with a fixed step; with an adaptive one the steps are not
  // known ahead, and the run ends at the first step that reaches the time (Model::reached_time).
  const bool timed = run.mode == scene::RunSpec::Mode::Time && model.step_control();
  if (run.mode == scene::RunSpec::Mode::Time) target = timed ? LLONG_MAX : std::llround(run.time / model.dt());
  if (run.mode == scene::RunSpec::Mode::Steady) target = run.max_steps;
  auto done = [&] { return model.steps() >= target || (timed && model.reached_time(run.time)); };
  // The steps the progress line counts to: the target, or (adaptive, run.time) the steps left at the current step.
  auto total = [&] {
    return timed ? model.steps() + std::max(0LL, std::llround((run.time - model.time()) / model.dt())) : target;
  };
  const bool fluid = model.fluid() != nullptr;
  const long long check = run.mode == scene::RunSpec::Mode::Steady && fluid ? run.check_every : 0;
  const double cells = double(model.lattice_cells());

  const auto t0 = Clock::now();
  const double wall0 = res.wall_time_s;
  CheckpointClock ckpt(opt);
  auto checkpoint = [&] {
    res.wall_time_s = wall0 + seconds_since(t0);
    res.steps = model.steps();
    res.time = model.time();
    opt.checkpoint(st);
  };
  lb::MacroFields now;
  if (!st.started) {
    if (check) model.fluid()->fields(st.before);
    if (check) {  // a first check at step 1 or 2 takes u(0) for the steps before 0
      model.fluid()->fields(st.prev1);
      st.prev2 = st.prev1;
      keep_previous(model, 0, check, st);
    }
    for (auto& r : reporters) r->observe(model, done());
    st.monitor.start(model, run);
    st.started = true;
  }
  ProgressReport progress(opt, "");
  double dt_before = model.dt();  // a change of the LB step (adaptive runs) rescales the steady check's fields
  SteadyMonitor& monitor = st.monitor;  // run.steady_quantity: what the steady check stops on
  try {
    while (!done() && !st.main_done) {
      const auto ts = Clock::now();
      try {
        model.step();
      } catch (const dem::DivergenceError& e) {
        static const char* kinds[] = {"particle", "contact", "wall_contact", "system"};
        // A non-finite hydrodynamic load is the fluid diverging around a disk in the LB step being
        // taken: the fluid's step and remedy.
        const bool fluid = dynamic_cast<const coupling::FluidLoadDiverged*>(&e) != nullptr;
        Diverged d(fluid ? model.steps() + 1 : e.step(), (fluid ? "fluid around " : "discrete elements: ") + e.object(),
                   e.what(), fluid ? kFluidRemedy : "lower the DE step (coupling.substeps up, or dem.dt down) or the loading");
        d.kind = kinds[static_cast<int>(e.where())];
        d.index = e.index();
        d.other = e.other();
        d.quantity = e.quantity();
        d.value = e.value();
        throw d;
      }
      res.step_time_s += seconds_since(ts);
      if (opt.after_step) opt.after_step();
      if (check && model.dt() != dt_before) rescale_kept(st, model.dt() / dt_before);
      dt_before = model.dt();
      const long long s = model.steps();
      bool last = done();
      if (fluid && (s % run.divergence_every == 0 || last)) check_state(model);
      check_disks(model, res);  // every step: O(disks), negligible against the LB step
      if (model.emptied()) last = true;  // run.stop_when_empty: no free disk left, nothing can move any more
      if (check) monitor.observe(model, s);
      if (check && s % check == 0) {
        model.fluid()->fields(now);
        res.residual = steady_residual(now, st.prev1, st.prev2, st.before, res.period2);
        std::swap(now, st.before);
        if (!std::isfinite(res.residual)) check_state(model);
        const bool steady = monitor.check(res.residual, res.period2, run.steady_tol);
        res.steady = monitor.estimate(), res.steady_fields = monitor.fields_estimate();
        if (steady) {
          res.converged = true;
          last = true;
        }
      }
      if (check && !last) keep_previous(model, s, check, st);
      const bool stopping = !last && stop_requested(opt);
      for (auto& r : reporters) r->observe(model, last);
      if (!last && (ckpt.due(s) || (stopping && opt.checkpoint))) checkpoint();
      if (stopping) {  // the interrupted run's outputs end with its final state
        res.interrupted = true;
        last = true;
        for (auto& r : reporters) r->observe(model, true);
      }
      if (!last && progress.due())
        progress.show(s, total(), model.time(), double(s) / res.step_time_s,
                      check ? "  residual " + std::to_string(res.residual) : "");
      if (last) break;
    }
  } catch (const Diverged&) {  // the diverged run's summary states how long it ran
    res.wall_time_s = wall0 + seconds_since(t0);
    throw;
  }
  progress.end();
  if (!res.interrupted) st.main_done = true;
  res.wall_time_s = wall0 + seconds_since(t0);
  res.steps = model.steps();
  res.time = model.time();
  if (res.step_time_s > 0) {
    res.mlups = cells * double(res.steps) / res.step_time_s * 1e-6;
    res.steps_per_s = double(res.steps) / res.step_time_s;
  }
  return res;
}

bool run_mean_phase(Model& model, long long steps, const LoopOptions& opt, LoopState& st) {
  const auto t0 = Clock::now();
  const double wall0 = st.res.wall_time_s;
  CheckpointClock ckpt(opt);
  st.res.interrupted = false;
  ProgressReport progress(opt, "output.mean_last: ");
  double step_s = 0;  // time in this phase's steps (a resumed phase counts from the resume)
  const long long count0 = st.mean.count();
  while (st.mean.count() < steps) {
    const auto ts = Clock::now();
    model.step();
    step_s += seconds_since(ts);
    if (opt.after_step) opt.after_step();
    st.mean.add(model);
    if (st.mean.count() == steps) break;
    if (progress.due())
      progress.show(st.mean.count(), steps, model.time(), step_s > 0 ? double(st.mean.count() - count0) / step_s : 0.0);
    const bool stopping = stop_requested(opt);
    if (ckpt.due(model.steps()) || (stopping && opt.checkpoint)) {
      st.res.wall_time_s = wall0 + seconds_since(t0);
      opt.checkpoint(st);
    }
    if (stopping) {
      st.res.interrupted = true;
      break;
    }
  }
  progress.end();
  st.res.wall_time_s = wall0 + seconds_since(t0);
  return !st.res.interrupted;
}

namespace {

// The fields of a LoopState that a checkpoint keeps, in file order: one list, walked by the writer
// and the reader alike (as dem/state_io.cpp walks the engine's), so that they cannot disagree.
template <class IO, class S>
void visit_loop_state(IO& io, S& st) {
  io.flag(st.started), io.flag(st.main_done);
  auto& res = st.res;
  io.value(res.steps), io.value(res.time), io.value(res.wall_time_s), io.value(res.step_time_s), io.value(res.mlups);
  io.value(res.steps_per_s), io.flag(res.converged), io.value(res.residual);
  io.value(res.disk_speed_max), io.value(res.disk_fast_step), io.value(res.disk_fast_disk), io.value(res.period2);
  for (auto* m : {&st.before, &st.prev1, &st.prev2}) io.fields(m->rho), io.fields(m->ux), io.fields(m->uy);
  io.mean(st.mean);
  io.monitor(st.monitor);
}

struct LoopWriter {
  io::BinWriter& w;
  void flag(bool b) { w.put(std::uint8_t(b)); }
  template <class T>
  void value(const T& v) { w.put(v); }
  void fields(const std::vector<double>& v) { w.vec(v); }
  void mean(const FieldMean& m) { m.save_state(w); }
  void monitor(const SteadyMonitor& m) { m.save_state(w); }
};

struct LoopReader {
  io::BinReader& r;
  const char* what = "the run-loop state";
  void flag(bool& b) { b = r.get<std::uint8_t>(what) != 0; }
  template <class T>
  void value(T& v) { v = r.get<T>(what); }
  void fields(std::vector<double>& v) { v = r.vec<double>(what); }
  void mean(FieldMean& m) { m.load_state(r); }
  void monitor(SteadyMonitor& m) { m.load_state(r); }
};

}  // namespace

void LoopState::save_state(io::BinWriter& w) const {
  LoopWriter io{w};
  visit_loop_state(io, *this);
}

void LoopState::load_state(io::BinReader& r) {
  res = RunResult{};  // what the list does not hold (interrupted) starts afresh
  LoopReader io{r};
  visit_loop_state(io, *this);
}

}  // namespace lbde::sim
