#include "fluid_spec.hpp"

#include <sstream>
#include <stdexcept>

#include "lb/boundary_periodic.hpp"
#include "lb/boundary_wall.hpp"
#include "lb/boundary_zou_he.hpp"
#include "lb/collide_stream.hpp"

namespace lbde::verification {

std::unique_ptr<lb::Fluid> FluidSpec::make() const {
  auto sweep = collision.trt ? lb::make_trt_sweep(collision.lambda, collision.magic, lb::StoreMode::ordinary)
                             : lb::make_bgk_sweep(collision.lambda, lb::StoreMode::ordinary);
  std::vector<std::unique_ptr<lb::Boundary>> b;
  if (periodic_x || periodic_y) b.push_back(std::make_unique<lb::PeriodicBoundary>(periodic_x, periodic_y));
  for (const auto& [side, u] : walls) {
    const bool horizontal = side == lb::Side::Bottom || side == lb::Side::Top;
    b.push_back(std::make_unique<lb::WallBoundary>(side, horizontal ? u : 0.0, horizontal ? 0.0 : u));
  }
  if (zou_he_left_velocity)
    b.push_back(std::make_unique<lb::ZouHeBoundary>(lb::ZouHeBoundary::velocity(
        lb::Side::Left, std::vector<double>(ny, inlet_ux), std::vector<double>(ny, 0.0))));
  if (zou_he_right_pressure)
    b.push_back(std::make_unique<lb::ZouHeBoundary>(lb::ZouHeBoundary::pressure(lb::Side::Right, outlet_rho)));
  if (disk_r > 0) {
    auto g = std::make_shared<coupling::DiskGeometry>();
    g->resize(1);
    g->x[0] = disk_x; g->y[0] = disk_y; g->r[0] = disk_r;
    g->vx[0] = g->vy[0] = g->omega[0] = 0.0;
    auto m = std::make_shared<coupling::SolidMap>(nx, ny);
    std::vector<coupling::NodeChange> changes;
    m->update(*g, changes);
    auto pb = std::make_unique<coupling::ParticleBoundary>(*m, *g, disk_scheme);
    pb->rebuild_links(lb::Lattice(nx, ny), changes);
    b.push_back(std::move(pb));
    maps.push_back(m);
    disks.push_back(g);
  }
  return std::make_unique<lb::Fluid>(nx, ny, std::move(sweep), std::move(b), gx, gy, storage);
}

Args Args::parse(int argc, char** argv, int first) {
  Args a;
  for (int i = first; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k.rfind("--", 0) != 0 || i + 1 >= argc)
      throw std::invalid_argument("argument " + k + ": expected --key value");
    a.kv[k.substr(2)] = argv[i + 1];
  }
  return a;
}

double Args::num(const std::string& k, double def) const {
  auto it = kv.find(k);
  if (it == kv.end()) return def;
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used != it->second.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument("--" + k + ": not a number: " + it->second);
  }
}

int Args::integer(const std::string& k, int def) const {
  const double v = num(k, def);
  if (v != int(v)) throw std::invalid_argument("--" + k + ": not an integer");
  return int(v);
}

std::string Args::str(const std::string& k, const std::string& def) const {
  auto it = kv.find(k);
  return it == kv.end() ? def : it->second;
}

std::vector<double> Args::list(const std::string& k, const std::vector<double>& def) const {
  auto it = kv.find(k);
  if (it == kv.end()) return def;
  std::vector<double> out;
  std::stringstream s(it->second);
  std::string item;
  while (std::getline(s, item, ',')) out.push_back(std::stod(item));
  return out;
}

Collision Args::collision() const {
  Collision c;
  const std::string m = str("model", "bgk");
  if (m != "bgk" && m != "trt") throw std::invalid_argument("--model: bgk or trt, not " + m);
  c.trt = m == "trt";
  c.lambda = num("lambda", 1.0);
  c.magic = num("magic", 0.25);
  if (!(c.lambda > 0.5)) throw std::invalid_argument("--lambda: must be > 1/2");
  if (c.trt && !(c.magic > 0)) throw std::invalid_argument("--magic: must be > 0");
  return c;
}

}  // namespace lbde::verification
