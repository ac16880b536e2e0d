#include "app/summary.hpp"

#include <cmath>

#include "io/atomic_file.hpp"
#include "units/lattice_limits.hpp"

namespace lbde::app {

nlohmann::json lattice_json(const sim::LatticeParams& p) {
  nlohmann::json j = {{"nx", p.nx}, {"ny", p.ny}, {"h", p.h}, {"dt", p.dt}, {"C", p.C}, {"cs", p.cs},
                      {"tau", p.tau}, {"nu_lattice", p.nu_lattice}, {"u_ref", p.u_ref},
                      {"u_ref_from", p.u_ref_from}, {"mach", p.mach}, {"reynolds", p.reynolds},
                      {"reynolds_length", p.reynolds_length}, {"reynolds_length_from", p.reynolds_length_from}};
  if (p.tau_minus > 0) j["tau_minus"] = p.tau_minus;
  return j;
}

nlohmann::json summary_json(const sim::Model& model, const std::string& status, const sim::ThreadSetting& threads) {
  const auto& sc = model.scene();
  nlohmann::json j = {{"status", status}, {"scene_file", sc.file}, {"scene", sc.resolved},
                      {"threads", threads.threads}, {"threads_from", threads.source}, {"dt", model.dt()}};
  j["kind"] = model.coupler() ? "coupled" : model.fluid() ? "fluid" : "dem";
  if (const auto* f = model.fluid()) {
    j["lattice"] = lattice_json(sim::lattice_params(sc, *model.scene_units()));  // the scene's own step
    j["lattice"]["storage"] = f->storage_name();  // in place (AA) or two lattices: the same bits
    j["lattice"]["kernel_isa"] = f->sweep().isa();
  }
  if (model.engine()) j["dem"] = model.dem_info();
  return j;
}

void add_disk_speed(nlohmann::json& j, const sim::RunResult& r, const sim::Model& model) {
  if (!model.coupler()) return;
  j["disk_speed"] = {{"max_over_C", r.disk_speed_max}, {"limit_over_C", units::kMaxDiskSpeed},
                     {"first_above_limit_step", r.disk_fast_step}, {"first_above_limit_disk", r.disk_fast_disk}};
}

void add_result(nlohmann::json& j, const sim::RunResult& r, const sim::Model& model) {
  j["steps"] = r.steps;
  j["time"] = r.time;
  j["wall_time_s"] = r.wall_time_s;
  j["step_time_s"] = r.step_time_s;
  j["steps_per_s"] = r.steps_per_s;
  if (model.fluid()) {
    j["mlups"] = r.mlups;
    j["converged"] = r.converged;
    // Steady runs only (run.steady_tol); null in fixed-step runs, which never check.
    j["residual"] = r.residual >= 0 ? nlohmann::json(r.residual) : nlohmann::json(nullptr);
    if (model.scene().run.mode == scene::RunSpec::Mode::Steady)
      j["steady_check"] = {{"compares", "max|m(t) - m(t - check_every)| / max|m(t)|, m(t) = (u(t) + 2 u(t-1) + u(t-2)) / 4 "
                                        "(the mean of the two-step means at t and t-1)"},
                           {"check_every", model.scene().run.check_every},
                           {"period2_amplitude", r.period2 >= 0 ? nlohmann::json(r.period2) : nlohmann::json(nullptr)}};
    if (model.scene().run.mode == scene::RunSpec::Mode::Steady) {  // sim/steady_monitor.hpp; NaN / inf as null
      auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
      auto est = [&](const sim::SteadyEstimate& e) {
        return nlohmann::json{{"quantity", e.quantity}, {"checks", e.checks}, {"value", num(e.value)},
                              {"change", num(e.change)}, {"rate", num(e.rate)}, {"remaining", num(e.remaining)}, {"drift", num(e.drift)},
                              {"period2", num(e.period2)}, {"estimate", num(e.estimate)}};
      };
      j["steady_check"]["quantity"] = model.scene().run.steady_quantity;  // what run.steady_tol judged
      j["steady_check"]["iteration_error"] = est(r.steady);
      j["steady_check"]["iteration_error_fields"] = est(r.steady_fields);
    }
  }
  add_disk_speed(j, r, model);
  if (const auto* c = model.step_control()) {
    const auto& run = model.scene().run;
    j["adaptive_step"] = {
        {"max_mach", c->bounded() ? nlohmann::json(run.max_mach) : nlohmann::json(nullptr)},
        {"schedule", !c->bounded()}, {"mach_every", run.mach_every}, {"dt_unit", model.unit_dt()},
        {"n_scene", c->n_max()}, {"n_final", c->n()}, {"n_min", c->n_min_seen()}, {"changes", c->changes()},
        {"dt_final", model.dt()}, {"lambda_final", model.units()->lambda()},
        // u/C at the looks (every mach_every steps): the largest, and the looks above the bound
        {"mach_max_at_looks", c->mach_max_seen()}, {"looks_over_bound", c->looks_over_bound()}};
  }
  if (model.scene().run.stop_when_empty) j["emptied"] = model.emptied();  // the run ended with no free disk left
  if (const auto* e = model.engine()) {
    const long long de_steps = e->step_count();
    j["dem_steps"] = de_steps;
    j["dem_disk_steps_per_s"] = r.step_time_s > 0 ? double(de_steps) * double(e->size()) / r.step_time_s : 0.0;
    const auto en = e->energies();
    j["dem_final"] = {{"kinetic", en.kinetic_translational + en.kinetic_rotational},
                      {"elastic", en.elastic_normal + en.elastic_shear},
                      {"energy_balance_residual", en.balance_residual},
                      {"contacts", en.n_contacts}, {"bonds", en.n_bonds},
                      {"bonds_broken_tensile", en.bonds_broken_tensile}, {"bonds_broken_shear", en.bonds_broken_shear}};
  }
  if (const auto* c = model.coupler()) {
    const auto& L = c->mass_ledger();
    const auto& uc = *model.units();
    j["coupling"] = {{"substeps", c->options().substeps}, {"dt_dem", c->dt_dem()},
                     {"radius_factor", c->options().radius_factor}, {"thickness", c->options().thickness},
                     {"nodes_covered", L.nodes_covered}, {"nodes_uncovered", L.nodes_uncovered},
                     {"mass_covered", uc.mass_per_depth_to_si(L.covered)},
                     {"mass_uncovered", uc.mass_per_depth_to_si(L.uncovered)},
                     // boundary links between fluid and disk nodes at the end of the run (ParticleBoundary)
                     {"links", c->particle_boundary().link_count()}};
    // Wall-clock seconds of each part of the coupled steps of this process (Coupler::timers()).
    const auto& t = c->timers();
    // The phases of Coupler::step (the benchmark's step split): map, fluid step (collide-stream
    // with the domain boundaries, plus the disk links fused into it), force hand-over, DE sub-steps.
    j["step_parts_s"] = {{"map", t.map_s}, {"collide_stream", t.collide_stream_s}, {"links", t.links_s},
                         {"fluid_step", t.collide_stream_s + t.links_s}, {"hand_over", t.hand_over_s},
                         {"forces", t.forces_s}, {"dem", t.dem_s}, {"steps", t.steps}, {"dem_steps", t.dem_steps}};
    if (t.steps > 0) {
      const double per = 1e3 / double(t.steps);
      j["step_parts_ms_per_step"] = {{"map", t.map_s * per}, {"fluid_step", (t.collide_stream_s + t.links_s) * per},
                                     {"links", t.links_s * per}, {"hand_over", t.hand_over_s * per},
                                     {"dem", t.dem_s * per},
                                     {"total", (t.map_s + t.collide_stream_s + t.forces_s + t.dem_s) * per}};
    }
  }
}

void write_summary(const std::string& dir, const nlohmann::json& j) {
  io::write_atomically(dir + "/summary.json", j.dump(2) + "\n");
}

}  // namespace lbde::app
