#pragma once
// Halfway bounce-back wall on one side, at rest or sliding with a given velocity: the wall lies on
// the domain edge, half a lattice step beyond the last node row.
#include "lb/boundary.hpp"
#include "lb/side.hpp"

namespace lbde::lb {

class WallBoundary final : public Boundary {
 public:
  // (ux, uy): wall velocity in lattice units (only its tangential part is meaningful).
  WallBoundary(Side side, double ux = 0.0, double uy = 0.0) : side_(side), ux_(ux), uy_(uy), ux0_(ux), uy0_(uy) {}
  void apply(const Lattice& lat, double* fn, double gx, double gy) override;
  void fill_ghosts(const Lattice& lat, double* f, double gx, double gy) override;
  bool in_place_ready() const override { return true; }
  BoundaryStage stage() const override { return BoundaryStage::Wall; }
  std::string describe() const override;
  // u_w = scale x the built wall velocity (lattice velocity = u dt / h).
  void set_time_scale(double scale) override { ux_ = scale * ux0_, uy_ = scale * uy0_; }

 private:
  template <class Layout>
  void bounce(const Lattice& lat, double* f, const Layout& at) const;
  Side side_;
  double ux_, uy_;
  double ux0_, uy0_;  // as built
};

}  // namespace lbde::lb
