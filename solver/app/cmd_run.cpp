// `lbde run`: read the scene, build the model it declares, run it, write the outputs and summary.json.
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/commands.hpp"
#include "app/summary.hpp"
#include "io/csv_writer.hpp"
#include "io/particle_snapshot.hpp"
#include "scene/scene_error.hpp"
#include "sim/checkpoint.hpp"
#include "sim/memory_estimate.hpp"
#include "sim/pressure_columns.hpp"
#include "sim/snapshot.hpp"
#include "sim/threads.hpp"

namespace lbde::app {
namespace {

// Set by SIGINT / SIGTERM; the run loop ends at the next step boundary and the outputs are closed.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void request_stop(int) { g_stop = 1; }

// A bad scene must not leave an earlier run's summary.json claiming success.
void mark_stale_summary(const std::string& dir, const std::string& message) {
  const std::string path = dir + "/summary.json";
  if (std::filesystem::exists(path)) write_summary(dir, {{"status", "error"}, {"error", message}});
}

std::vector<std::unique_ptr<sim::Reporter>> make_reporters(const scene::Scene& sc, const sim::Model& model,
                                                           const std::string& out, io::TimeSeriesCsv::Open mode) {
  std::vector<std::unique_ptr<sim::Reporter>> r;
  if (model.fluid() && sc.output.vtk) r.push_back(std::make_unique<sim::FluidSeriesReporter>(out, sc.output.vtk_every));
  if (model.fluid() && sc.output.fields_csv_every > 0)
    r.push_back(std::make_unique<sim::FluidCsvReporter>(out, sc.output.fields_csv_every));
  if (model.engine() && sc.output.vtk)
    r.push_back(std::make_unique<sim::ParticleSeriesReporter>(out, sc.output.particles_every));
  r.push_back(std::make_unique<sim::TimeSeriesReporter>(out + "/timeseries.csv", sc.output.monitor_every, model, mode));
  if (model.engine() && sc.output.particle_series_every > 0)
    r.push_back(std::make_unique<sim::ParticleSeriesCsvReporter>(out + "/particles_series.csv",
                                                                 sc.output.particle_series_every, mode));
  if (model.engine() && sc.output.contacts_every > 0)
    r.push_back(std::make_unique<sim::ContactReporter>(out + "/contacts.csv", sc.output.contacts_every, mode));
  if (model.engine() && sc.dem.bond_at_start)
    r.push_back(std::make_unique<sim::BondBreakReporter>(out + "/bond_breaks.csv", mode));
  if (model.engine() && !sc.dem.sinks.empty())
    r.push_back(std::make_unique<sim::RemovalReporter>(out + "/removed.csv", mode));
  if (model.fluid() && !sc.output.pressure_columns.empty())
    r.push_back(std::make_unique<sim::PressureColumnReporter>(
        out + "/pressure_columns.csv", sc.output.pressure_columns,
        sc.output.pressure_columns_every ? sc.output.pressure_columns_every : sc.output.monitor_every, model, mode));
  if (model.coupler())
    r.push_back(std::make_unique<sim::HydroForceReporter>(
        out + "/hydro_forces.csv", sc.output.forces_every ? sc.output.forces_every : sc.output.monitor_every, mode));
  if (model.container())
    r.push_back(std::make_unique<sim::ContainerReporter>(
        out + "/container.csv", sc.output.forces_every ? sc.output.forces_every : sc.output.monitor_every, mode));
  return r;
}

}  // namespace

int cmd_run(const CliArgs& args) {
  scene::Scene sc;
  std::unique_ptr<sim::Model> model;
  sim::ThreadSetting threads;
  std::optional<sim::ThreadGovernor> governor;  // fewer threads while other processes hold CPUs
  try {
    sc = scene::load_scene(args.scene, args.overrides, args.unsets);
    const auto need = sim::estimate_memory(sc);
    sim::check_memory(sc, need, sim::available_memory());  // before anything large is allocated
    // decided once, before anything is built: every parallel region of the run obeys it
    threads = sim::decide_threads(args.threads, sc.run.threads);
    sim::apply_threads(threads);
    // The governor's first look, before the model is built: a change it sees can be confirmed by the
    // look before the first step (period / 10 later), so that no step runs oversubscribed.
    governor.emplace(threads.threads);
    governor->poll();
    try {
      model = std::make_unique<sim::Model>(sc, threads.threads);
    } catch (const std::bad_alloc&) {  // the estimate fitted, the allocation did not
      throw scene::SceneError(sc.file, sc.has_fluid ? sc.domain.resolution_key : "dem.particles_csv",
                              "out of memory building the scene (estimated " + sim::format_bytes(need.total) + ")");
    }
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "lbde: error: %s\n", e.what());
    if (!args.resume) mark_stale_summary(args.out, e.what());
    return kBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) {
    std::fprintf(stderr, "lbde: error: %s: cannot create output directory: %s\n", args.out.c_str(),
                 ec.message().c_str());
    return kFailure;
  }
  // Checkpoint and resume: the loop state, the model and the reporters from DIR/checkpoint.bin.
  const std::string ckpt = args.out + "/checkpoint.bin";
  const std::string fingerprint = sim::scene_fingerprint(sc);
  sim::LoopState state;
  if (!args.resume) std::filesystem::remove(ckpt, ec);  // a fresh run never resumes an older one
  const auto reporters = make_reporters(sc, *model, args.out,
                                        args.resume ? io::TimeSeriesCsv::Open::resume : io::TimeSeriesCsv::Open::fresh);
  if (args.resume) {
    try {
      sim::read_checkpoint(ckpt, fingerprint, *model, reporters, state);
    } catch (const sim::CheckpointError& e) {
      std::fprintf(stderr, "lbde: error: %s: %s%s%s\n", ckpt.c_str(), e.key.c_str(), e.key.empty() ? "" : ": ", e.what());
      return kBadInput;
    }
  }
  const long long resumed_from = args.resume ? model->steps() : -1;
  const bool mean_phase_resumed = state.main_done;

