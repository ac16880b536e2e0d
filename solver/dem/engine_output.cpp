// The engine's output: energies (the balance of dem/energy.hpp), the contact list and the contact
// and bond counts, of the present state (contacts not yet evaluated are evaluated on copies).
#include "dem/engine.hpp"

#include <cmath>
#include <vector>
#include <string>

#include "dem/cell_list.hpp"
#include "dem/engine_detail.hpp"

namespace lbde::dem {

namespace cf = contact_flags;
using engine_detail::centre_distance;
using engine_detail::fmt;

double Engine::elastic_energy(const ContactView& v, double* normal, double* shear) const {
  double en = 0.0, es = 0.0;
  auto row = [&](const PairTable& t, std::size_t k, double delta, double d) {
    const double kn = law_.kn_over_d * d, ks = law_.ks_over_kn * kn;
    const double e = delta - t.delta0[k];
    en += 0.5 * kn * e * e;                              // kn delta^2 / 2
    if (ks > 0.0) es += t.fs[k] * t.fs[k] / (2.0 * ks);  // Fs^2 / (2 ks)
  };
  const PairTable& dp = *v.disk;
  const PairTable& wp = *v.wall;
  for (std::size_t k = 0; k < dp.size(); ++k) {
    if (!(dp.flags[k] & cf::active)) continue;
    const auto a = static_cast<std::size_t>(dp.a[k]), b = static_cast<std::size_t>(dp.b[k]);
    const double R = p_.radius[a] + p_.radius[b];
    row(dp, k, R - centre_distance(p_.x[b] - p_.x[a], p_.y[b] - p_.y[a]), R);
  }
  for (std::size_t k = 0; k < wp.size(); ++k) {
    if (!(wp.flags[k] & cf::active)) continue;
    const auto a = static_cast<std::size_t>(wp.a[k]);
    const Wall& w = walls_[static_cast<std::size_t>(wp.b[k])];
    row(wp, k, p_.radius[a] - w.signed_distance(p_.x[a], p_.y[a]), 2.0 * p_.radius[a]);
  }
  if (normal) *normal = en;
  if (shear) *shear = es;
  return en + es;
}

Engine::ContactView Engine::contact_view(ContactPreview& tmp) const {
  if (!neighbours_dirty_ && !loads_stale_) return {&disk_pairs_, &wall_pairs_, &out_};
  // The state was built or edited and not evaluated yet (before the first step, or after
  // add_disk, set_position, ...): evaluate the contacts of the present state on copies, exactly as
  // the next step() will (same merge, same law at fixed time), leaving the engine untouched.
  if (neighbours_dirty_) {
    CellList cells;
    std::vector<std::uint64_t> cand;
    BrokenRegistry discard;  // merge_pairs records dropped broken pairs; the engine's registry stays as it is
    cells.disk_candidates(p_, skin(), workers_.get(), cand);
    merge_pairs(disk_pairs_, cand, p_.motion, true, tmp.disk, discard);
    cells.wall_candidates(p_, walls_, skin(), workers_.get(), cand);
    merge_pairs(wall_pairs_, cand, p_.motion, false, tmp.wall, discard);
  } else {
    tmp.disk = disk_pairs_;
    tmp.wall = wall_pairs_;
  }
  tmp.out.resize(tmp.disk.size() + tmp.wall.size());
  PairPassSettings ps;
  ps.dt = current_dt_;
  ps.advance = false;
  ps.dashpot = law_.two_zeta > 0.0;
  ps.overlap_limit = opt_.divergence.max_overlap_ratio;
  ps.workers = workers_.get();
  std::vector<PairPassResult> scratch;
  KickOnlyBlocks kicks;
  disk_pair_forces(p_, tmp.disk, law_, ps, tmp.out, scratch, kicks);
  wall_pair_forces(p_, walls_, tmp.wall, law_, ps, tmp.out, tmp.disk.size(), scratch, kicks);
  return {&tmp.disk, &tmp.wall, &tmp.out};
}

Energies Engine::energies() const {
  ContactPreview tmp;
  const ContactView v = contact_view(tmp);
  Energies e = acc_;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!p_.is_free(i)) continue;
    e.kinetic_translational += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);  // m v^2/2
    e.kinetic_rotational += 0.5 * p_.inertia[i] * p_.omega[i] * p_.omega[i];                    // I w^2/2
  }
  elastic_energy(v, &e.elastic_normal, &e.elastic_shear);
  if (energy_stale_) e.reference = e.kinetic() + e.elastic() + e.dissipated() + e.removed - e.work();
  e.balance_residual = e.kinetic() + e.elastic() + e.dissipated() + e.removed - e.work() - e.reference;
  e.n_contacts = count_rows(v, cf::active);
  e.n_bonds = count_rows(v, cf::bonded);
  e.bonds_broken_tensile = broken_tensile_;
  e.bonds_broken_shear = broken_shear_;
  e.step = steps_;
  e.time = time_;
  return e;
}

