// lbde_coupling_probe: runs a coupled scene through the solver's own code path (scene::load_scene,
// sim::Model, coupling::Coupler) and measures what `lbde run` cannot print with enough precision:
//   - the fluid momentum lost in an LB step against the impulse of that step's link forces (before
//     the two-step average) and the momentum of the covered / refilled nodes, with compensated sums;
//   - the fluid mass against the covered / refilled node masses and the links' mass exchange;
//   - the total (fluid + free disks) momentum drift and its sources over the run;
//   - the coupler's timers (mapping, collide-stream, forces, DEM) and a hash of the final state.
//
//   lbde_coupling_probe SCENE --steps N [--check-every K] [--set key=value]... [--threads T] [--fluid-only]
//
// --fluid-only: the scene without its discrete elements; prints the per-step fluid momentum change
// (the round-off floor of the fluid step itself, the reference of the per-step balance).
//
// Prints one JSON object on stdout. Lattice units unless a key ends in _si.
#include <omp.h>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/fnv1a.hpp"
#include "scene/scene.hpp"
#include "scene/scene_error.hpp"
#include "sim/model.hpp"

using namespace lbde;

namespace {

// Neumaier compensated sum in extended precision: totals of ~1e5 populations keep ~1e-19 relative.
struct ExactSum {
  long double s = 0, c = 0;
  void add(long double v) {
    const long double t = s + v;
    c += std::fabs(s) >= std::fabs(v) ? (s - t) + v : (v - t) + s;
    s = t;
  }
  long double value() const { return s + c; }
};

struct FluidTotals {
  long double mass = 0, jx = 0, jy = 0;  // over the fluid (non-solid) nodes, lattice units
};

FluidTotals fluid_totals(const lb::Fluid& f, const coupling::SolidMap& map) {
  ExactSum m, x, y;
  double p[lb::D2Q9::Q];
  for (int j = 0; j < f.lattice().ny(); ++j)
    for (int i = 0; i < f.lattice().nx(); ++i) {
      if (map.solid(i, j)) continue;
      f.populations(i, j, p);
      for (int k = 0; k < lb::D2Q9::Q; ++k) {
        m.add(p[k]);
        x.add(p[k] * lb::D2Q9::ex[k]);  // rho u = sum f_k e_k (paper eq. 4, no body force here)
        y.add(p[k] * lb::D2Q9::ey[k]);
      }
    }
  return {m.value(), x.value(), y.value()};
}

// Momentum of the free disks, sum m v [kg m/s].
void disk_momentum(const dem::Engine& e, long double& px, long double& py) {
  ExactSum x, y;
  for (std::size_t d = 0; d < e.size(); ++d) {
    if (e.motion(d) != dem::Motion::free) continue;
    x.add((long double)e.mass()[d] * e.vx()[d]);
    y.add((long double)e.mass()[d] * e.vy()[d]);
  }
  px = x.value();
  py = y.value();
}

// FNV-1a (io/fnv1a.hpp) over the bytes of the final populations and disk states: equal hashes =
// bitwise equal runs.
struct Fnv : io::Fnv1a64 {
  using io::Fnv1a64::add;
  void add(double v) { add(&v, sizeof v); }
};

int usage() {
  std::fprintf(stderr, "usage: lbde_coupling_probe SCENE --steps N [--check-every K] [--set key=value]... [--threads T] [--fluid-only]\n");
  return 2;
}

}  // namespace