  auto summary = summary_json(*model, "running", threads);
  if (args.resume) summary["resumed_from_step"] = resumed_from;
  write_summary(args.out, summary);

  sim::LoopOptions opt;
  using Progress = sim::LoopOptions::Progress;
  opt.progress = args.quiet ? Progress::off : isatty(STDERR_FILENO) ? Progress::terminal : Progress::lines;
  opt.stop = &g_stop;
  opt.checkpoint_every = sc.output.checkpoint_every;
  opt.checkpoint_seconds = 60.0 * sc.output.checkpoint_minutes;
  // Fewer threads while other processes hold CPUs (same results; summary.json says how often).
  long long steps_with_fewer = 0;
  int applied = threads.threads;
  const auto govern = [&] {
    const int n = governor->poll();
    if (n != applied) {
      sim::apply_threads({n, threads.source});
      if (model->engine()) model->engine()->set_num_threads(n);
      applied = n;
    }
  };
  govern();  // the look before the first step
  opt.after_step = [&] {
    if (applied < threads.threads) ++steps_with_fewer;  // the step just taken
    govern();
  };
  const auto add_governor = [&](nlohmann::json& j) {
    j["threads_governor"] = {{"steps_with_fewer_threads", steps_with_fewer}, {"fewest_threads", governor->fewest()},
                             {"reductions", governor->reductions()}};
  };
  long long checkpoint_step = -1;
  opt.checkpoint = [&](const sim::LoopState& st) {
    sim::write_checkpoint(ckpt, fingerprint, *model, reporters, st);
    checkpoint_step = model->steps();
  };
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  try {
    sim::run_loop(*model, sc.run, reporters, opt, state);
  } catch (const sim::Diverged& d) {
    std::fprintf(stderr, "lbde: error: %s: %s\n", sc.file.c_str(), d.what());
    summary["status"] = "diverged";
    summary["wall_time_s"] = state.res.wall_time_s;  // up to the divergence (sim/run_loop.cpp)
    summary["failure"] = {{"step", d.step}, {"where", d.where}, {"message", d.what()}, {"quantity", d.quantity},
                          {"suggestion", d.suggestion}, {"kind", d.kind}, {"index", d.index}, {"other", d.other},
                          {"value", std::isfinite(d.value) ? nlohmann::json(d.value) : nlohmann::json(nullptr)}};
    add_disk_speed(summary, state.res, *model);
    add_governor(summary);
    write_summary(args.out, summary);
    return kDiverged;
  }
  if (!mean_phase_resumed) {  // the final state of the stopping rule (or of the interruption)
    if (model->fluid() && sc.output.fields_csv) io::write_fields_csv(args.out + "/fields_final.csv", sim::snapshot(*model));
    if (model->engine()) io::write_particles_csv(args.out + "/particles_final.csv", sim::particle_snapshot(*model));
  }
  if (model->fluid() && sc.output.mean_last > 0 && !state.res.interrupted) {
    const long long from = state.res.steps + 1;
    if (sim::run_mean_phase(*model, sc.output.mean_last, opt, state)) {
      io::write_fields_csv(args.out + "/fields_mean.csv", state.mean.mean(model->steps(), model->time()));
      summary["mean_last"] = {{"from_step", from}, {"to_step", model->steps()}};
    }
  }
  const sim::RunResult& res = state.res;
  summary["status"] = res.interrupted ? "interrupted" : "ok";
  add_result(summary, res, *model);
  if (checkpoint_step >= 0) summary["checkpoint_step"] = checkpoint_step;
  add_governor(summary);
  write_summary(args.out, summary);
  if (res.interrupted) {
    std::fprintf(stderr, "lbde: %s: interrupted at step %lld; outputs written up to it, checkpoint %s\n",
                 sc.file.c_str(), model->steps(), checkpoint_step >= 0 ? ckpt.c_str() : "not written");
    return kInterrupted;
  }
  if (!args.quiet) {
    std::printf("lbde: %s: %lld steps (t = %.6g s), %.3f s", sc.file.c_str(), res.steps, res.time, res.wall_time_s);
    if (model->fluid()) std::printf(", %.1f MLUPS", res.mlups);
    if (model->engine()) std::printf(", %.3g DE disk-steps/s", summary["dem_disk_steps_per_s"].get<double>());
    if (sc.run.mode == scene::RunSpec::Mode::Steady)
      std::printf("%s", res.converged ? ", converged" : ", NOT converged (max_steps reached)");
    std::printf("\n");
  }
  return kOk;
}

}  // namespace lbde::app
