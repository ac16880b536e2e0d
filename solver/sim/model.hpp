#pragma once
// A runnable model built from a scene: only what the scene declares. A fluid-only scene has a
// lattice and no particles; a DEM-only scene has particles and no lattice; a coupled scene has
// both and the coupler between them (paper section 2.3).
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "coupling/coupler.hpp"
#include "dem/engine.hpp"
#include "lb/fluid.hpp"
#include "scene/scene.hpp"
#include "units/unit_converter.hpp"

namespace lbde::sim {

class Model {
 public:
  // `threads`: the DE engine's threads (sim/threads.hpp decides them; 0: the OpenMP default). The
  // lattice's regions follow the OpenMP thread count of the calling thread (sim::apply_threads).
  explicit Model(const scene::Scene& sc, int threads = 0);
  ~Model();

  // One step: an LB step (with its DE sub-steps when coupled), or one DE step (DEM-only).
  void step();
  long long steps() const { return steps_; }
  double time() const { return double(steps_) * dt_; }
  double dt() const { return dt_; }  // s per step

  lb::Fluid* fluid() { return fluid_.get(); }
  const lb::Fluid* fluid() const { return fluid_.get(); }
  dem::Engine* engine() { return engine_.get(); }
  const dem::Engine* engine() const { return engine_.get(); }
  coupling::Coupler* coupler() { return coupler_.get(); }
  const coupling::Coupler* coupler() const { return coupler_.get(); }
  const units::UnitConverter* units() const { return uc_.get(); }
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
  scene::Scene scene_;
  std::unique_ptr<units::UnitConverter> uc_;
  std::unique_ptr<lb::Fluid> fluid_;
  std::unique_ptr<dem::Engine> engine_;
  std::unique_ptr<coupling::Coupler> coupler_;
  double dt_ = 0, dt_dem_ = 0;
  long long steps_ = 0;
  std::vector<Removal> removals_;
  double removed_mass_ = 0;
  nlohmann::json dem_info_ = nlohmann::json::object();
};

}  // namespace lbde::sim
