// lbde_dem_modes: normal modes of bonded disk packings (Eigen) against the DE engine.
//   lbde_dem_modes modes    --packing pair|chain|triangle|hex|poly [--n N] [--ks-over-kn K] [--steps S]
//   lbde_dem_modes modes    --packing csv --csv FILE [--walls Y0,Y1] [--tolerance T] [--density RHO]
//                           [--kn-over-d KN]   (a saved packing, e.g. the HET's drilled sample: disks
//                           x,y,radius; walls y = Y0 (bottom) and y = Y1 (top), disks bonded to them)
//   lbde_dem_modes leapfrog [--fractions 0.1,0.5,...] [--steps S]
// modes: K phi = omega^2 M phi of the linearised contact law (stiffness.hpp); the exact critical step
// of the engine's velocity Verlet, 2 / omega_max, against dem::Engine::critical_time_step() and
// against the step at which a run of the engine actually grows (bisection).
// leapfrog: a bonded pair oscillating along its axis, stepped by the engine; its discrete frequency
// against sin(omega_d dt / 2) = omega dt / 2. One JSON object on stdout, SI units.
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "dem/engine.hpp"
#include "stiffness.hpp"

using namespace lbde;
using namespace lbde::verification;

namespace {

struct Opts {
  std::map<std::string, std::string> kv;
  double num(const std::string& k, double d) const { return kv.count(k) ? std::stod(kv.at(k)) : d; }
  std::string str(const std::string& k, const std::string& d) const { return kv.count(k) ? kv.at(k) : d; }
  std::vector<double> list(const std::string& k, std::vector<double> d) const {
    if (!kv.count(k)) return d;
    std::vector<double> out;
    std::stringstream s(kv.at(k));
    for (std::string item; std::getline(s, item, ',');) out.push_back(std::stod(item));
    return out;
  }
};

constexpr double kR = 1e-3, kRho = 2650.0;  // disk radius [m] and density [kg/m^3]

dem::MaterialParams material(double ks_over_kn, double kn_over_d = 150e6) {
  dem::MaterialParams m;
  m.kn_over_d = kn_over_d;    // paper 2.4: 150e6 N/m^2
  m.ks_over_kn = ks_over_kn;  // paper 2.4: 0.4
  m.friction_deg = 20.0;
  m.cn_over_d = -1e12;        // bonds far stronger than any load here: the law stays linear
  m.cs_over_d = 1e12;
  return m;
}

// Centres and radii of a packing; neighbours touch exactly (distance r_i + r_j).
void layout(const std::string& kind, int n, std::vector<double>& x, std::vector<double>& y, std::vector<double>& r) {
  x.clear(); y.clear(); r.clear();
  auto add = [&](double a, double b, double c) { x.push_back(a); y.push_back(b); r.push_back(c); };
  if (kind == "pair") { add(0, 0, kR); add(2 * kR, 0, kR); }
  else if (kind == "chain") { for (int i = 0; i < n; ++i) add(2 * kR * i, 0, kR); }
  else if (kind == "triangle") { add(0, 0, kR); add(2 * kR, 0, kR); add(kR, std::sqrt(3.0) * kR, kR); }
  else if (kind == "hex" || kind == "poly") {
    // A hexagonal patch of `n` rings around a centre disk; "poly": radii 0.8..1 of the half spacing
    // (a fixed sequence), bonds across the gaps (stress-free reference).
    unsigned long long s = 88172645463325252ull;
    for (int q = -n; q <= n; ++q)
      for (int p = -n; p <= n; ++p) {
        if (std::abs(q) > n || std::abs(p) > n || std::abs(p + q) > n) continue;
        double rr = kR;
        if (kind == "poly") {
          s ^= s << 13; s ^= s >> 7; s ^= s << 17;
          rr = kR * (0.8 + 0.2 * double(s >> 11) / 9007199254740992.0);
        }
        add(2 * kR * (p + 0.5 * q), 2 * kR * (std::sqrt(3.0) / 2 * q), rr);
      }
  } else {
    throw std::invalid_argument("--packing: pair, chain, triangle, hex or poly, not " + kind);
  }
}

// A packing to analyse: a generated layout (kind, n) or a saved one (kind "csv": disks from a file,
// optional bottom and top walls y = walls[0], walls[1] to which the touching disks are bonded).
struct Packing {
  std::string kind = "pair";
  int n = 2;
  double ks_over_kn = 0.4, kn_over_d = 150e6, density = kRho;
  std::string csv;
  std::vector<double> walls;
  double tolerance = 0.45 * kR;  // bond gap tolerance [m]
};

Packing packing(const Opts& o) {
  Packing p;
  p.kind = o.str("packing", "pair");
  p.n = int(o.num("n", p.kind == "chain" ? 8 : 2));
  p.ks_over_kn = o.num("ks-over-kn", 0.4);
  p.kn_over_d = o.num("kn-over-d", 150e6);
  p.density = o.num("density", kRho);
  p.csv = o.str("csv", "");
  p.walls = o.list("walls", {});
  p.tolerance = o.num("tolerance", p.kind == "csv" ? 0.0 : 0.45 * kR);
  if (p.kind == "csv" && p.csv.empty()) throw std::invalid_argument("--packing csv needs --csv FILE");
  if (!p.walls.empty() && p.walls.size() != 2) throw std::invalid_argument("--walls: two values Y0,Y1");
  return p;
}

void read_csv(const std::string& path, std::vector<double>& x, std::vector<double>& y, std::vector<double>& r) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--csv " + path + ": cannot be read");
  std::string line;
  std::getline(in, line);  // header x,y,radius
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream s(line);
    std::string a, b, c;
    std::getline(s, a, ','); std::getline(s, b, ','); std::getline(s, c, ',');
    x.push_back(std::stod(a)); y.push_back(std::stod(b)); r.push_back(std::stod(c));
  }
  if (x.empty()) throw std::invalid_argument("--csv " + path + ": no disks");
}

