#pragma once
// Explicit time integration: velocity Verlet (kick-drift-kick), translation and rotation.
//   v(n+1/2) = v(n) + F(n)/m dt/2;  x(n+1) = x(n) + v(n+1/2) dt;  forces F(n+1);  v(n+1) = v(n+1/2) + F(n+1)/m dt/2
// Velocities stored in Particles are synchronised with positions at the end of each step.
#include <cstdint>
#include <vector>

#include "dem/contact_store.hpp"
#include "dem/particles.hpp"

namespace lbde::dem {

namespace detail {
class Workers;
}

struct DriftSettings {
  double dt = 0.0, gx = 0.0, gy = 0.0;
  bool predict = false;  ///< compute pred_v = v(n) + a(n) dt, the end-of-step velocity estimate for dashpots
  bool local_damping = false;  ///< book the work of the local-damping part of F(n)
  detail::Workers* workers = nullptr;  ///< the engine's threads; nullptr: the calling thread
};

struct DriftResult {
  double work_boundary = 0.0, dissipated_local = 0.0;
  double max_speed2 = 0.0;  ///< max |v(n+1/2)|^2 over moving disks (bounds the displacement of this drift)
  void add(const DriftResult& o);
};

/// First half kick with the stored loads F(n), then the drift to x(n+1). Driven disks move at
/// their imposed velocity; fixed and inactive disks stay.
DriftResult drift(Particles& p, const DriftSettings& s, std::vector<DriftResult>& scratch);

struct KickSettings {
  double dt = 0.0, gx = 0.0, gy = 0.0;
  double alpha = 0.0;          ///< Cundall local damping coefficient
  bool kick = true;            ///< false: only gather the loads (re-evaluation at fixed time)
  double disp_limit = 0.5;     ///< divergence limit: |v| dt <= disp_limit r, |omega| dt <= disp_limit
  detail::Workers* workers = nullptr;  ///< the engine's threads; nullptr: the calling thread
};

struct KickResult {
  double kinetic_translational = 0.0, kinetic_rotational = 0.0;
  double dissipated_local = 0.0, work_boundary = 0.0;
  double work_gravity = 0.0, work_external = 0.0;  ///< over the drift of this step
  std::int64_t bad_particle = -1;  ///< the disk failing the divergence checks by most (first on ties)
  int bad_quantity = 0;            ///< 1 velocity, 2 angular velocity
  double bad_value = 0.0;
  double bad_ratio = 0.0;          ///< its step displacement (or rotation) / limit; inf if not finite
  void add(const KickResult& o);
};

/// Gathers contact loads per disk in a fixed order, adds external loads and gravity, applies
/// local damping, stores the loads F(n+1) and does the second half kick.
KickResult gather_and_kick(Particles& p, const Incidence& inc, const ContactOutputs& out, const KickSettings& s,
                           std::vector<KickResult>& scratch);

}  // namespace lbde::dem
