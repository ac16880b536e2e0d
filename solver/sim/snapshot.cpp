#include "sim/snapshot.hpp"

#include <algorithm>
#include <stdexcept>

namespace lbde::sim {

io::FieldSnapshot snapshot(const lb::Fluid& fluid, const units::UnitConverter& uc, const coupling::Coupler* coupler) {
  lb::MacroFields m;
  io::FieldSnapshot s;
  snapshot_into(fluid, uc, coupler, s, m);
  return s;
}

void snapshot_into(const lb::Fluid& fluid, const units::UnitConverter& uc, const coupling::Coupler* coupler,
                   io::FieldSnapshot& s, lb::MacroFields& m) {
  fluid.fields(m);
  s.nx = fluid.lattice().nx();
  s.ny = fluid.lattice().ny();
  s.h = uc.h();
  s.step = fluid.steps();
  s.time = uc.time_to_si(double(fluid.steps()));
  const std::size_t n = m.rho.size();
  s.ux.resize(n);
  s.uy.resize(n);
  s.rho.resize(n);
  s.p.resize(n);
  s.solid.assign(n, 0);
  for (std::size_t c = 0; c < n; ++c) {
    s.ux[c] = uc.velocity_to_si(m.ux[c]);
    s.uy[c] = uc.velocity_to_si(m.uy[c]);
    s.rho[c] = uc.density_to_si(m.rho[c]);
    s.p[c] = uc.pressure_to_si(m.rho[c]);  // p = c_s^2 (rho - rho0), paper section 2.2
  }
  if (coupler) {
    const auto& map = coupler->solid_map();
    const auto& g = coupler->geometry();
    for (std::size_t c = 0; c < n; ++c) {
      const std::int32_t d = map.owners()[c];
      if (d < 0) continue;
      double ux, uy;
      g.surface_velocity(std::size_t(d), double(c % std::size_t(s.nx)), double(c / std::size_t(s.nx)), ux, uy);
      s.solid[c] = 1;
      s.ux[c] = uc.velocity_to_si(ux);
      s.uy[c] = uc.velocity_to_si(uy);
      s.rho[c] = uc.rho0();
      s.p[c] = 0.0;
    }
  }
}

namespace {
// Nodes outside the circular container: flagged solid, with the wall's velocity omega x r there.
void mark_container(const Model& model, io::FieldSnapshot& s) {
  if (!model.container()) return;
  const auto& c = model.scene().container;
  const auto& outside = model.container()->mask();
  for (std::size_t n = 0; n < outside.size(); ++n) {
    if (outside[n] < 0) continue;
    const double x = (double(n % std::size_t(s.nx)) + 0.5) * s.h, y = (double(n / std::size_t(s.nx)) + 0.5) * s.h;
    s.solid[n] = 1;
    s.ux[n] = -c.omega * (y - c.centre[1]);
    s.uy[n] = c.omega * (x - c.centre[0]);
    s.rho[n] = model.units()->rho0();
    s.p[n] = 0.0;
  }
}
}  // namespace

io::FieldSnapshot snapshot(const Model& model) {
  io::FieldSnapshot s = snapshot(*model.fluid(), *model.units(), model.coupler());
  mark_container(model, s);
  s.time = model.time();  // the model's clock (with an adaptive step, not steps x the current dt)
  return s;
}

void FieldMean::add(const Model& model) {
  snapshot_into(*model.fluid(), *model.units(), model.coupler(), now_, work_);
  mark_container(model, now_);
  add(now_);
}

void FieldMean::add(const io::FieldSnapshot& now) {
  if (count_++ == 0) {
    sum_ = now;
    return;
  }
  for (std::size_t c = 0; c < now.ux.size(); ++c) {
    sum_.ux[c] += now.ux[c];
    sum_.uy[c] += now.uy[c];
    sum_.rho[c] += now.rho[c];
    sum_.p[c] += now.p[c];
  }
}

io::FieldSnapshot FieldMean::mean(long long step, double time) const {
  io::FieldSnapshot m = sum_;
  const double inv = count_ > 0 ? 1.0 / double(count_) : 0.0;
  for (std::size_t c = 0; c < m.ux.size(); ++c) {
    m.ux[c] *= inv;
    m.uy[c] *= inv;
    m.rho[c] *= inv;
    m.p[c] *= inv;
  }
  m.step = step;
  m.time = time;
  return m;
}

void FieldMean::save_state(io::BinWriter& w) const {
  w.put(count_);
  w.put(std::int64_t(sum_.nx)), w.put(std::int64_t(sum_.ny)), w.put(sum_.h), w.put(sum_.time), w.put(sum_.step);
  for (const auto* v : {&sum_.ux, &sum_.uy, &sum_.rho, &sum_.p}) w.vec(*v);
  w.vec(sum_.solid);
}

void FieldMean::load_state(io::BinReader& r) {
  count_ = r.get<long long>("the field mean");
  sum_.nx = int(r.get<std::int64_t>("the field mean"));
  sum_.ny = int(r.get<std::int64_t>("the field mean"));
  sum_.h = r.get<double>("the field mean");
  sum_.time = r.get<double>("the field mean");
  sum_.step = r.get<long long>("the field mean");
  for (auto* v : {&sum_.ux, &sum_.uy, &sum_.rho, &sum_.p}) *v = r.vec<double>("the field mean");
  sum_.solid = r.vec<std::uint8_t>("the field mean");
  const std::size_t n = std::size_t(std::max(0, sum_.nx)) * std::size_t(std::max(0, sum_.ny));
  if (count_ > 0 && (sum_.ux.size() != n || sum_.uy.size() != n || sum_.rho.size() != n || sum_.p.size() != n))
    throw std::runtime_error("truncated or corrupt data reading the field mean");
}

io::FieldSnapshot advance_and_average(Model& model, long long steps) {
  FieldMean mean;
  for (long long s = 0; s < steps; ++s) {
    model.step();
    mean.add(model);
  }
  return mean.mean(model.steps(), model.time());
}

}  // namespace lbde::sim
