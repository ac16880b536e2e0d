// The engine's divergence reports: the disk or contact at fault named (index, position, text) and
// the DivergenceError thrown with the remedy (dem/divergence.hpp).
#include "dem/engine.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "dem/engine_detail.hpp"

namespace lbde::dem {

namespace cf = contact_flags;
using engine_detail::centre_distance;
using engine_detail::fmt;

Engine::Named Engine::name_disk(std::size_t i) const {
  Named n;
  n.index = static_cast<std::int64_t>(i);
  n.x = p_.x[i];
  n.y = p_.y[i];
  n.text = "disk " + std::to_string(i) + " at (" + fmt(n.x) + ", " + fmt(n.y) + ") m";
  return n;
}

Engine::Named Engine::name_contact(bool walls, std::size_t k) const {
  const PairTable& t = walls ? wall_pairs_ : disk_pairs_;
  const auto a = static_cast<std::size_t>(t.a[k]), b = static_cast<std::size_t>(t.b[k]);
  Named n;
  n.index = t.a[k];
  n.other = t.b[k];
  // contact point: middle of the overlap, as contacts() (the centre of disk a if there is no normal)
  double nx = 0.0, ny = 0.0, delta = 0.0;
  if (walls) {
    nx = -walls_[b].nx;
    ny = -walls_[b].ny;
    delta = p_.radius[a] - walls_[b].signed_distance(p_.x[a], p_.y[a]);
  } else {
    const double dx = p_.x[b] - p_.x[a], dy = p_.y[b] - p_.y[a], dist = centre_distance(dx, dy);
    if (dist > 0.0 && std::isfinite(dist)) {
      nx = dx / dist;
      ny = dy / dist;
    }
    delta = p_.radius[a] + p_.radius[b] - dist;
  }
  const double lever = p_.radius[a] - 0.5 * delta;  // middle of the overlap
  n.x = p_.x[a] + lever * nx;
  n.y = p_.y[a] + lever * ny;
  if (!std::isfinite(n.x) || !std::isfinite(n.y)) {
    n.x = p_.x[a];
    n.y = p_.y[a];
  }
  n.text = (walls ? "contact of disk " + std::to_string(a) + " with wall " + std::to_string(b)
                  : "contact of disks " + std::to_string(a) + " and " + std::to_string(b)) +
           " at (" + fmt(n.x) + ", " + fmt(n.y) + ") m";
  return n;
}

void Engine::diverged(const std::string& what, DivergenceError::Where where, const Named& obj,
                      const std::string& quantity, double value, const std::string& hint) {
  diverged_ = true;
  if (!dt_cache_valid_) {
    dt_cache_ = critical_time_step();
    dt_cache_valid_ = true;
  }
  std::ostringstream m;
  m << "dem: divergence at step " << steps_ << " (t = " << fmt(time_) << " s): " << what << "; " << quantity
    << " = " << fmt(value) << ". " << hint << " Current dt = " << fmt(current_dt_) << " s, dt_crit = "
    << fmt(dt_cache_.dt_crit) << " s: reduce dt below dt_crit (x safety " << fmt(opt_.dt_safety) << " = "
    << fmt(dt_cache_.dt_allowed) << " s) if it is above.";
  throw DivergenceError(m.str(), steps_, where, obj.index, obj.other, quantity, value, obj.text, obj.x, obj.y);
}

void Engine::check_pass(const PairPassResult& r, bool walls, const char* phase) {
  const auto where = walls ? DivergenceError::Where::wall_contact : DivergenceError::Where::contact;
  if (r.nonfinite_row >= 0) {
    const auto k = static_cast<std::size_t>(r.nonfinite_row);
    const Named c = name_contact(walls, k);
    diverged(c.text + " has a non-finite force or coincident centres (" + phase + ")", where, c, "contact force",
             out_.on_a((walls ? disk_pairs_.size() : 0) + k).fx,
             "Disks overlapping completely or infinite velocities: the scheme is unstable or the initial positions are wrong.");
  }
  if (r.overlap_row >= 0) {
    const Named c = name_contact(walls, static_cast<std::size_t>(r.overlap_row));
    diverged(c.text + " overlaps beyond the limit, the deepest such contact (" + phase + ")", where, c,
             "overlap / smaller radius", r.overlap_ratio,
             "Contacts this deep mean disks pass through each other: too large dt or impact velocity, too soft "
             "kn_over_d for the loads, or overlapping initial positions (limit: DivergenceLimits::max_overlap_ratio).");
  }
}

}  // namespace lbde::dem
