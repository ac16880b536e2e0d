#pragma once
// Periodic sides: populations that left through one side re-enter through the opposite one.
#include "lb/boundary.hpp"

namespace lbde::lb {

class PeriodicBoundary final : public Boundary {
 public:
  PeriodicBoundary(bool x, bool y) : x_(x), y_(y) {}
  void apply(const Lattice& lat, double* fn, double gx, double gy) override;
  void fill_ghosts(const Lattice& lat, double* f, double gx, double gy) override;
  bool in_place_ready() const override { return true; }
  BoundaryStage stage() const override { return BoundaryStage::Periodic; }
  std::string describe() const override;

 private:
  bool x_, y_;
};

}  // namespace lbde::lb
