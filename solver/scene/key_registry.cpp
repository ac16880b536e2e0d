#include "scene/key_registry.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace lbde::scene {

const std::vector<KeySpec>& key_registry() {
  static const std::vector<KeySpec> keys = {
      // [domain]
      {"domain.lx", "float", "m", "required", "Length of the rectangular domain along x."},
      {"domain.ly", "float", "m", "required", "Height of the rectangular domain along y."},
      {"domain.h", "float", "m", "one of h, nx, ny (scenes with a fluid)",
       "Lattice step. Nodes are cell-centred: node (i, j) at ((i+1/2)h, (j+1/2)h)."},
      {"domain.nx", "integer", "-", "one of h, nx, ny", "Number of nodes along x (h = lx/nx)."},
      {"domain.ny", "integer", "-", "one of h, nx, ny", "Number of nodes along y (h = ly/ny)."},
      // [fluid]
      {"fluid.nu", "float", "m^2/s", "required", "Kinematic viscosity."},
      {"fluid.rho0", "float", "kg/m^3", "1000", "Reference density (lattice density 1)."},
      {"fluid.velocity", "float[2]", "m/s", "[0, 0]", "Initial uniform fluid velocity."},
      {"fluid.taylor_green", "float", "m/s", "0",
       "Amplitude U of a Taylor-Green vortex added to the initial state, one cell of the vortex array across the "
       "domain (a = 2 pi / lx, b = 2 pi / ly): u_x += U sin(a x) cos(b y), u_y += -U (a/b) cos(a x) sin(b y), "
       "p += rho0 U^2 / 4 (cos(2 a x) + (a/b)^2 cos(2 b y)) (Taylor & Green 1937); on a doubly periodic domain an "
       "exact Navier-Stokes solution decaying as exp(-nu (a^2 + b^2) t)."},
      {"fluid.velocity_wave", "float[2]", "m/s", "[0, 0]",
       "Amplitudes (A_x, A_y) of an initial sinusoidal velocity added to fluid.velocity, one wavelength "
       "across the domain: u_x += A_x sin(2 pi y / ly), u_y += A_y sin(2 pi x / lx) (a doubly periodic "
       "shear wave; with both, a superposition of two)."},
      {"fluid.pressure", "float", "Pa", "0", "Initial gauge pressure p = c_s^2 (rho - rho0) at the origin."},
      {"fluid.pressure_gradient", "float[2]", "Pa/m", "[0, 0]",
       "Initial pressure gradient: p(x, y) = pressure + gradient . (x, y), e.g. the linear drop of a "
       "pressure-driven channel."},
      // [collision]
      {"collision.model", "string", "-", "\"bgk\"",
       "Collision operator: \"bgk\" (paper eq. 2) or \"trt\" (two relaxation times)."},
      {"collision.lambda", "float", "-", "required",
       "Relaxation time lambda (> 1/2); sets dt = (lambda - 1/2) h^2 / (3 nu)."},
      {"collision.magic", "float", "-", "0.1875",
       "TRT magic parameter Lambda = (lambda+ - 1/2)(lambda- - 1/2); read only for \"trt\"."},
      // [force]
      {"force.acceleration", "float[2]", "m/s^2", "[0, 0]",
       "Uniform body force per unit mass on the fluid (Guo et al. 2002 forcing)."},
      // [boundary.<side>], side = left | right | bottom | top
      {"boundary.*.type", "string", "-", "required",
       "Boundary of the side (left, right, bottom, top): \"periodic\" (both opposite sides), \"wall\" "
       "(halfway bounce-back, at rest), \"moving_wall\" (bounce-back with wall velocity, paper eq. 6), "
       "\"pressure\" or \"velocity\" (Zou & He 1997)."},
      {"boundary.*.velocity", "float[2]", "m/s", "required for moving_wall and velocity",
       "moving_wall: wall velocity (tangential). velocity: imposed velocity (uniform), or the peak "
       "velocity of a parabolic profile."},
      {"boundary.*.profile", "string", "-", "\"uniform\"",
       "velocity sides: \"uniform\" or \"parabolic\" (u(s) = velocity * 4 s (L - s) / L^2, s along "
       "the side of length L)."},
      {"boundary.*.pressure", "float", "Pa", "required for pressure",
       "Imposed gauge pressure; lattice density 1 + p / (rho0 c_s^2)."},
      // [dem]
      {"dem.mass_convention", "string", "-", "\"disk\"",
       "\"disk\": m = density pi r^2 thickness, I = m r^2 / 2; \"sphere\": m = 4/3 pi r^3 density, I = 2/5 m r^2."},
      {"dem.thickness", "float", "m", "1", "Disk thickness of the \"disk\" mass convention; also the default coupling.thickness."},
      {"dem.density", "float", "kg/m^3", "2650", "Grain density of particles that give none."},
      {"dem.kn_over_d", "float", "N/m^2", "required", "Normal stiffness over d: kn = (kn/d) d, d = r_i + r_j (2r at a wall); paper 2.1."},
      {"dem.ks_over_kn", "float", "-", "0.4", "Shear stiffness ratio ks/kn (paper 2.4: 0.4)."},
      {"dem.friction_deg", "float", "deg", "20", "Contact friction angle Phi (paper 2.4: 20)."},
      {"dem.cn_over_d", "float", "N/m", "0", "Normal (tensile) cohesion Cn/d, <= 0 (paper: -0.25, -1.01, -2.53)."},
      {"dem.cs_over_d", "float", "N/m", "0", "Shear cohesion Cs/d, >= 0 (paper: 0.25, 1.01, 2.53)."},
      {"dem.restitution", "float", "-", "1", "Restitution coefficient of the normal viscous dashpot (1: no dashpot)."},
      {"dem.local_damping", "float", "-", "0", "Cundall's non-viscous local damping coefficient (0: off)."},
      {"dem.gravity", "float[2]", "m/s^2", "[0, 0]", "Gravity on the grains."},
      {"dem.dt", "float", "s", "safety x critical step", "DE time step of a DEM-only scene (coupled scenes use coupling.substeps)."},
      {"dem.safety", "float", "-", "0.8", "A DE step above safety x critical step is refused (unless dem.force_dt)."},
      {"dem.force_dt", "bool", "-", "false", "Accept a DE step above the safe one (divergence detection still stops the run)."},
      {"dem.max_initial_overlap", "float", "-", "0.05",
       "Largest initial overlap accepted, as a fraction of the smaller radius (disk pairs with a free disk) or "
       "of the radius (walls); in [0, 0.5). Raise it for dense packings from other codes (e.g. LAMMPS, "
       "solver/scene/tools/lammps_to_particles.py), whose overlaps then start as prestressed contacts."},
      {"dem.bond_at_start", "bool", "-", "false", "Bond every pair in contact (or within dem.bond_tolerance) at the start; never later."},
      {"dem.bond_tolerance", "float", "m", "0", "Largest gap between two disks that dem.bond_at_start still bonds."},
      {"dem.bond_gap", "string", "-", "\"paper\"",
       "Bonds across a gap: \"paper\" (Fn = kn delta, starts in tension) or \"stress_free\" (starts unloaded)."},
      {"dem.bond_walls", "bool", "-", "false", "dem.bond_at_start also bonds disks to the walls they touch."},
      {"dem.particles_csv", "string", "-", "none",
       "CSV of particles (path relative to the scene): header with x,y,radius and optionally density,vx,vy,omega,motion."},
      // [[particles]]
      {"particles.#.x", "float", "m", "required", "Centre x of a disk."},
      {"particles.#.y", "float", "m", "required", "Centre y of a disk."},
      {"particles.#.radius", "float", "m", "required", "Radius of a disk."},
      {"particles.#.density", "float", "kg/m^3", "dem.density", "Density of a disk."},
      {"particles.#.velocity", "float[2]", "m/s", "[0, 0]",
       "Initial (or imposed) velocity. DEM-only scenes refuse a free disk with |v| dt > 0.5 r (the engine's "
       "divergence limit of one step)."},
      {"particles.#.omega", "float", "rad/s", "0",
       "Initial (or imposed) angular velocity. DEM-only scenes refuse a free disk with |omega| r dt > 0.5 r."},
      {"particles.#.motion", "string", "-", "\"free\"",
       "\"free\" (Newton), \"fixed\" (never moves) or \"imposed\" (moves at velocity/omega whatever the forces)."},
      // [[walls]]
      {"walls.#.point", "float[2]", "m", "required", "A point of a straight DEM wall (an infinite line)."},
      {"walls.#.normal", "float[2]", "-", "required", "Normal pointing to the side where the disks are."},
      {"walls.#.velocity", "float[2]", "m/s", "[0, 0]", "Imposed wall velocity."},
      // [[sinks]]
      {"sinks.#.min", "float[2]", "m", "required",
       "Lower-left corner of a removal region: a free disk whose centre enters it is removed and counted as "
       "removed mass (e.g. eroded grains reaching the outlet)."},
      {"sinks.#.max", "float[2]", "m", "required", "Upper-right corner of the removal region."},
      // [coupling]
      {"coupling.radius_factor", "float", "-", "1",
       "The fluid sees each disk with radius x factor (<= 1) so that fluid can pass between touching disks."},
      {"coupling.substeps", "integer", "-", "0",
       "DE steps per LB step, dt_LB = n dt_DE (paper 2.3); 0: the fewest with dt_DE <= dem.safety x critical step."},
      {"coupling.average_two_steps", "bool", "-", "true", "Average the hydrodynamic forces over two LB steps (paper 2.2)."},
      {"coupling.bounce_back", "string", "-", "\"simple\"",
       "Disk boundaries: \"simple\" (Ladd's bounce-back, wall at the link middle, paper eq. 6) or \"bouzidi\" "
       "(interpolated bounce-back, Bouzidi, Firdaouss & Lallemand 2001, wall at the exact circle crossing)."},
      {"coupling.wall_density", "string", "-", "\"local\"",
       "Density in alpha = 3 w_k rho C^2 of the disks' moving-wall term -2 alpha V_b . e_k (paper eq. 6): "
       "\"local\" (the paper's: the fluid node's density) or \"rho0\" (the reference density, the common "
       "incompressible form of Ladd 1994). With rho0 and simple bounce-back the terms of a mirror-symmetric link "
       "set cancel and a closed box keeps its fluid mass (a disk rotating in a periodic box: 3e-13; local: "
       "+2.6e-4 over 5040 steps, growing at a steady rate); Bouzidi's interpolation exchanges mass with "
       "either (verification/disk_torque)."},
      {"coupling.thickness", "float", "m", "dem.thickness",
       "Depth that turns the 2D force per unit depth into the DEM force (one converter, sim/model.cpp)."},
      // [container]
      {"container.x", "float", "m", "required with [container]",
       "Centre x of a circular container: the fluid inside the circle, the lattice outside it solid (a fluid "
       "node lies strictly inside the circle). The circle lies inside the box, a node spacing h from each side."},
      {"container.y", "float", "m", "required with [container]", "Centre y of the circular container."},
      {"container.radius", "float", "m", "required with [container]", "Radius of the circular container (> 0)."},
      {"container.omega", "float", "rad/s", "0",
       "Angular velocity of the container wall about its centre, imposed from t = 0 (0: at rest); the wall "
       "velocity omega x r enters the moving-wall term of the bounce-back (paper eq. 6). Wall speed |omega| r "
       "at most 0.1 C."},
      {"container.bounce_back", "string", "-", "\"simple\"",
       "Container wall: \"simple\" (Ladd's bounce-back, wall at the link middle, paper eq. 6) or \"bouzidi\" "
       "(interpolated bounce-back, Bouzidi, Firdaouss & Lallemand 2001, wall at the exact circle crossing). "
       "Force and torque on the wall (momentum exchange, Ladd 1994) go to container.csv every "
       "output.forces_every steps. Disks start at least 2 h inside the wall (its links ignore the disks)."},
      // [run]
      {"run.steps", "integer", "-", "one of steps, time, steady_tol", "Number of LB steps."},
      {"run.time", "float", "s", "one of steps, time, steady_tol",
       "Physical time to simulate (rounded to whole steps; with an adaptive step, run.max_mach, up to the first "
       "step that reaches it; summary.json gives the exact time)."},
      {"run.steady_tol", "float", "-", "one of steps, time, steady_tol",
       "Stop when max|m(t) - m(t - check_every)| / max|m(t)| < steady_tol, where m(t) = (u(t) + 2 u(t-1) + "
       "u(t-2)) / 4 is the mean of the two-step means of the velocity field at t and t-1. A steady field "
       "passes unchanged; the lattice's undamped, nearly period-2 ('staggered') mode, which an impulsive "
       "start or a Zou-He side excites and which would otherwise hold u(t) - u(t - check_every) far above "
       "steady_tol, is cancelled (to (e/2)^2 of its amplitude for a frequency pi + e). summary.json "
       "(steady_check) gives the amplitude of that mode at the stop, period2_amplitude = "
       "max|u(t) - u(t-1)| / 2 / max|m(t)|; the output fields keep it (output.mean_last averages it out). "
       "This is the rule of run.steady_quantity = \"fields\" (the default); the other quantities judge "
       "steady_tol against the estimated iteration error of the quantity instead."},
      {"run.check_every", "integer", "-", "100", "Steps between two steady-state checks."},
      {"run.steady_quantity", "string", "-", "\"fields\"",
       "What run.steady_tol judges. \"fields\": the filtered field residual above. \"torque\" (the disks' "
       "hydrodynamic torques) or \"column_flux\" (F_i = sum_j rho u_x of each node column): the estimated "
       "iteration error of the final value, remaining + period2, relative to max|torque| or to the mean flux. "
       "The changes d_k of the 1-2-1 filtered quantity between checks are taken as a geometric transient plus a "
       "constant drift; their second differences give its rate r (the larger of the last two ratios) and "
       "remaining = |dd_k| r^2 / (1 - r)^2 (10 |dd_k| while r >= 1, 10 |d_k| before the 4th check); period2 = max|q(t) - 2 q(t-1) + q(t-2)| / 4 "
       "is the period-2 mode the final state keeps (Ferziger & Peric 2002, sec. 5.7). Stops from the 5th check "
       "on; summary.json steady_check.iteration_error gives the figures and the drift per check (a quantity "
       "that never settles), iteration_error_fields the same for the velocity field (for \"fields\" too, "
       "reported, not judged). Not kept by a checkpoint: a resumed run starts the quantity's history afresh."},
      {"run.max_steps", "integer", "-", "10000000",
       "Step limit of a steady run; reaching it ends the run with converged = false."},
      {"run.divergence_every", "integer", "-", "200", "Steps between two scans for non-finite or runaway states."},
      {"run.stop_when_empty", "bool", "-", "false",
       "End the run at the first step after which no free disk is left (each left through a [[sinks]] "
       "region, or none was free): nothing can change in the particles any more. The outputs end with that "
       "step's state; summary.json says emptied = true and the time. Scenes with a [dem] table only."},
      {"run.max_mach", "float", "-", "unset",
       "Bound on the Mach number u/C (paper: M = v_max / C, the largest fluid speed over the lattice speed "
       "C = h / dt; the paper asks for <= 0.1). Set: the LB step adapts to the flow, dt_LB = n dt_unit with "
       "an integer n, dt_unit = dt_DE with discrete elements (the DE step is fixed) or the scene's step / "
       "run.dt_divisions without; n starts at the scene's own (from collision.lambda) and is never above it, "
       "is lowered when u/C passes 0.95 x the bound (to about 0.85 x the bound) and raised again when the flow "
       "slows (to about 0.8 x the bound, not within 10 looks of a lowering); 0: no bound (as unset). At each change the state is "
       "carried into the new units exactly (h and nu fixed; lambda+ - 1/2 scales with the step; with TRT the "
       "magic parameter stays, so the walls do not move). Unset: the fixed step, bitwise as without the key. "
       "One warning when the bound cannot be held at n = 1; timeseries.csv gains dt_lb, lb_substeps and "
       "lambda, summary.json adaptive_step. Scenes with a [fluid] table only."},
      {"run.mach_every", "integer", "-", "10", "LB steps between two looks at u/C (adaptive step only)."},
      {"run.dt_divisions", "integer", "-", "10",
       "Adaptive step without discrete elements: the scene's step is dt_divisions units, the LB step n units "
       "with n in [1, dt_divisions]."},
      {"run.step_changes.#.time", "float", "s", "required",
       "An imposed schedule of LB steps instead of run.max_mach (e.g. verification): from the first step at or "
       "after this time on, the LB step is n units (as run.max_mach); changes in increasing time."},
      {"run.step_changes.#.n", "integer", "-", "required",
       "The LB step from then on, in units of dt_unit (see run.max_mach); at most the scene's own."},
      {"run.threads", "integer", "-", "0",
       "Threads of every parallel part of the run (lattice sweep, disk links, DE engine). Order: "
       "`--threads N`, else this key, else OMP_NUM_THREADS, else the CPUs the process may use (0 here: "
       "not set). summary.json states the count and its source; while other processes hold CPUs the run "
       "uses fewer (summary.json threads_governor). Results do not depend on it."},
      // [output]
      {"output.vtk", "bool", "-", "true",
       "Write VTK snapshots: fields_<step>.vti (the step as 9 digits, e.g. fields_000000050.vti) at step 0, "
       "every output.vtk_every steps and the final step, listed in fields.pvd."},
      {"output.vtk_every", "integer", "-", "0", "Steps between VTK snapshots (0: final state only)."},
      {"output.fields_csv", "bool", "-", "true",
       "Write the final fields as fields_final.csv (x,y,ux,uy,rho,p,solid)."},
      {"output.fields_csv_every", "integer", "-", "0",
       "Steps between field snapshots as CSV (0: off): fields_<step>.csv at step 0 and every so many steps, "
       "the step as 9 digits (e.g. fields_000000050.csv), with the columns of fields_final.csv. The final "
       "state is fields_final.csv only (output.fields_csv), never a numbered CSV."},
      {"output.mean_last", "integer", "-", "0",
       "If > 0, the run goes on this many steps after its stopping point and writes fields_mean.csv, "
       "the fields averaged over them (an even count cancels the undamped period-2 'staggered' lattice "
       "mode that an impulsive start excites)."},
      {"output.particles_every", "integer", "-", "0",
       "Steps between particle snapshots (particles.pvd of .vtp; 0: final only)."},
      {"output.particle_series_every", "integer", "-", "0",
       "Steps between rows of particles_series.csv (step,time,id,x,y,vx,vy,omega,motion of every disk; 0: off)."},
      {"output.contacts_every", "integer", "-", "0",
       "Steps between dumps of every interaction to contacts.csv (disks, wall, normal, contact point, "
       "overlap, Fn, Fs, bond state; 0: off)."},
      {"output.forces_every", "integer", "-", "0",
       "Steps between rows of hydro_forces.csv (per-disk hydrodynamic force and torque) and of container.csv "
       "(force and torque per unit depth on the [container] wall); 0: monitor_every."},
      {"output.monitor_every", "integer", "-", "100",
       "Steps between rows of timeseries.csv (0: first and last row only)."},
      {"output.checkpoint_every", "integer", "-", "0",
       "Steps between checkpoints (checkpoint.bin in the output folder, the last one only; 0: off). "
       "`lbde run ... --resume` continues from it, bitwise as if never stopped. SIGINT/SIGTERM also "
       "write one. A resume may change this key, checkpoint_minutes and run.threads, no other."},
      {"output.checkpoint_minutes", "float", "min", "0",
       "Wall-clock minutes between checkpoints (0: off); may be combined with checkpoint_every."},
      {"output.pressure_columns", "float[]", "m", "[] (off)",
       "Stations x (each in [0, lx]) whose lattice column (the nodes of the cell holding x) is written to "
       "pressure_columns.csv: step, time, station (index in this list), x, y, p (gauge pressure, Pa), fluid "
       "(1: fluid node, 0: covered by a disk, p then 0), one row per node of each column; for measured "
       "pressure drops between cross-sections (scenes with a fluid)."},
      {"output.pressure_columns_every", "integer", "-", "0",
       "Steps between the rows of pressure_columns.csv (0: output.monitor_every); also the first and last state."},
  };
  return keys;
}

