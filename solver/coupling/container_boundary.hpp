#pragma once
// A circular container: the fluid inside a circle, the lattice outside it solid, the circle a wall
// at rest or rotating about its centre (scene table [container]). Its links join a fluid node
// inside the circle to a node outside; the bounce-back on them is the disks' (curved_link.hpp):
// simple (Ladd 1994, the wall at the middle of each link) or the linear interpolated bounce-back of
// Bouzidi, Firdaouss & Lallemand (2001) (the wall where the link crosses the circle), both with the
// moving-wall term of paper eq. 6. Force and torque on the wall by momentum exchange (Ladd 1994).
// Lattice units; the geometry is fixed, so the links are found once. README.md in this folder.
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/particle_boundary.hpp"
#include "lb/boundary.hpp"

namespace lbde::coupling {

struct ContainerGeometry {
  double x = 0, y = 0;  // centre, node-index coordinates (node (i, j) at (i, j))
  double r = 0;         // radius, lattice units
  double omega = 0;     // angular velocity of the wall, rad per LB step (0: at rest)
};

struct ContainerLink {
  int i, j;           // the fluid-boundary node (inside the circle)
  int k;              // direction from it to the solid node outside
  double q;           // wall distance from the FB node along the link, in link lengths (simple: 1/2)
  bool interpolated;  // bouzidi: this link interpolates (false: simple bounce-back fallback)
};

class ContainerBoundary final : public lb::Boundary {
 public:
  // Throws std::invalid_argument when a node next to a fluid node inside the circle is off the
  // lattice (the circle must lie inside the box, a node spacing from each side).
  ContainerBoundary(const lb::Lattice& lat, const ContainerGeometry& g, BounceBack scheme);

  void apply(const lb::Lattice& lat, double* fn, double gx, double gy) override;
  void fill_ghosts(const lb::Lattice& lat, double* f, double gx, double gy) override;
  bool in_place_ready() const override { return true; }
  lb::BoundaryStage stage() const override { return lb::BoundaryStage::Wall; }
  std::string describe() const override;
  // An adaptive LB step scale x the built one: the wall's angle per step scales with it.
  void set_time_scale(double scale) override { geom_.omega = omega_built_ * scale; }

  // Node (i, j) is fluid when it lies strictly inside the circle: (i - x)^2 + (j - y)^2 < r^2.
  bool fluid(int i, int j) const { return mask_[std::size_t(i) + std::size_t(nx_) * j] < 0; }
  // Per node (row-major, nx x ny): -1 inside (fluid), 0 outside (solid; the form of a solid map).
  const std::vector<std::int32_t>& mask() const { return mask_; }
  const ContainerGeometry& geometry() const { return geom_; }
  BounceBack scheme() const { return scheme_; }
  const std::vector<ContainerLink>& links() const { return links_; }
  std::size_t fallback_links() const { return fallbacks_; }
  // Force and torque (about the centre) on the wall from the last step's links, lattice units per
  // unit depth, and the fluid mass the links added in that step.
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double torque() const { return tq_; }
  double link_mass() const { return mass_; }

 private:
  template <class Layout, bool Interpolating>
  void exchange(const Layout& lay, double* f);
  int nx_;
  ContainerGeometry geom_;
  double omega_built_;
  BounceBack scheme_;
  std::vector<std::int32_t> mask_;
  std::vector<ContainerLink> links_;
  std::vector<std::size_t> fb_;  // padded index of each link's FB node
  std::vector<double> wx_, wy_;  // each link's wall point x_FB + q e_k
  std::size_t fallbacks_ = 0;
  double fx_ = 0, fy_ = 0, tq_ = 0, mass_ = 0;
};

}  // namespace lbde::coupling