std::unique_ptr<dem::Engine> build(const Packing& p) {
  auto e = std::make_unique<dem::Engine>(material(p.ks_over_kn, p.kn_over_d));
  std::vector<double> x, y, r;
  if (p.kind == "csv") read_csv(p.csv, x, y, r);
  else layout(p.kind, p.n, x, y, r);
  for (std::size_t i = 0; i < x.size(); ++i) e->add_disk(x[i], y[i], r[i], p.density);
  if (!p.walls.empty()) {
    e->add_wall(dem::Wall::bottom(p.walls[0]));
    e->add_wall(dem::Wall::top(p.walls[1]));
  }
  dem::BondOptions bo;
  bo.gap_mode = dem::GapBond::stress_free;
  bo.include_walls = !p.walls.empty();
  // generated layouts: neighbours only (next-nearest are 2 sqrt(3) - 2 r_max apart and more)
  e->bond_touching(p.tolerance, bo);
  return e;
}

// Whether a run of the engine at dt grows: small pseudo-random velocities, `steps` steps; the
// largest displacement over the last eighth of the run against that over the first eighth.
bool grows(const Packing& p, double dt, int steps, double& ratio) {
  auto e = build(p);
  const std::size_t m = e->size();
  const std::vector<double> x0(e->x().begin(), e->x().end()), y0(e->y().begin(), e->y().end());
  unsigned long long s = 1181783497276652981ull;
  auto rnd = [&] { s ^= s << 13; s ^= s >> 7; s ^= s << 17; return double(s >> 11) / 9007199254740992.0 - 0.5; };
  for (std::size_t i = 0; i < m; ++i) {
    e->set_velocity(i, 1e-9 * rnd(), 1e-9 * rnd());
    e->set_angular_velocity(i, 1e-9 / e->radius()[i] * rnd());
  }
  double early = 0, late = 0;
  try {
    for (int k = 0; k < steps; ++k) {
      e->step(dt, true);
      double d = 0;
      for (std::size_t i = 0; i < m; ++i)
        d = std::max({d, std::abs(e->x()[i] - x0[i]), std::abs(e->y()[i] - y0[i]), std::abs(e->theta()[i]) * e->radius()[i]});
      if (k < steps / 8) early = std::max(early, d);
      if (k >= steps - steps / 8) late = std::max(late, d);
      if (!std::isfinite(d) || d > 1e-6 * kR) { ratio = INFINITY; return true; }  // far beyond the seed
    }
  } catch (const std::exception&) {
    ratio = INFINITY;
    return true;  // the engine's divergence guard stopped it
  }
  ratio = late / early;
  return ratio > 100.0;
}

