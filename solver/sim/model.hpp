#pragma once
// A runnable model built from a scene: only what the scene declares. A fluid-only scene has a
// lattice and no particles; a DEM-only scene has particles and no lattice; a coupled scene has
// both and the coupler between them (paper section 2.3).
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "coupling/container_boundary.hpp"
#include "coupling/coupler.hpp"
#include "dem/engine.hpp"
#include "lb/fluid.hpp"
#include "scene/scene.hpp"
#include "sim/step_control.hpp"
#include "units/unit_converter.hpp"

namespace lbde::sim {

class Model {
 public:
  // `threads`: the DE engine's threads (sim/threads.hpp decides them; 0: the OpenMP default). The
  // lattice's regions follow the OpenMP thread count of the calling thread (sim::apply_threads).
  explicit Model(const scene::Scene& sc, int threads = 0);
  ~Model();

  // One step: an LB step (with its DE sub-steps when coupled), or one DE step (DEM-only); with an
  // adaptive LB step (run.max_mach, run.step_changes), then the step's control (adapt_step).
  void step();
  long long steps() const { return steps_; }
  // s simulated: steps x dt with a fixed step; with an adaptive one, whole units dt_unit summed.
  double time() const { return control_ ? double(ticks_) * unit_dt_ : double(steps_) * dt_; }
  double dt() const { return dt_; }  // s per step (the current LB step)
  // Whether the run has reached physical time t [s] (run.time): at the step closest to it with a
  // fixed step, at the first step ending at or after it with an adaptive one.
  bool reached_time(double t) const;

  // The adaptive LB step (null with a fixed one): dt_LB = n dt_unit, n in [1, n_max].
  const StepControl* step_control() const { return control_.get(); }
  double unit_dt() const { return unit_dt_; }
  // The one operation that changes the LB step to n units (h and nu fixed): the converter, the
  // fluid's populations (lb/time_rescale.hpp), its collision, body force and boundaries, and the DE
  // sub-steps per LB step, all together. The fluid must be in its natural layout (!swapped()).
  void set_lb_step(long long n);

  lb::Fluid* fluid() { return fluid_.get(); }
  const lb::Fluid* fluid() const { return fluid_.get(); }
  dem::Engine* engine() { return engine_.get(); }
  const dem::Engine* engine() const { return engine_.get(); }
  coupling::Coupler* coupler() { return coupler_.get(); }
  const coupling::Coupler* coupler() const { return coupler_.get(); }
  // The circular container (scene [container]; null without one), owned by the fluid.
  const coupling::ContainerBoundary* container() const { return container_; }
  // Per node (row-major), >= 0 where the node is solid (a disk's index, or 0 outside the
  // container), -1 where it is fluid; null when every node is fluid (no disks, no container).
  const std::int32_t* solid_mask() const;
  const units::UnitConverter* units() const { return uc_.get(); }  // the current LB step's
  // The scene's own LB step's converter (the same as units() with a fixed step).
  const units::UnitConverter* scene_units() const { return uc_built_ ? uc_built_.get() : uc_.get(); }
  std::size_t lattice_cells() const { return fluid_ ? fluid_->lattice().cells() : 0; }
  // Derived parameters of the DEM part (critical step, sub-steps, ...), for summary.json.
  const nlohmann::json& dem_info() const { return dem_info_; }
  const scene::Scene& scene() const { return scene_; }

  // Disks taken out by the scene's sinks (removal regions), in order of removal.
  struct Removal {
    long long step;
    double time, mass, x, y;  // s, kg, m, m
    std::size_t disk;
  };
  const std::vector<Removal>& removals() const { return removals_; }
  double removed_mass() const { return removed_mass_; }
  // Free disks left (0 without discrete elements): run.stop_when_empty ends the run at 0.
  std::size_t free_disks() const;
  // run.stop_when_empty holds now: the scene asks for it and no free disk is left.
  bool emptied() const { return scene_.run.stop_when_empty && engine_ && free_disks() == 0; }

  // Exact state for checkpoint/restart (model_state_io.cpp): the step count, the removals, and the
  // fluid, engine and coupler states. load_state needs a model built from the same scene; it throws
  // std::runtime_error on a mismatch or a short stream.
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);

 private:
  void build_engine(int threads);
  void check_initial_steps() const;
  std::uint8_t parts() const;  // bit 0 fluid, 1 engine, 2 coupler
  void apply_sinks();
  void build_step_control();
  void adapt_step();
  // The parameters of LB step n (converter, collision, body force, boundaries, DE sub-steps), the
  // populations untouched.
  void set_step_parameters(long long n);
  const std::int32_t* fluid_skip() const;
  scene::Scene scene_;
  std::unique_ptr<units::UnitConverter> uc_;
  std::unique_ptr<units::UnitConverter> uc_built_;  // the scene's own step (adaptive runs)
  std::unique_ptr<StepControl> control_;
  double unit_dt_ = 0;
  long long ticks_ = 0;      // adaptive runs: units dt_unit simulated
  long long pending_n_ = 0;  // a change decided while the fluid was in the swapped layout (0: none)
  std::unique_ptr<lb::Fluid> fluid_;
  std::unique_ptr<dem::Engine> engine_;
  std::unique_ptr<coupling::Coupler> coupler_;
  coupling::ContainerBoundary* container_ = nullptr;
  std::vector<std::int32_t> solid_;  // disks and container together (both present), after each map
  void update_solid_mask();
  double dt_ = 0, dt_dem_ = 0;
  long long steps_ = 0;
  std::vector<Removal> removals_;
  double removed_mass_ = 0;
  nlohmann::json dem_info_ = nlohmann::json::object();
};

}  // namespace lbde::sim
