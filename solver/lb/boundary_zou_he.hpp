#pragma once
// Zou & He (1997) pressure and velocity boundaries: the unknown populations of each side node are
// set so that the node has the imposed density (pressure) or velocity, with the non-equilibrium part
// of the normal population bounced back.
#include <vector>

#include "lb/boundary.hpp"
#include "lb/side.hpp"

namespace lbde::lb {

class ZouHeBoundary final : public Boundary {
 public:
  // Pressure side: imposed lattice density rho (tangential velocity zero).
  static ZouHeBoundary pressure(Side side, double rho);
  // Velocity side: imposed lattice velocity per node along the side (ordered as SideFrame::node).
  static ZouHeBoundary velocity(Side side, std::vector<double> ux, std::vector<double> uy);

  void apply(const Lattice& lat, double* fn, double gx, double gy) override;
  void fill_ghosts(const Lattice& lat, double* f, double gx, double gy) override;
  bool in_place_ready() const override { return true; }
  BoundaryStage stage() const override { return BoundaryStage::Open; }
  std::string describe() const override;
  Side side() const { return side_; }
  // Pressure: rho = 1 + scale^2 (rho_built - 1) (the physical pressure p = rho0 c_s^2 (rho - 1) kept
  // while c_s = C / sqrt(3) changes with the step); velocity: u = scale x u_built.
  void set_time_scale(double scale) override;

 private:
  ZouHeBoundary(Side side, bool is_pressure) : side_(side), is_pressure_(is_pressure) {}
  template <class Layout>
  void close(const Lattice& lat, double* f, double gx, double gy, const Layout& at) const;
  Side side_;
  bool is_pressure_;
  double rho_ = 1.0;
  std::vector<double> ux_, uy_;
  double rho0_ = 1.0;               // as built
  std::vector<double> ux0_, uy0_;   // as built
};

}  // namespace lbde::lb
