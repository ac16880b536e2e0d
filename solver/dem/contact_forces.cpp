#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "dem/parallel.hpp"

namespace lbde::dem {

namespace cf = contact_flags;

void PairPassResult::add(const PairPassResult& o) {
  tally.add(o.tally);
  if (o.overlap_row >= 0 && (overlap_row < 0 || o.overlap_ratio > overlap_ratio)) {  // deepest; first on ties
    overlap_row = o.overlap_row;
    overlap_ratio = o.overlap_ratio;
  }
  if (nonfinite_row < 0) nonfinite_row = o.nonfinite_row;
  any_break = any_break || o.any_break;
  kick_only += o.kick_only;
}

namespace {
PairPassResult combine(std::vector<PairPassResult>& blocks) {
  PairPassResult r;
  for (const auto& b : blocks) r.add(b);  // serial, in block order: deterministic
  return r;
}

void prepare_kicks(KickOnlyBlocks& kicks, std::size_t blocks) {
  if (kicks.size() < blocks) kicks.resize(blocks);  // keeps the capacity of the lists: no allocation per step
  for (auto& k : kicks) k.clear();
}
}  // namespace

PairPassResult disk_pair_forces(const Particles& p, PairTable& t, const LawConstants& L,
                                const PairPassSettings& s, ContactOutputs& out,
                                std::vector<PairPassResult>& scratch, KickOnlyBlocks& kicks) {
  const std::size_t n = t.size();
  scratch.assign(detail::block_count(n), PairPassResult{});
  prepare_kicks(kicks, detail::block_count(n));
  std::vector<KickOnly>* const kick_lists = kicks.data();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict w = p.omega.data();
  const double* __restrict r = p.radius.data();
  // dashpot velocities: the predicted v(n+1) when advancing, the present ones at fixed time
  // (read only, so the aliasing of vx and pvx at fixed time is harmless)
  const double* __restrict pvx = s.advance ? p.pred_vx.data() : p.vx.data();
  const double* __restrict pvy = s.advance ? p.pred_vy.data() : p.vy.data();
  const double* __restrict im = p.inv_mass.data();
  const std::int32_t* __restrict ta = t.a.data();
  const std::int32_t* __restrict tb = t.b.data();
  double* __restrict tfs = t.fs.data();
  double* __restrict td0 = t.delta0.data();
  std::uint8_t* __restrict tfl = t.flags.data();
  SlotForce* __restrict of = out.f.data();
  PairPassResult* const results = scratch.data();
  const LawConstants law = L;
  const PairPassSettings set = s;
  detail::for_blocks(n, s.workers, [=](std::size_t blk, std::size_t begin, std::size_t end) {
    PairPassResult res;
    for (std::size_t k = begin; k < end; ++k) {
      std::uint8_t fl = tfl[k];
      const auto i = static_cast<std::size_t>(ta[k]);
      const auto j = static_cast<std::size_t>(tb[k]);
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double ri = r[i], rj = r[j], R = ri + rj;
      const double d2 = dx * dx + dy * dy;
      if (!(fl & cf::bonded) && !(d2 < R * R)) {  // no bond and no overlap: no contact (paper 2.1)
        if (fl & cf::active) {
          tfs[k] = 0.0;
          tfl[k] = static_cast<std::uint8_t>(fl & ~cf::active);
          const double dist = set.advance && set.dashpot ? std::sqrt(d2) : 0.0, ims = im[i] + im[j];
          if (dist > 0.0 && std::isfinite(dist) && ims > 0.0) {  // the contact ended in this step (dashpot on)
            const double nx = dx / dist, ny = dy / dist;
            // overlap at the start of the step: x(n) = x(n+1) - v(n+1/2) dt (this step's drift)
            const double dx0 = dx - (vx[j] - vx[i]) * set.dt, dy0 = dy - (vy[j] - vy[i]) * set.dt;
            const double factor = dashpot_transition_factor(R - std::sqrt(dx0 * dx0 + dy0 * dy0), R - dist);
            const double approach = -((pvx[j] - pvx[i]) * nx + (pvy[j] - pvy[i]) * ny);  // d(delta)/dt = -(v_j - v_i).n
            const double fk = dashpot_transition_force(law.two_zeta, law.kn_over_d * R, approach, 1.0 / ims, factor,
                                                       set.dt, res.tally);  // m* = m_i m_j / (m_i + m_j), kn = (kn/d) d
            if (fk != 0.0) {
              kick_lists[blk].push_back(KickOnly{static_cast<std::int32_t>(k), -fk * nx, -fk * ny});  // on i: -Fn n
              ++res.kick_only;
            }
          }
        }
        of[k] = SlotForce{};
        continue;
      }
      const double dist = std::sqrt(d2);
      if (!(dist > 0.0) || !std::isfinite(dist)) {  // coincident centres: no normal direction
        if (res.nonfinite_row < 0) res.nonfinite_row = static_cast<std::int64_t>(k);
        of[k] = SlotForce{};
        continue;
      }
      const double inv = 1.0 / dist;
      const double nx = dx * inv, ny = dy * inv;  // unit normal from i to j
      const double tx = -ny, ty = nx;             // tangent: n rotated by +90 degrees
      const double delta = R - dist;              // overlap delta_n = r_i + r_j - |x_j - x_i|
      // Relative velocity of j's contact point w.r.t. i's, tangential part:
      // (v_j - v_i).t - (r_i omega_i + r_j omega_j) (Cundall & Strack 1979, 2D)
      const double vt = (vx[j] - vx[i]) * tx + (vy[j] - vy[i]) * ty - (ri * w[i] + rj * w[j]);
      double approach = 0.0, m_eff = 0.0;
      if (set.dashpot) {
        approach = -((pvx[j] - pvx[i]) * nx + (pvy[j] - pvy[i]) * ny);  // d(delta)/dt = -(v_j - v_i).n
        const double ims = im[i] + im[j];
        m_eff = ims > 0.0 ? 1.0 / ims : 0.0;  // m* = m_i m_j / (m_i + m_j); m_i if j is driven
      }
      const bool onset = set.advance && set.dashpot && !(fl & (cf::active | cf::bonded));  // contact started in this step
      const double fn = apply_contact_law(law, delta, R, vt, approach, m_eff, set.dt, set.advance, tfs[k],
                                          td0[k], fl, res.tally);
      if (onset) {
        const double dx0 = dx - (vx[j] - vx[i]) * set.dt, dy0 = dy - (vy[j] - vy[i]) * set.dt;  // x(n) = x(n+1) - v(n+1/2) dt
        const double factor = dashpot_transition_factor(R - std::sqrt(dx0 * dx0 + dy0 * dy0), delta);
        const double fk = dashpot_transition_force(law.two_zeta, law.kn_over_d * R, approach, m_eff, factor, set.dt,
                                                   res.tally);  // kn = (kn/d) d
        if (fk != 0.0) {
          kick_lists[blk].push_back(KickOnly{static_cast<std::int32_t>(k), -fk * nx, -fk * ny});
          ++res.kick_only;
        }
      }
      const double fs = tfs[k];
      const double fx = -fn * nx + fs * tx, fy = -fn * ny + fs * ty;  // force on i: -Fn n + Fs t
      if (!std::isfinite(fx + fy) && res.nonfinite_row < 0) res.nonfinite_row = static_cast<std::int64_t>(k);
      if (delta > set.overlap_limit * std::min(ri, rj) && delta / std::min(ri, rj) > res.overlap_ratio) {
        res.overlap_row = static_cast<std::int64_t>(k);  // the deepest contact beyond the limit
        res.overlap_ratio = delta / std::min(ri, rj);
      }
      if (fl & cf::broke_now) res.any_break = true;
      tfl[k] = fl;
      of[k] = SlotForce{fx, fy, fs};  // force on i; j gets exactly -(fx, fy) in the gather
    }
    results[blk] = res;
  });
  return combine(scratch);
}

PairPassResult wall_pair_forces(const Particles& p, const std::vector<Wall>& walls, PairTable& t,
                                const LawConstants& L, const PairPassSettings& s, ContactOutputs& out,
                                std::size_t slot0, std::vector<PairPassResult>& scratch, KickOnlyBlocks& kicks) {
  const std::size_t n = t.size();
  scratch.assign(detail::block_count(n), PairPassResult{});
  prepare_kicks(kicks, detail::block_count(n));
  const std::vector<double>& pvx = s.advance ? p.pred_vx : p.vx;  // dashpot velocities, as the disk pass
  const std::vector<double>& pvy = s.advance ? p.pred_vy : p.vy;
  detail::for_blocks(n, s.workers, [&](std::size_t blk, std::size_t begin, std::size_t end) {
    PairPassResult res;
    for (std::size_t k = begin; k < end; ++k) {
      std::uint8_t fl = t.flags[k];
      const auto i = static_cast<std::size_t>(t.a[k]);
      const Wall& W = walls[static_cast<std::size_t>(t.b[k])];
      const double ri = p.radius[i];
      const double delta = ri - W.signed_distance(p.x[i], p.y[i]);  // overlap with the wall line: r - s
      const std::size_t slot = slot0 + k;
      const double nx = -W.nx, ny = -W.ny;  // normal from the disk to the wall
      // Kick-only dashpot force of a step in which the contact started or ended. The disk and the
      // wall drifted by v(n+1/2) dt and v_w dt: delta(n) = delta(n+1) + (v_i - v_w).n_w dt.
      auto transition = [&](double approach) {
        const double factor =
            dashpot_transition_factor(delta + ((p.vx[i] - W.vx) * W.nx + (p.vy[i] - W.vy) * W.ny) * s.dt, delta);
        const double fk = dashpot_transition_force(L.two_zeta, L.kn_over_d * 2.0 * ri, approach,
                                                   1.0 / p.inv_mass[i], factor, s.dt, res.tally);  // m* = m_i, kn = (kn/d) 2 r
        if (fk != 0.0) {
          kicks[blk].push_back(KickOnly{static_cast<std::int32_t>(k), -fk * nx, -fk * ny});
          ++res.kick_only;
        }
      };
      if (!(fl & cf::bonded) && !(delta > 0.0)) {
        if (fl & cf::active) {
          t.fs[k] = 0.0;
          t.flags[k] = static_cast<std::uint8_t>(fl & ~cf::active);
          if (s.advance && s.dashpot && p.inv_mass[i] > 0.0)  // the contact ended in this step
            transition(-((W.vx - pvx[i]) * nx + (W.vy - pvy[i]) * ny));
        }
        out.f[slot] = SlotForce{};
        continue;
      }
      const double tx = -ny, ty = nx;
      // Wall contact point moves with the wall: vt = (v_w - v_i).t - r_i omega_i
      const double vt = (W.vx - p.vx[i]) * tx + (W.vy - p.vy[i]) * ty - ri * p.omega[i];
      double approach = 0.0, m_eff = 0.0;
      if (s.dashpot) {
        approach = -((W.vx - pvx[i]) * nx + (W.vy - pvy[i]) * ny);
        m_eff = p.inv_mass[i] > 0.0 ? 1.0 / p.inv_mass[i] : 0.0;  // m* = m_i for a wall
      }
      // wall contact: d = 2 r_i for the stiffness and cohesion scaling
      const bool onset = s.advance && s.dashpot && m_eff > 0.0 && !(fl & (cf::active | cf::bonded));
      const double fn = apply_contact_law(L, delta, 2.0 * ri, vt, approach, m_eff, s.dt, s.advance, t.fs[k],
                                          t.delta0[k], fl, res.tally);
      if (onset) transition(approach);  // the contact started in this step
      const double fs = t.fs[k];
      const double fx = -fn * nx + fs * tx, fy = -fn * ny + fs * ty;
      if (!std::isfinite(fx + fy) && res.nonfinite_row < 0) res.nonfinite_row = static_cast<std::int64_t>(k);
      if (delta > s.overlap_limit * ri && delta / ri > res.overlap_ratio) {
        res.overlap_row = static_cast<std::int64_t>(k);  // the deepest contact beyond the limit
        res.overlap_ratio = delta / ri;
      }
      if (fl & cf::broke_now) res.any_break = true;
      t.flags[k] = fl;
      out.f[slot] = SlotForce{fx, fy, fs};
    }
    scratch[blk] = res;
  });
  return combine(scratch);
}

}  // namespace lbde::dem