// --fluid-only: |fluid momentum after - before| per step, with no disk (exact sums, lattice units).
int fluid_floor(sim::Model& model, long long steps) {
  const lb::Fluid& fluid = *model.fluid();
  const coupling::SolidMap none(fluid.lattice().nx(), fluid.lattice().ny());
  nlohmann::json step = nlohmann::json::array(), res = nlohmann::json::array();
  double worst = 0;
  FluidTotals before = fluid_totals(fluid, none);
  for (long long s = 0; s < steps; ++s) {
    model.step();
    const FluidTotals after = fluid_totals(fluid, none);
    const double r = double(std::fabs(after.jx - before.jx) + std::fabs(after.jy - before.jy));
    worst = std::max(worst, r);
    step.push_back(s), res.push_back(r);
    before = after;
  }
  nlohmann::json j;
  j["step_balance"] = {{"max_abs_momentum_residual", worst}};
  j["series"] = {{"step", step}, {"abs_momentum_residual", res}};
  std::cout << j.dump() << std::endl;
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string file = argv[1];
  long long steps = -1, check_every = 1;
  bool fluid_only = false;
  int threads = 0;
  std::vector<std::string> sets;
  for (int a = 2; a < argc; ++a) {
    const std::string k = argv[a];
    if (k == "--fluid-only") {
      fluid_only = true;
      continue;
    }
    if (a + 1 >= argc) return usage();
    if (k == "--steps") steps = std::stoll(argv[++a]);
    else if (k == "--check-every") check_every = std::stoll(argv[++a]);
    else if (k == "--set") sets.push_back(argv[++a]);
    else if (k == "--threads") threads = std::stoi(argv[++a]);
    else return usage();
  }
  if (steps < 0 || check_every < 1) return usage();
  if (threads > 0) omp_set_num_threads(threads);

  scene::Scene sc;
  std::unique_ptr<sim::Model> model;
  try {
    sc = scene::load_scene(file, sets);
    if (fluid_only) sc.dem.present = false;  // the same fluid, without the discrete elements
    model = std::make_unique<sim::Model>(sc);
  } catch (const scene::SceneError& e) {
    std::fprintf(stderr, "lbde_coupling_probe: error: %s\n", e.what());
    return 2;
  }
  if (fluid_only) return fluid_floor(*model, steps);
  const coupling::Coupler* cp = model->coupler();
  if (!cp) {
    std::fprintf(stderr, "lbde_coupling_probe: error: %s is not a coupled scene\n", file.c_str());
    return 2;
  }
  const lb::Fluid& fluid = *model->fluid();
  const dem::Engine& engine = *model->engine();
  const auto& uc = *model->units();
  const double C = uc.lattice_speed(), thick = cp->options().thickness, dt = uc.dt();
  // Lattice momentum -> kg m/s of the 3D slab: mass per depth x C x thickness.
  const auto mom_si = [&](long double j) { return double(uc.mass_per_depth_to_si(double(j)) * C * thick); };

  const FluidTotals start = fluid_totals(fluid, cp->solid_map());
  long double dpx0, dpy0;
  disk_momentum(engine, dpx0, dpy0);
  const coupling::MassLedger ledger0 = cp->mass_ledger();

  // Per checked step: residuals of the exact balances, relative to the step's force (momentum) or
  // to the fluid mass (mass).
  double max_rel_p = 0, max_abs_p = 0, max_rel_m = 0;
  // Smallest distance (nodes) from any disk to the first / last node row or column of the lattice.
  const auto clearance = [&]() {
    const auto& g = cp->geometry();
    double c = INFINITY;
    for (std::size_t d = 0; d < g.size(); ++d)
      if (g.active[d])
        c = std::min({c, g.x[d] - g.r[d], g.y[d] - g.r[d], fluid.lattice().nx() - 1 - g.x[d] - g.r[d],
                      fluid.lattice().ny() - 1 - g.y[d] - g.r[d]});
    return c;
  };
  double min_clearance = clearance();
  long double f1x = 0, f1y = 0, fnx = 0, fny = 0;  // free-disk step forces of the first and last steps
  long long checked = 0, worst_step = -1;
  std::vector<double> series_step, series_abs, series_rel;  // per checked step
  ExactSum link_mass, avg_x, avg_y, fixed_x, fixed_y;  // sums over every step
  for (long long s = 0; s < steps; ++s) {
    const bool check = s % check_every == 0;
    FluidTotals before;
    coupling::MassLedger lb0;
    if (check) {
      before = fluid_totals(fluid, cp->solid_map());
      lb0 = cp->mass_ledger();
    }
    model->step();
    const auto& pb = cp->particle_boundary();
    link_mass.add(pb.link_mass());
    ExactSum fx, fy;
    for (std::size_t d = 0; d < pb.fx().size(); ++d) {
      fx.add(pb.fx()[d]);
      fy.add(pb.fy()[d]);
    }
    // Two-step average: the impulse given to the free disks minus the impulse the links took from the
    // fluid in this step; fixed and imposed disks take the link impulse out of the system.
    fnx = fny = 0;
    for (std::size_t d = 0; d < engine.size(); ++d)
      if (engine.motion(d) == dem::Motion::free) {
        fnx += cp->step_fx()[d];
        fny += cp->step_fy()[d];
      }
    if (s == 0) f1x = fnx, f1y = fny;
    for (std::size_t d = 0; d < engine.size(); ++d) {
      if (engine.motion(d) == dem::Motion::free) {
        avg_x.add((long double)(cp->applied_fx()[d] - cp->step_fx()[d]) * dt);
        avg_y.add((long double)(cp->applied_fy()[d] - cp->step_fy()[d]) * dt);
      } else {
        fixed_x.add((long double)cp->step_fx()[d] * dt);
        fixed_y.add((long double)cp->step_fy()[d] * dt);
      }
    }
    if (!check) continue;
    min_clearance = std::min(min_clearance, clearance());
    const FluidTotals after = fluid_totals(fluid, cp->solid_map());
    const auto& l1 = cp->mass_ledger();
    // Fluid momentum change = - link impulse - covered nodes + refilled nodes (exact, lattice units).
    const long double nodes_x = ((long double)l1.jx_uncovered - lb0.jx_uncovered) - ((long double)l1.jx_covered - lb0.jx_covered);
    const long double nodes_y = ((long double)l1.jy_uncovered - lb0.jy_uncovered) - ((long double)l1.jy_covered - lb0.jy_covered);
    const long double rx = (after.jx - before.jx) - (nodes_x - fx.value());
    const long double ry = (after.jy - before.jy) - (nodes_y - fy.value());
    const double scale = double(std::fabs(fx.value()) + std::fabs(fy.value()));
    const double res = double(std::fabs(rx) + std::fabs(ry));
    max_abs_p = std::max(max_abs_p, res);
    series_step.push_back(double(s + 1));
    series_abs.push_back(res);
    series_rel.push_back(scale > 0 ? res / scale : 0.0);
    if (scale > 0 && res / scale > max_rel_p) {
      max_rel_p = res / scale;
      worst_step = s + 1;
    }
    const long double nodes_m = ((long double)l1.uncovered - lb0.uncovered) - ((long double)l1.covered - lb0.covered);
    const long double rm = (after.mass - before.mass) - (nodes_m + pb.link_mass());
    max_rel_m = std::max(max_rel_m, double(std::fabs(rm) / after.mass));
    ++checked;
  }

  const FluidTotals end = fluid_totals(fluid, cp->solid_map());
  long double dpx1, dpy1;
  disk_momentum(engine, dpx1, dpy1);
  const auto& L = cp->mass_ledger();
  nlohmann::json j;
  j["scene"] = file;
  j["steps"] = steps;
  j["checked_steps"] = checked;
  j["threads"] = omp_get_max_threads();
  j["disks"] = engine.size();
  j["min_edge_clearance_nodes"] = min_clearance;  // at the start and every checked step
  j["cells"] = fluid.lattice().cells();
  j["bounce_back"] = cp->options().bounce_back == coupling::BounceBack::bouzidi ? "bouzidi" : "simple";
  j["step_balance"] = {{"max_rel_momentum_residual", max_rel_p}, {"max_abs_momentum_residual", max_abs_p},
                       {"worst_step", worst_step}, {"max_rel_mass_residual", max_rel_m}};
  j["series"] = {{"step", series_step}, {"abs_momentum_residual", series_abs}, {"rel_momentum_residual", series_rel}};
  // Momentum budget over the run [kg m/s].
  const double fluid_dx = mom_si(end.jx - start.jx), fluid_dy = mom_si(end.jy - start.jy);
  const double disk_dx = double(dpx1 - dpx0), disk_dy = double(dpy1 - dpy0);
  const double nodes_x = mom_si(((long double)L.jx_uncovered - ledger0.jx_uncovered) - ((long double)L.jx_covered - ledger0.jx_covered));
  const double nodes_y = mom_si(((long double)L.jy_uncovered - ledger0.jy_uncovered) - ((long double)L.jy_covered - ledger0.jy_covered));
  const double avgx = double(avg_x.value()), avgy = double(avg_y.value());
  const double fixx = -double(fixed_x.value()), fixy = -double(fixed_y.value());
  j["momentum_si"] = {
      {"fluid_start", {mom_si(start.jx), mom_si(start.jy)}},
      {"fluid_change", {fluid_dx, fluid_dy}},
      {"disks_change", {disk_dx, disk_dy}},
      {"total_change", {fluid_dx + disk_dx, fluid_dy + disk_dy}},
      {"from_nodes", {nodes_x, nodes_y}},            // refilled - covered node momentum
      {"from_averaging", {avgx, avgy}},              // applied (averaged) - per-step link impulse
      // the same from the telescoping sum: sum_t [(F_t + F_t-1)/2 - F_t] dt = (F_first - F_last) dt / 2
      {"averaging_first_minus_last", {cp->options().average_two_steps ? double((f1x - fnx) * dt / 2) : 0.0,
                                      cp->options().average_two_steps ? double((f1y - fny) * dt / 2) : 0.0}},
      {"to_fixed_disks", {fixx, fixy}},              // minus the link impulse on fixed / imposed disks
      {"unexplained", {fluid_dx + disk_dx - nodes_x - avgx - fixx, fluid_dy + disk_dy - nodes_y - avgy - fixy}}};
  const double msi = uc.mass_per_depth_to_si(1.0) * thick;  // lattice mass -> kg
  const double nodes_m = double(((long double)L.uncovered - ledger0.uncovered) - ((long double)L.covered - ledger0.covered));
  j["mass"] = {{"fluid_start_kg", double(start.mass) * msi}, {"fluid_change_kg", double(end.mass - start.mass) * msi},
               {"from_nodes_kg", nodes_m * msi}, {"from_links_kg", double(link_mass.value()) * msi},
               {"unexplained_kg", double((end.mass - start.mass) - nodes_m - link_mass.value()) * msi},
               {"relative_change", double((end.mass - start.mass) / start.mass)},
               {"nodes_covered", L.nodes_covered - ledger0.nodes_covered},
               {"nodes_uncovered", L.nodes_uncovered - ledger0.nodes_uncovered}};
  const auto& t = cp->timers();
  const double total = t.map_s + t.collide_stream_s + t.forces_s + t.dem_s;
  j["timers"] = {{"map_s", t.map_s}, {"collide_stream_s", t.collide_stream_s}, {"forces_s", t.forces_s},
                 {"dem_s", t.dem_s}, {"total_s", total}, {"lb_steps", t.steps}, {"dem_steps", t.dem_steps},
                 {"lb_steps_per_s", total > 0 ? double(t.steps) / total : 0.0},
                 {"dem_steps_per_s", total > 0 ? double(t.dem_steps) / total : 0.0},
                 {"mlups", total > 0 ? double(t.steps) * double(fluid.lattice().cells()) / total * 1e-6 : 0.0}};
  Fnv h;
  double p[lb::D2Q9::Q];
  for (int jj = 0; jj < fluid.lattice().ny(); ++jj)
    for (int i = 0; i < fluid.lattice().nx(); ++i) {
      fluid.populations(i, jj, p);
      h.add(p, sizeof p);
    }
  for (std::size_t d = 0; d < engine.size(); ++d)
    for (double v : {engine.x()[d], engine.y()[d], engine.vx()[d], engine.vy()[d], engine.omega()[d]}) h.add(v);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h.h);
  j["state_hash"] = hex;
  std::cout << j.dump(2) << "\n";
  return 0;
}
