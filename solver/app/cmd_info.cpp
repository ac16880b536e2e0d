// `lbde info`: the derived lattice parameters of a scene, without running it; `lbde keys`.
#include <cstdio>

#include "app/commands.hpp"
#include "scene/key_registry.hpp"
#include "scene/scene_error.hpp"
#include "sim/fluid_setup.hpp"
#include "sim/memory_estimate.hpp"
#include "sim/model.hpp"
#include "sim/threads.hpp"

namespace lbde::app {

int cmd_info(const CliArgs& args) {
  scene::Scene sc;
  try {
    sc = scene::load_scene(args.scene, args.overrides, args.unsets);
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "lbde: error: %s\n", e.what());
    return kBadInput;
  }
  const auto need = sim::estimate_memory(sc);
  const auto have = sim::available_memory();
  std::unique_ptr<sim::Model> model;
  sim::ThreadSetting threads;
  try {
    sim::check_memory(sc, need, have);  // the model is built only if it fits
    threads = sim::decide_threads(args.threads, sc.run.threads);
    sim::apply_threads(threads);
    model = std::make_unique<sim::Model>(sc, threads.threads);
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "lbde: error: %s\n", e.what());
    return kBadInput;
  }
  std::printf("scene            %s\n", sc.file.c_str());
  std::printf("threads          %d (%s)\n", threads.threads, threads.source.c_str());
  std::printf("kind             %s\n", model->coupler() ? "coupled LB-DE" : model->fluid() ? "fluid (LB)" : "discrete elements (DEM)");
  if (const auto* e = model->engine()) {
    const auto& d = model->dem_info();
    std::printf("particles        %zu (%s mass convention)\n", e->size(), scene::name(sc.dem.mass_convention));
    if (!d["dt_crit"].is_null()) std::printf("DE critical step %.6g s (safe: %.6g s)\n", d["dt_crit"].get<double>(), d["dt_allowed"].get<double>());
    std::printf("DE step          %.6g s", d["dt"].get<double>());
    if (d.contains("substeps")) std::printf(" (%lld sub-steps per LB step)", d["substeps"].get<long long>());
    std::printf("\n");
    if (d.contains("bonds_created")) std::printf("bonds at start   %zu\n", d["bonds_created"].get<std::size_t>());
  }
  std::printf("memory estimate  %s of %s available (%s)\n", sim::format_bytes(need.total).c_str(),
              sim::format_bytes(have.bytes).c_str(), have.from.c_str());
  for (const auto& [what, bytes] : need.parts) std::printf("  %-30s %s\n", what.c_str(), sim::format_bytes(bytes).c_str());
  if (!model->fluid()) return kOk;
  const auto& uc = *model->scene_units();  // the scene's own step (an adaptive one starts there)
  const auto p = sim::lattice_params(sc, uc);
  std::printf("lattice          %d x %d nodes (%zu)\n", p.nx, p.ny, std::size_t(p.nx) * p.ny);
  std::printf("h                %.6g m\n", p.h);
  std::printf("dt               %.6g s\n", p.dt);
  std::printf("C = h/dt         %.6g m/s\n", p.C);
  std::printf("c_s = C/sqrt(3)  %.6g m/s\n", p.cs);
  std::printf("collision        %s, lambda = %.10g", scene::name(sc.collision.model), p.tau);
  if (p.tau_minus > 0) std::printf(", magic = %.6g, lambda- = %.10g", sc.collision.magic, p.tau_minus);
  std::printf("\nnu (lattice)     %.6g\n", p.nu_lattice);
  std::printf("u_ref            %.6g m/s (%s)\n", p.u_ref, p.u_ref_from.empty() ? "no velocity scale" : p.u_ref_from.c_str());
  std::printf("Mach u_ref/C     %.4g%s\n", p.mach, p.mach > 0.1 ? "  (above 0.1: compressibility error > 1%)" : "");
  std::printf("Reynolds u_ref L/nu  %.4g (L = %.6g m: %s)\n", p.reynolds, p.reynolds_length, p.reynolds_length_from.c_str());
  if (const auto* c = model->step_control()) {
    const double n = double(c->n_max());
    char rule[64];
    std::snprintf(rule, sizeof rule, c->bounded() ? "u/C <= %g" : "run.step_changes", sc.run.max_mach);
    std::printf("adaptive step    %s: dt = n x %.6g s, n in [1, %lld] (lambda+ from %.6g to %.6g)\n", rule,
                model->unit_dt(), c->n_max(), 0.5 + (p.tau - 0.5) / n, p.tau);
  }
  const char* names[4] = {"left", "right", "bottom", "top"};
  for (int s = 0; s < 4; ++s) std::printf("boundary %-7s %s\n", names[s], scene::name(sc.sides[s].type));
  return kOk;
}

int cmd_keys(const CliArgs&) {
  std::fputs(scene::keys_markdown().c_str(), stdout);
  return kOk;
}

}  // namespace lbde::app
