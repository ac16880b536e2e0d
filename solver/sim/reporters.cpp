#include "sim/reporters.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "io/particle_snapshot.hpp"
#include "sim/snapshot.hpp"

namespace lbde::sim {

Monitors monitors(const Model& model) {
  Monitors m;
  const lb::Fluid& fluid = *model.fluid();
  const auto& uc = *model.units();
  const std::int32_t* solid = model.solid_mask();
  double mass = 0, jx = 0, jy = 0, ke = 0, umax2 = 0;
  const auto& lat = fluid.lattice();
  std::vector<lb::Moments> row(static_cast<std::size_t>(lat.nx()));
  for (int j = 0; j < lat.ny(); ++j) {
    fluid.row_moments(j, row.data());
    for (int i = 0; i < lat.nx(); ++i) {
      if (solid && solid[std::size_t(i) + std::size_t(lat.nx()) * j] >= 0) continue;
      const lb::Moments& q = row[std::size_t(i)];
      const double u2 = q.ux * q.ux + q.uy * q.uy;
      mass += q.rho;
      jx += q.rho * q.ux;
      jy += q.rho * q.uy;
      ke += 0.5 * q.rho * u2;
      if (!(u2 <= umax2)) umax2 = u2;  // NaN propagates
    }
  }
  m.finite = std::isfinite(mass) && std::isfinite(jx) && std::isfinite(jy) && std::isfinite(umax2);
  const double C = uc.lattice_speed();
  m.mass = uc.mass_per_depth_to_si(mass);
  m.momentum_x = uc.mass_per_depth_to_si(jx) * C;
  m.momentum_y = uc.mass_per_depth_to_si(jy) * C;
  m.kinetic_energy = uc.mass_per_depth_to_si(ke) * C * C;
  m.max_velocity = std::sqrt(umax2) * C;
  m.max_mach = std::sqrt(umax2);  // lattice velocity / C
  return m;
}

io::ParticleSnapshot particle_snapshot(const Model& model) {
  const dem::Engine& e = *model.engine();
  io::ParticleSnapshot s;
  s.time = model.time();
  s.step = model.steps();
  auto copy = [](auto span) { return std::vector<double>(span.begin(), span.end()); };
  s.x = copy(e.x()), s.y = copy(e.y()), s.radius = copy(e.radius()), s.vx = copy(e.vx()), s.vy = copy(e.vy());
  s.omega = copy(e.omega()), s.theta = copy(e.theta());
  s.fx = copy(e.force_x()), s.fy = copy(e.force_y()), s.torque = copy(e.torque());
  const std::size_t n = e.size();
  s.hfx.assign(n, 0.0), s.hfy.assign(n, 0.0), s.htorque.assign(n, 0.0);
  if (const auto* c = model.coupler(); c && c->applied_fx().size() == n)
    s.hfx = c->applied_fx(), s.hfy = c->applied_fy(), s.htorque = c->applied_torque();
  s.bonds = e.bond_counts();
  s.motion.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.motion[i] = static_cast<std::uint8_t>(e.motion(i));
  return s;
}

namespace {
std::string numbered(const char* stem, long long step, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%09lld.%s", stem, step, ext);
  return name;
}
}  // namespace

void FluidSeriesReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last)) return;
  const std::string name = numbered("fields", model.steps(), "vti");
  write_vti(dir_ + "/" + name, snapshot(model));
  pvd_.add(model.time(), name);
}

void FluidCsvReporter::observe(const Model& model, bool last) {
  if (last || !when_.due(model.steps(), false)) return;  // the final state is fields_final.csv
  io::write_fields_csv(dir_ + "/" + numbered("fields", model.steps(), "csv"), snapshot(model));
}

void ParticleSeriesReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last)) return;
  const std::string name = numbered("particles", model.steps(), "vtp");
  write_vtp(dir_ + "/" + name, particle_snapshot(model));
  pvd_.add(model.time(), name);
}

TimeSeriesReporter::TimeSeriesReporter(const std::string& path, long long every, const Model& model,
                                       io::TimeSeriesCsv::Open mode)
    : when_(every) {
  std::vector<std::string> cols{"step", "time"};
  if (model.fluid())
    for (const char* c : {"mass", "momentum_x", "momentum_y", "kinetic_energy", "max_velocity", "max_mach"})
      cols.push_back(c);
  if (model.engine())
    for (const char* c : {"dem_kinetic", "dem_elastic", "dem_dissipated", "dem_work", "dem_energy_residual",
                          "contacts", "bonds", "bonds_broken", "particles_active"})
      cols.push_back(c);
  if (model.coupler())
    for (const char* c : {"hydro_fx_total", "hydro_fy_total", "mass_covered", "mass_uncovered"}) cols.push_back(c);
  if (model.engine() && !model.scene().dem.sinks.empty())
    for (const char* c : {"removed_count", "removed_mass"}) cols.push_back(c);
  if (model.step_control())  // adaptive LB step: the step [s], its units n and lambda+
    for (const char* c : {"dt_lb", "lb_substeps", "lambda"}) cols.push_back(c);
  csv_ = std::make_unique<io::TimeSeriesCsv>(path, cols, mode);
}

void TimeSeriesReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last)) return;
  std::vector<double> row{double(model.steps()), model.time()};
  if (model.fluid()) {
    const Monitors m = monitors(model);
    row.insert(row.end(), {m.mass, m.momentum_x, m.momentum_y, m.kinetic_energy, m.max_velocity, m.max_mach});
  }
  if (const dem::Engine* e = model.engine()) {
    const dem::Energies en = e->energies();
    std::size_t active = 0;
    for (std::size_t i = 0; i < e->size(); ++i) active += e->motion(i) != dem::Motion::inactive;
    row.insert(row.end(),
               {en.kinetic_translational + en.kinetic_rotational, en.elastic_normal + en.elastic_shear,
                en.dissipated_viscous + en.dissipated_local_damping + en.dissipated_friction + en.released_bond_breakage,
                en.work_gravity + en.work_external + en.work_boundaries, en.balance_residual, double(en.n_contacts),
                double(en.n_bonds), double(en.bonds_broken_tensile + en.bonds_broken_shear), double(active)});
  }
  if (const auto* c = model.coupler()) {
    double fx = 0, fy = 0;
    for (double v : c->applied_fx()) fx += v;
    for (double v : c->applied_fy()) fy += v;
    const auto& uc = *model.units();
    row.insert(row.end(), {fx, fy, uc.mass_per_depth_to_si(c->mass_ledger().covered),
                           uc.mass_per_depth_to_si(c->mass_ledger().uncovered)});
  }
  if (model.engine() && !model.scene().dem.sinks.empty())
    row.insert(row.end(), {double(model.removals().size()), model.removed_mass()});
  if (const StepControl* c = model.step_control())
    row.insert(row.end(), {model.dt(), double(c->n()), model.units()->lambda()});
  csv_->row(row);
}

ParticleSeriesCsvReporter::ParticleSeriesCsvReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode)
    : when_(every), csv_(path, {"step", "time", "id", "x", "y", "vx", "vy", "omega", "motion"}, mode) {}

void ParticleSeriesCsvReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last)) return;
  const dem::Engine& e = *model.engine();
  for (std::size_t i = 0; i < e.size(); ++i)
    csv_.row({double(model.steps()), model.time(), double(i), e.x()[i], e.y()[i], e.vx()[i], e.vy()[i], e.omega()[i],
              double(static_cast<int>(e.motion(i)))});
}

ContactReporter::ContactReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode)
    : when_(every),
      csv_(path, {"step", "time", "i", "j", "wall", "nx", "ny", "px", "py", "overlap", "fn", "fs", "bonded", "bond_broken"},
           mode) {}

void ContactReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last)) return;
  for (const auto& c : model.engine()->contacts())
    csv_.row({double(model.steps()), model.time(), double(c.i), double(c.j), double(c.wall), c.nx, c.ny, c.px, c.py,
              c.overlap, c.fn, c.fs, c.bonded ? 1.0 : 0.0, c.bond_broken ? 1.0 : 0.0});
}

RemovalReporter::RemovalReporter(const std::string& path, io::TimeSeriesCsv::Open mode)
    : csv_(path, {"step", "time", "id", "mass", "x", "y", "removed_mass_total"}, mode) {}

void RemovalReporter::observe(const Model& model, bool) {
  const auto& rem = model.removals();
  double total = 0;
  for (std::size_t k = 0; k < written_; ++k) total += rem[k].mass;
  for (; written_ < rem.size(); ++written_) {
    const auto& r = rem[written_];
    total += r.mass;
    csv_.row({double(r.step), r.time, double(r.disk), r.mass, r.x, r.y, total});
  }
}

BondBreakReporter::BondBreakReporter(const std::string& path, io::TimeSeriesCsv::Open mode)
    : csv_(path, {"step", "time", "i", "j", "wall", "shear", "x", "y"}, mode) {}

void BondBreakReporter::observe(const Model& model, bool) {
  const auto& log = model.engine()->bond_breaks();
  if (written_ > log.size()) written_ = 0;  // the log was cleared
  const auto x = model.engine()->x(), y = model.engine()->y();
  for (; written_ < log.size(); ++written_) {
    const auto& b = log[written_];
    csv_.row({double(model.steps()), b.time, double(b.i), double(b.j), double(b.wall), b.shear ? 1.0 : 0.0,
              x[std::size_t(b.i)], y[std::size_t(b.i)]});
  }
}

HydroForceReporter::HydroForceReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode)
    : when_(every),
      csv_(path, {"step", "time", "disk", "fx", "fy", "torque", "fx_step", "fy_step", "torque_step"}, mode) {}

void HydroForceReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last) || model.steps() == 0) return;
  const auto& c = *model.coupler();
  for (std::size_t d = 0; d < c.applied_fx().size(); ++d)
    csv_.row({double(model.steps()), model.time(), double(d), c.applied_fx()[d], c.applied_fy()[d],
              c.applied_torque()[d], c.step_fx()[d], c.step_fy()[d], c.step_torque()[d]});
}

ContainerReporter::ContainerReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode)
    : when_(every), csv_(path, {"step", "time", "fx", "fy", "torque"}, mode) {}

void ContainerReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last) || model.steps() == 0) return;
  const auto& c = *model.container();
  const auto& uc = *model.units();
  // The last step's link sums (no two-step average), per unit depth: N/m and N m/m.
  csv_.row({double(model.steps()), model.time(), uc.force_per_depth_to_si(c.fx()), uc.force_per_depth_to_si(c.fy()),
            uc.torque_per_depth_to_si(c.torque())});
}

}  // namespace lbde::sim