namespace {
bool segment_matches(std::string_view pat, std::string_view seg) {
  if (pat == "*") return !seg.empty();
  if (pat == "#") {
    if (seg.empty()) return false;
    for (char c : seg)
      if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    return true;
  }
  return pat == seg;
}

bool path_matches(std::string_view pattern, std::string_view path) {
  while (true) {
    const auto pp = pattern.find('.'), sp = path.find('.');
    if (!segment_matches(pattern.substr(0, pp), path.substr(0, sp))) return false;
    if (pp == std::string_view::npos || sp == std::string_view::npos)
      return pp == std::string_view::npos && sp == std::string_view::npos;
    pattern.remove_prefix(pp + 1);
    path.remove_prefix(sp + 1);
  }
}
}  // namespace

bool is_known_table(std::string_view path) {
  for (const auto& k : key_registry()) {
    std::string_view pat = k.path;
    // Compare `path` with the first as many segments of the pattern.
    const auto nseg = std::count(path.begin(), path.end(), '.') + 1;
    std::size_t cut = 0;
    for (long s = 0; s < nseg && cut != std::string_view::npos; ++s) cut = pat.find('.', cut ? cut + 1 : 0);
    if (cut != std::string_view::npos && path_matches(pat.substr(0, cut), path)) return true;
  }
  return false;
}

