// Exact binary state of a Model for checkpoint/restart: its own counters, then the parts it has.
#include <istream>
#include <ostream>
#include <stdexcept>
#include <type_traits>

#include "io/binary_io.hpp"
#include "sim/model.hpp"

namespace lbde::sim {
namespace {
constexpr std::uint64_t kModelStateTag = 0x4c42444d4f44'5331ull;  // "LBDMODS1"
static_assert(std::is_trivially_copyable_v<Model::Removal> && sizeof(Model::Removal) == 6 * 8, "stored raw");
}  // namespace

std::uint8_t Model::parts() const {
  return std::uint8_t((fluid_ ? 1 : 0) | (engine_ ? 2 : 0) | (coupler_ ? 4 : 0));
}

void Model::save_state(std::ostream& out) const {
  io::BinWriter w(out);
  w.put(kModelStateTag);
  w.put(parts());
  w.put(steps_);
  w.vec(removals_);
  w.put(removed_mass_);
  if (control_) {  // adaptive LB step: the step's units, then the fluid's populations in them
    control_->save_state(w);
    w.put(ticks_), w.put(pending_n_);
  }
  if (fluid_) fluid_->save_state(out);
  if (engine_) engine_->save_state(out);
  if (coupler_) coupler_->save_state(out);
  if (!out) throw std::runtime_error("model: save_state: writing the state failed (stream error)");
}

void Model::load_state(std::istream& in) {
  io::BinReader r(in);
  if (r.get<std::uint64_t>("the model tag") != kModelStateTag) throw std::runtime_error("not a model state block");
  const auto parts = r.get<std::uint8_t>("the model parts");
  if (parts != this->parts())
    throw std::runtime_error("the checkpoint's model has other parts (fluid, discrete elements, coupling)");
  const auto steps = r.get<long long>("the step count");
  auto removals = r.vec<Removal>("the removals");
  const auto removed_mass = r.get<double>("the removed mass");
  if (control_) {
    control_->load_state(r);
    ticks_ = r.get<long long>("the adaptive step's units"), pending_n_ = r.get<long long>("the adaptive step's units");
    if (control_->n() < 1 || control_->n() > control_->n_max())
      throw std::runtime_error("the checkpoint's LB step is outside this scene's [1, n_max]");
    set_step_parameters(control_->n());
  }
  if (fluid_) fluid_->load_state(in);
  if (engine_) engine_->load_state(in);
  if (coupler_) coupler_->load_state(in);
  update_solid_mask();
  steps_ = steps;
  removals_ = std::move(removals);
  removed_mass_ = removed_mass;
}

}  // namespace lbde::sim
