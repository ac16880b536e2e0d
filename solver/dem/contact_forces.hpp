#pragma once
// Contact force passes: evaluate the law for every pair row and store the per-row forces
// (gathered per disk afterwards, so no two threads ever add into the same disk).
#include <cstdint>
#include <vector>

#include "dem/contact_law.hpp"
#include "dem/contact_store.hpp"
#include "dem/particles.hpp"
#include "dem/wall.hpp"

namespace lbde::dem {

namespace detail {
class Workers;
}

/// Kick-only normal force of a row: the dashpot impulse of a step in which an unbonded contact
/// started or ended (contact_law.hpp, dashpot_transition_factor), applied in the second half kick
/// of that step only and not stored as a load.
struct KickOnly {
  std::int32_t row = 0;       ///< row of the pass's table
  double fx = 0.0, fy = 0.0;  ///< force on disk a; disk b gets exactly -(fx, fy)
};
/// One list per block of rows (filled in parallel, read in block order: deterministic).
using KickOnlyBlocks = std::vector<std::vector<KickOnly>>;

struct PairPassResult {
  LawTally tally;
  std::int64_t overlap_row = -1;  ///< the row with the deepest overlap beyond the divergence limit (first on ties)
  double overlap_ratio = 0.0;     ///< its overlap / smaller radius
  std::int64_t nonfinite_row = -1;  ///< first row with a non-finite force or coincident centres
  bool any_break = false;
  std::size_t kick_only = 0;      ///< kick-only forces written to the block lists
  void add(const PairPassResult& o);
};

struct PairPassSettings {
  double dt = 0.0;
  bool advance = true;            ///< false: re-evaluate at fixed time (no shear increment, no energy)
  bool dashpot = false;           ///< normal dashpot on (predicted v(n+1) when advancing, present v at fixed time)
  double overlap_limit = 0.5;     ///< divergence limit on overlap / smaller radius
  detail::Workers* workers = nullptr;  ///< the engine's threads; nullptr: the calling thread
};

/// Disk-disk rows; writes slots [0, t.size()) of out, and the kick-only forces of advancing
/// dashpot passes to `kicks` (one list per block).
PairPassResult disk_pair_forces(const Particles& p, PairTable& t, const LawConstants& L,
                                const PairPassSettings& s, ContactOutputs& out,
                                std::vector<PairPassResult>& scratch, KickOnlyBlocks& kicks);

/// Disk-wall rows; writes slots [slot0, slot0 + t.size()) of out.
PairPassResult wall_pair_forces(const Particles& p, const std::vector<Wall>& walls, PairTable& t,
                                const LawConstants& L, const PairPassSettings& s, ContactOutputs& out,
                                std::size_t slot0, std::vector<PairPassResult>& scratch, KickOnlyBlocks& kicks);

}  // namespace lbde::dem