nlohmann::json cmd_modes(const Opts& o) {
  const Packing pk = packing(o);
  const std::string& kind = pk.kind;
  const double ks = pk.ks_over_kn;
  const int steps = int(o.num("steps", 4000));
  auto e = build(pk);
  const int m = int(e->size());
  std::vector<Spring> springs;
  const dem::MaterialParams mat = material(ks, pk.kn_over_d);
  std::size_t wall_bonds = 0;
  for (const auto& c : e->contacts()) {
    if (!c.bonded) continue;
    const double ri = e->radius()[c.i], rj = c.j >= 0 ? e->radius()[c.j] : 0.0;
    const double kn = mat.kn_over_d * (c.j >= 0 ? ri + rj : 2.0 * ri);  // kn = (kn/d) d, d = 2 r for a wall (paper 2.4)
    springs.push_back({c.i, c.j, c.nx, c.ny, ri, rj, kn, mat.ks_over_kn * kn});
    wall_bonds += c.j < 0;
  }
  const std::vector<double> mass(e->mass().begin(), e->mass().end()), inertia(e->inertia().begin(), e->inertia().end());
  const Eigen::VectorXd w = normal_frequencies(assemble_stiffness(m, springs), assemble_mass(mass, inertia));
  const double w_max = w.maxCoeff(), dt_exact = 2.0 / w_max;  // velocity Verlet: omega dt < 2
  const auto cts = e->critical_time_step();
  // Bisection for the step at which the run grows, in [0.9, 1.1] x dt_exact.
  double lo = 0.9, hi = 1.1, ratio = 0;
  const bool lo_grows = grows(pk, lo * dt_exact, steps, ratio);
  const bool hi_grows = grows(pk, hi * dt_exact, steps, ratio);
  for (int it = 0; it < 22 && !lo_grows && hi_grows; ++it) {
    const double mid = 0.5 * (lo + hi);
    (grows(pk, mid * dt_exact, steps, ratio) ? hi : lo) = mid;
  }
  nlohmann::json freqs = nlohmann::json::array();
  for (Eigen::Index i = 0; i < w.size(); ++i) freqs.push_back(w(i));
  return {{"packing", kind}, {"disks", m}, {"bonds", springs.size()}, {"wall_bonds", wall_bonds}, {"ks_over_kn", ks},
          {"kn_over_d", mat.kn_over_d}, {"radius", e->radius()[0]}, {"density", pk.density}, {"mass0", mass[0]}, {"inertia0", inertia[0]},
          {"omega", freqs}, {"omega_max", w_max}, {"dt_exact", dt_exact},
          {"engine_dt_crit", cts.dt_crit}, {"engine_dt_current_contacts", cts.dt_current_contacts},
          {"engine_omega_bound", cts.omega_max}, {"engine_dt_allowed", cts.dt_allowed},
          {"blowup_bracket", {lo, hi}}, {"blowup_found", !lo_grows && hi_grows}, {"blowup_dt", 0.5 * (lo + hi) * dt_exact},
          {"steps", steps}};
}

nlohmann::json cmd_leapfrog(const Opts& o) {
  const int steps = int(o.num("steps", 2000));
  nlohmann::json rows = nlohmann::json::array();
  double omega = 0;
  for (double f : o.list("fractions", {0.05, 0.3, 0.6, 0.9, 0.99})) {
    auto e = build(Packing{});  // the bonded pair, ks/kn = 0.4
    const double m = e->mass()[0], kn = material(0.4).kn_over_d * 2 * kR;
    omega = std::sqrt(2.0 * kn / m);  // normal mode of the pair: kn (1/m + 1/m) (equal masses)
    const double dt = f * 2.0 / omega;
    e->set_velocity(0, -1e-6, 0.0);
    e->set_velocity(1, 1e-6, 0.0);
    std::vector<double> s{e->x()[1] - e->x()[0] - 2 * kR};
    for (int k = 0; k < steps; ++k) {
      e->step(dt, true);
      s.push_back(e->x()[1] - e->x()[0] - 2 * kR);
    }
    // Verlet positions obey s_{n+1} + s_{n-1} = 2 cos(omega_d dt) s_n exactly: least squares for cos.
    double num = 0, den = 0;
    for (std::size_t k = 1; k + 1 < s.size(); ++k) { num += s[k] * (s[k + 1] + s[k - 1]); den += 2 * s[k] * s[k]; }
    const double wd = std::acos(num / den) / dt;
    const double pred = 2.0 * std::asin(omega * dt / 2.0) / dt;  // sin(omega_d dt/2) = omega dt/2
    rows.push_back({{"fraction_of_critical", f}, {"dt", dt}, {"omega_d_measured", wd}, {"omega_d_predicted", pred},
                    {"rel_dev", std::abs(wd - pred) / pred}, {"omega_d_over_omega", wd / omega}});
  }
  return {{"omega", omega}, {"steps", steps}, {"rows", rows}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || (std::string(argv[1]) != "modes" && std::string(argv[1]) != "leapfrog")) {
    std::cerr << "lbde_dem_modes: first argument must be modes or leapfrog\n";
    return 2;
  }
  try {
    Opts o;
    for (int i = 2; i + 1 < argc; i += 2) {
      const std::string k = argv[i];
      if (k.rfind("--", 0) != 0) throw std::invalid_argument("argument " + k + ": expected --key value");
      o.kv[k.substr(2)] = argv[i + 1];
    }
    std::cout << (std::string(argv[1]) == "modes" ? cmd_modes(o) : cmd_leapfrog(o)).dump(1) << "\n";
  } catch (const std::exception& ex) {
    std::cerr << "lbde_dem_modes " << argv[1] << ": " << ex.what() << "\n";
    return 2;
  }
  return 0;
}