std::vector<ContactInfo> Engine::contacts() const {
  ContactPreview tmp;
  const ContactView view = contact_view(tmp);
  const PairTable& dp = *view.disk;
  const PairTable& wp = *view.wall;
  const ContactOutputs& out = *view.out;
  std::vector<ContactInfo> v;
  const std::size_t nd = dp.size();
  for (std::size_t k = 0; k < nd; ++k) {
    if (!(dp.flags[k] & cf::active)) continue;
    const auto a = static_cast<std::size_t>(dp.a[k]), b = static_cast<std::size_t>(dp.b[k]);
    ContactInfo c;
    c.i = dp.a[k];
    c.j = dp.b[k];
    const double dx = p_.x[b] - p_.x[a], dy = p_.y[b] - p_.y[a], dist = centre_distance(dx, dy);
    c.nx = dist > 0.0 ? dx / dist : 1.0;
    c.ny = dist > 0.0 ? dy / dist : 0.0;
    c.overlap = p_.radius[a] + p_.radius[b] - dist;
    const double lever = p_.radius[a] - 0.5 * c.overlap;  // middle of the overlap
    c.px = p_.x[a] + lever * c.nx;
    c.py = p_.y[a] + lever * c.ny;
    c.fn = -(out.on_a(k).fx * c.nx + out.on_a(k).fy * c.ny);  // force on i = -Fn n + Fs t
    c.fs = out.on_a(k).fs;
    c.bonded = dp.flags[k] & cf::bonded;
    c.bond_broken = dp.flags[k] & cf::broken;
    v.push_back(c);
  }
  for (std::size_t k = 0; k < wp.size(); ++k) {
    if (!(wp.flags[k] & cf::active)) continue;
    const auto a = static_cast<std::size_t>(wp.a[k]);
    const Wall& w = walls_[static_cast<std::size_t>(wp.b[k])];
    ContactInfo c;
    c.i = wp.a[k];
    c.wall = wp.b[k];
    c.nx = -w.nx;
    c.ny = -w.ny;
    c.overlap = p_.radius[a] - w.signed_distance(p_.x[a], p_.y[a]);
    const double lever = p_.radius[a] - 0.5 * c.overlap;
    c.px = p_.x[a] + lever * c.nx;
    c.py = p_.y[a] + lever * c.ny;
    c.fn = -(out.on_a(nd + k).fx * c.nx + out.on_a(nd + k).fy * c.ny);
    c.fs = out.on_a(nd + k).fs;
    c.bonded = wp.flags[k] & cf::bonded;
    c.bond_broken = wp.flags[k] & cf::broken;
    v.push_back(c);
  }
  return v;
}

std::size_t Engine::count_rows(const ContactView& v, std::uint8_t flag) {
  std::size_t n = 0;
  for (auto f : v.disk->flags) n += (f & flag) ? 1 : 0;
  for (auto f : v.wall->flags) n += (f & flag) ? 1 : 0;
  return n;
}

std::size_t Engine::n_contacts() const {
  ContactPreview tmp;
  return count_rows(contact_view(tmp), cf::active);
}

std::size_t Engine::n_bonds() const {
  ContactPreview tmp;
  return count_rows(contact_view(tmp), cf::bonded);
}

std::vector<int> Engine::bond_counts() const {
  ContactPreview tmp;
  const ContactView v = contact_view(tmp);
  std::vector<int> c(p_.size(), 0);
  for (std::size_t k = 0; k < v.disk->size(); ++k)
    if (v.disk->flags[k] & cf::bonded) {
      ++c[static_cast<std::size_t>(v.disk->a[k])];
      ++c[static_cast<std::size_t>(v.disk->b[k])];
    }
  for (std::size_t k = 0; k < v.wall->size(); ++k)
    if (v.wall->flags[k] & cf::bonded) ++c[static_cast<std::size_t>(v.wall->a[k])];
  return c;
}

}  // namespace lbde::dem