const KeySpec* find_key(std::string_view path) {
  for (const auto& k : key_registry())
    if (path_matches(k.path, path)) return &k;
  return nullptr;
}

std::string keys_markdown() {
  std::ostringstream o;
  o << "# Scene file reference\n\n"
    << "Generated by `lbde keys` from `solver/scene/key_registry.cpp`; a unit test keeps this page\n"
    << "equal to the registry. Scenes are TOML files in physical SI units. Any key can be overridden\n"
    << "from the command line with `--set key=value` (value as a TOML literal; bare words are taken\n"
    << "as strings), e.g. `--set collision.lambda=0.8 --set boundary.left.type=wall`, and removed\n"
    << "with `--unset key` (e.g. `--unset run.steady_tol --set run.steps=100`).\n\n"
    << "A scene has a fluid (a `[fluid]` table: lattice Boltzmann), discrete elements (a `[dem]`\n"
    << "table), or both (coupled). It models only what it declares: a DEM-only scene allocates no\n"
    << "lattice, a fluid-only scene no particles. `<side>` is one of `left`, `right`, `bottom`, `top`;\n"
    << "with a fluid, every side must be given. `#` is the index in an array of tables\n"
    << "(`[[particles]]`, `[[walls]]`), e.g. `--set particles.0.radius=1e-3`.\n"
    << "An unknown key, a key the chosen configuration does not use, a wrong type or a value out of\n"
    << "range stops `lbde` with one line naming the file, the key and the reason (exit status 2).\n\n"
    << "| key | type | unit | default | meaning |\n|---|---|---|---|---|\n";
  for (const auto& k : key_registry()) {
    std::string p = k.path;
    for (std::size_t i = 0; (i = p.find('*', i)) != std::string::npos;) p.replace(i, 1, "<side>");
    o << "| `" << p << "` | " << k.type << " | " << k.unit << " | " << k.fallback << " | " << k.meaning
      << " |\n";
  }
  return o.str();
}

}  // namespace lbde::scene
