#pragma once
// The fluid an operator command analyses, built with the solver's own classes: the collide-stream
// sweep (lb::make_bgk_sweep / make_trt_sweep), the boundary operators and the Guo body force.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lattice_symbol.hpp"
#include "lb/fluid.hpp"
#include "lb/side.hpp"
#include "coupling/particle_boundary.hpp"

namespace lbde::verification {

struct FluidSpec {
  Collision collision;
  int nx = 8, ny = 8;
  bool periodic_x = true, periodic_y = true;
  // Halfway bounce-back walls: side -> tangential wall velocity (lattice units).
  std::map<lb::Side, double> walls;
  // Zou-He sides: pressure (density) on the right, velocity (uniform ux) on the left, if set.
  bool zou_he_left_velocity = false, zou_he_right_pressure = false;
  double inlet_ux = 0.0, outlet_rho = 1.0;
  double gx = 0.0, gy = 0.0;  // Guo body force per unit mass
  // A fixed disk (radius > 0) through the coupling's own links (coupling::ParticleBoundary):
  // centre in node-index coordinates, radius in lattice units, simple or Bouzidi bounce-back.
  double disk_x = 0, disk_y = 0, disk_r = 0;
  coupling::BounceBack disk_scheme = coupling::BounceBack::simple;
  // The disk's map and geometry, which its boundary operator reads: owned here, made by make().
  mutable std::vector<std::shared_ptr<coupling::SolidMap>> maps;
  mutable std::vector<std::shared_ptr<coupling::DiskGeometry>> disks;
  lb::Storage storage = lb::Storage::two_lattice;
  std::unique_ptr<lb::Fluid> make() const;
};

// Command-line arguments: --key value pairs.
struct Args {
  std::map<std::string, std::string> kv;
  static Args parse(int argc, char** argv, int first);
  double num(const std::string& k, double def) const;
  int integer(const std::string& k, int def) const;
  std::string str(const std::string& k, const std::string& def) const;
  std::vector<double> list(const std::string& k, const std::vector<double>& def) const;
  // --model bgk|trt --lambda L --magic M
  Collision collision() const;
};

}  // namespace lbde::verification
