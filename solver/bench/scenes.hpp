#pragma once
// The scenes the benchmark times, built directly through the public APIs (lb::Fluid, dem::Engine,
// coupling::Coupler), and a step split that times each part of a step from outside.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "coupling/coupler.hpp"
#include "dem/engine.hpp"
#include "lb/collide_stream.hpp"
#include "lb/fluid.hpp"
#include "lb/populations.hpp"
#include "sim/model.hpp"
#include "units/unit_converter.hpp"

namespace lbde::bench {

struct Scene {
  std::string name;
  // A scene from a scene file is assembled as `lbde run` assembles it (sim::Model); the built-in
  // scenes below from their parts. Either way the parts are reached through these pointers.
  std::unique_ptr<sim::Model> model;
  const units::UnitConverter* uc = nullptr;  // coupled scenes only
  lb::Fluid* fluid = nullptr;
  dem::Engine* engine = nullptr;             // coupled scenes only
  coupling::Coupler* coupler = nullptr;      // coupled scenes only

  // One step: sim::Model::step() for a scene file (sinks included), else Coupler::step() when
  // coupled, Fluid::step() otherwise.
  void step();
  // Keeps a part of a built-in scene alive with the scene; returns it.
  template <class T>
  T* own(std::unique_ptr<T> p) {
    T* raw = p.get();
    owned_.push_back(std::shared_ptr<void>(p.release(), [](void* q) { delete static_cast<T*>(q); }));
    return raw;
  }
  std::size_t nodes() const { return fluid->lattice().cells(); }
  std::size_t free_disks() const;
  long substeps() const { return coupler ? coupler->options().substeps : 0; }

  ~Scene() {
    while (!owned_.empty()) owned_.pop_back();  // the coupler before the engine and the fluid it refers to
  }

 private:
  std::vector<std::shared_ptr<void>> owned_;  // built-in scenes: destroyed in reverse order of creation
};

// A scene file (with --set style overrides) assembled by sim::Model as `lbde run` does; the DE
// engine gets `threads` (sim::decide_threads decides them in lbde run).
std::unique_ptr<Scene> make_from_scene(const std::string& name, const std::string& file,
                                       const std::vector<std::string>& overrides, int threads);

// Doubly periodic lattice, fluid at rest with a small uniform velocity ("bgk" or "trt").
// `storage`: in place (AA) or two lattices (lb::Storage); `mode`: the stores of a two-lattice sweep.
std::unique_ptr<Scene> make_periodic(int nx, int ny, const std::string& collision,
                                     lb::StoreMode mode = lb::StoreMode::automatic,
                                     lb::KernelIsa isa = lb::KernelIsa::automatic,
                                     lb::Storage storage = lb::Storage::automatic);
// Channel: halfway bounce-back walls at the bottom and top, a Zou-He parabolic velocity inlet on
// the left and a Zou-He pressure outlet on the right. BGK, lattice units.
std::unique_ptr<Scene> make_channel(int nx, int ny, lb::StoreMode mode = lb::StoreMode::automatic,
                                    lb::Storage storage = lb::Storage::automatic);
// Schaefer & Turek (1996) 2D-1 geometry: channel 2.2 m x 0.41 m, a disk of diameter D = 0.1 m at
// (0.2, 0.2) held fixed through the coupling, parabolic inlet with U_max = 0.3 m/s, nu = 1e-3 m^2/s
// (Re = 20); `diameter_nodes` nodes across the disk.
std::unique_ptr<Scene> make_drag(int diameter_nodes, lb::StoreMode mode = lb::StoreMode::automatic);
// HET-like coupled scene (paper section 2.4, reduced): an nx x ny lattice between two walls, a
// pressure drop between Zou-He ends, and a bonded packing of free cohesive-frictional disks with
// a horizontal hole through its middle. `dem_threads`: the engine's OpenMP threads.
std::unique_ptr<Scene> make_het(int nx, int ny, int dem_threads);

// Dense bonded packing at rest for the DEM throughput (coordination about 4): the construction
// of solver/dem/bench/dem_bench.cpp, so that both benchmarks time the same packing.
std::unique_ptr<dem::Engine> make_bonded_packing(long n_disks, int threads);

// Times the phases of one real step of a scene (Coupler::map, fluid_step, hand_over_forces,
// dem_substeps: what Coupler::step() runs) from outside:
//   mapping         Coupler::map() (disks -> solid map, refill, boundary links)
//   fluid_step      Coupler::fluid_step() (Fluid::step()): the sweep with the disk links fused into it (in place), the
//                   domain boundaries: the lattice part of the step
//   links           the disk links (ParticleBoundary: bounce-back, momentum exchange) inside it:
//                   ParticleBoundary::apply_seconds(), in the fused sweep the first thread's time
//   boundaries      the domain boundaries (periodic, walls, Zou-He), timed on a shadow copy of the
//                   populations after the step (the real ones run inside Fluid::step)
//   collide_stream  fluid_step - links - boundaries
//   forces          Coupler::hand_over_forces(): the link forces to the engine (two-step average)
//   dem             Coupler::dem_substeps(): dem::Engine::run(substeps, dt_DE)
struct StepSplit {
  double mapping = 0, collide_stream = 0, boundaries = 0, links = 0, forces = 0, dem = 0, fluid_step = 0;
};

class SplitStepper {
 public:
  explicit SplitStepper(Scene& s);
  StepSplit step();

 private:
  Scene& s_;
  lb::Populations shadow_;
  bool shadow_odd_ = false;  // in place: the next shadow boundaries follow an odd sweep
};

// Bitwise comparison of two scenes' states: every node's populations and every disk's state.
bool same_state(const Scene& a, const Scene& b);

}  // namespace lbde::bench
