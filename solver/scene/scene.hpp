#pragma once
// A scene in physical SI units, as read from a TOML file (see SCENE_KEYS.md for every key).
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/choices.hpp"

namespace lbde::scene {

using Vec2 = std::array<double, 2>;

struct SideSpec {
  SideType type = SideType::wall;  // required in a scene file
  Vec2 velocity{0, 0};    // m/s
  Profile profile = Profile::uniform;
  double pressure = 0.0;  // Pa (gauge)
};

struct DomainSpec {
  double lx = 0, ly = 0, h = 0;  // m
  int nx = 0, ny = 0;
  std::string resolution_key;  // the one of domain.h, domain.nx, domain.ny the scene gave
};

struct FluidSpec {
  double nu = 0, rho0 = 1000;  // m^2/s, kg/m^3
  Vec2 velocity{0, 0};         // m/s
  Vec2 velocity_wave{0, 0};    // m/s: u_x += A_x sin(2 pi y/ly), u_y += A_y sin(2 pi x/lx)
  double taylor_green = 0;     // m/s: amplitude U of a Taylor-Green vortex added (0: none)
  double pressure = 0;         // Pa
  Vec2 pressure_gradient{0, 0};  // Pa/m
};

struct CollisionSpec {
  CollisionModel model = CollisionModel::bgk;
  double lambda = 0;
  double magic = 3.0 / 16.0;
};

struct RunSpec {
  enum class Mode { Steps, Time, Steady } mode = Mode::Steps;
  long long steps = 0;
  double time = 0;
  double steady_tol = 0;
  long long check_every = 100;
  std::string steady_quantity = "fields";  // what run.steady_tol judges: fields | torque | column_flux
  long long max_steps = 10000000;
  int threads = 0;
  long long divergence_every = 200;
  bool stop_when_empty = false;  // end the run once no free disk is left (scenes with discrete elements)
  // Adaptive LB step (sim/step_control.hpp): dt_LB = n dt_unit with an integer n <= the scene's own;
  // dt_unit = dt_DE in coupled scenes, the scene's step / dt_divisions in fluid-only ones.
  double max_mach = 0;           // bound on u/C (paper: M = v_max / C); 0: unset, the fixed step
  long long mach_every = 10;     // LB steps between two looks at u/C
  long long dt_divisions = 10;   // fluid-only scenes: the scene's step is n_max = dt_divisions units
  struct StepChange {
    double time;  // s: from the first step at or after it
    long long n;  // the LB step in units of dt_unit
  };
  std::vector<StepChange> step_changes;  // an imposed schedule instead of max_mach (verification)
  bool adaptive() const { return max_mach > 0 || !step_changes.empty(); }
};

struct OutputSpec {
  bool vtk = true;
  long long vtk_every = 0;
  bool fields_csv = true;
  long long fields_csv_every = 0;
  long long mean_last = 0;
  long long monitor_every = 100;
  long long particles_every = 0;  // steps between particle snapshots (0: final only)
  long long forces_every = 0;     // steps between rows of hydro_forces.csv (0: monitor_every)
  long long particle_series_every = 0;  // steps between rows of particles_series.csv (0: off)
  long long contacts_every = 0;         // steps between dumps to contacts.csv (0: off)
  long long checkpoint_every = 0;       // steps between checkpoints (0: off)
  double checkpoint_minutes = 0;        // wall-clock minutes between checkpoints (0: off)
  std::vector<double> pressure_columns;  // m: stations x of pressure_columns.csv (empty: off)
  long long pressure_columns_every = 0;  // steps between its rows (0: monitor_every)
};

struct ParticleSpec {
  double x = 0, y = 0, radius = 0;  // m
  double density = 0;               // kg/m^3 (0: dem.density)
  bool density_given = false;       // the disk's own density (a [[particles]] key or a CSV column)
  Vec2 velocity{0, 0};              // m/s
  double omega = 0;                 // rad/s
  Motion motion = Motion::free;
  std::string origin;               // where it was given, for messages ("particles.3", "file.csv:12")
};

struct WallSpec {
  Vec2 point{0, 0}, normal{0, 1}, velocity{0, 0};  // m, -, m/s
};

struct SinkSpec {
  Vec2 min{0, 0}, max{0, 0};  // m
};

struct DemSpec {
  bool present = false;
  MassConvention mass_convention = MassConvention::disk;
  double thickness = 1.0;  // m
  double density = 2650;   // kg/m^3
  double kn_over_d = 0, ks_over_kn = 0.4, friction_deg = 20, cn_over_d = 0, cs_over_d = 0;
  double restitution = 1.0, local_damping = 0.0;
  Vec2 gravity{0, 0};      // m/s^2
  double dt = 0;           // s; 0: safety x critical step (DEM-only scenes)
  double safety = 0.8;
  bool force_dt = false;
  double max_initial_overlap = 0.05;  // of the smaller radius (disk pairs) or the radius (walls)
  bool bond_at_start = false;
  double bond_tolerance = 0;  // m
  BondGap bond_gap = BondGap::paper;
  bool bond_walls = false;
  std::string particles_csv;
  std::vector<ParticleSpec> particles;
  std::vector<WallSpec> walls;
  std::vector<SinkSpec> sinks;
};

struct CouplingSpec {
  double radius_factor = 1.0;
  long long substeps = 0;  // 0: the fewest that keep dt_DE below safety x critical
  bool average_two_steps = true;
  double thickness = 0;    // m; 0: dem.thickness
  BounceBack bounce_back = BounceBack::simple;
  bool wall_density_rho0 = false;  // coupling.wall_density = "rho0": alpha of the moving-wall term with rho0
};

// [container]: the fluid inside a circle, the lattice outside it solid; the circle a wall at rest
// or rotating about its centre (coupling/container_boundary.hpp).
struct ContainerSpec {
  bool present = false;
  Vec2 centre{0, 0};  // m
  double radius = 0;  // m
  double omega = 0;   // rad/s (0: at rest)
  BounceBack bounce_back = BounceBack::simple;
};

struct Scene {
  std::string file;
  bool has_fluid = false;
  DomainSpec domain;
  FluidSpec fluid;
  CollisionSpec collision;
  Vec2 acceleration{0, 0};            // m/s^2
  std::array<SideSpec, 4> sides;      // left, right, bottom, top (lb::Side order)
  DemSpec dem;
  CouplingSpec coupling;
  ContainerSpec container;
  RunSpec run;
  OutputSpec output;
  nlohmann::json resolved;            // every key with its effective value
};

// Reads and validates a scene. Before validation, the keys in `unsets` are removed, then the
// `key=value` strings of `overrides` applied. Throws SceneError (one line: file, key, reason).
Scene load_scene(const std::string& file, const std::vector<std::string>& overrides = {},
                 const std::vector<std::string>& unsets = {});
// The same for scene text in memory (relative paths in it resolve against `file`'s folder).
Scene load_scene_text(const std::string& text, const std::string& file, const std::vector<std::string>& overrides = {},
                      const std::vector<std::string>& unsets = {});

}  // namespace lbde::scene
