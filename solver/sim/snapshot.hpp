#pragma once
// Physical-unit node fields of the fluid, for the writers and the reporters. With a coupler, solid
// nodes are flagged and carry the velocity of the disk surface (their populations are not fluid).
#include "io/binary_io.hpp"
#include "io/field_snapshot.hpp"
#include "lb/fluid.hpp"
#include "sim/model.hpp"
#include "units/unit_converter.hpp"

namespace lbde::sim {

io::FieldSnapshot snapshot(const lb::Fluid& fluid, const units::UnitConverter& uc,
                           const coupling::Coupler* coupler = nullptr);
io::FieldSnapshot snapshot(const Model& model);
// The same into existing storage (`m`: the lattice-unit moments), so that a per-step caller
// allocates nothing once the vectors have their size.
void snapshot_into(const lb::Fluid& fluid, const units::UnitConverter& uc, const coupling::Coupler* coupler,
                   io::FieldSnapshot& s, lb::MacroFields& m);

// The running sum of field snapshots behind output.mean_last (checkpointed with the run).
class FieldMean {
 public:
  void add(const io::FieldSnapshot& s);
  // Adds the model's current fields, through buffers kept between calls.
  void add(const Model& model);
  long long count() const { return count_; }
  // The sum times 1 / count, stamped with the given step and time.
  io::FieldSnapshot mean(long long step, double time) const;
  void save_state(io::BinWriter& w) const;
  void load_state(io::BinReader& r);

 private:
  io::FieldSnapshot sum_;
  long long count_ = 0;
  io::FieldSnapshot now_;  // scratch: the latest snapshot (not part of the state)
  lb::MacroFields work_;
};

// Advances the model `steps` more steps and returns the fluid fields averaged over those steps.
io::FieldSnapshot advance_and_average(Model& model, long long steps);

}  // namespace lbde::sim
