#include "dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "dem/damping.hpp"
#include "dem/parallel.hpp"

namespace lbde::dem {

namespace {
// Two doubles (two uint64) as one value: GCC/Clang vector extensions, one SSE2 register on x86-64,
// element-wise IEEE operations (the same bits as the two scalar operations) on every target.
using Lanes2 = double __attribute__((vector_size(16)));
using Bits2 = std::uint64_t __attribute__((vector_size(16)));
static_assert(offsetof(SlotForce, fy) == offsetof(SlotForce, fx) + sizeof(double));
}  // namespace

void DriftResult::add(const DriftResult& o) {
  work_boundary += o.work_boundary;
  dissipated_local += o.dissipated_local;
  max_speed2 = std::max(max_speed2, o.max_speed2);
}

void KickResult::add(const KickResult& o) {
  kinetic_translational += o.kinetic_translational;
  kinetic_rotational += o.kinetic_rotational;
  dissipated_local += o.dissipated_local;
  work_boundary += o.work_boundary;
  work_gravity += o.work_gravity;
  work_external += o.work_external;
  if (o.bad_particle >= 0 && (bad_particle < 0 || o.bad_ratio > bad_ratio)) {  // the worst disk; first on ties
    bad_particle = o.bad_particle;
    bad_quantity = o.bad_quantity;
    bad_value = o.bad_value;
    bad_ratio = o.bad_ratio;
  }
}

DriftResult drift(Particles& p, const DriftSettings& s, std::vector<DriftResult>& scratch) {
  const std::size_t n = p.size();
  scratch.assign(detail::block_count(n), DriftResult{});
  const double dt = s.dt, h = 0.5 * s.dt;
  const bool predict = s.predict, local_damping = s.local_damping;
  const std::uint8_t* __restrict motion = p.motion.data();
  const double* __restrict inv_m = p.inv_mass.data();
  const double* __restrict inv_I = p.inv_inertia.data();
  const double* __restrict fxa = p.fx.data();
  const double* __restrict fya = p.fy.data();
  const double* __restrict tqa = p.torque.data();
  const double* __restrict dfx = p.damp_fx.data();
  const double* __restrict dfy = p.damp_fy.data();
  const double* __restrict dtq = p.damp_torque.data();
  const double* __restrict ivx = p.imp_vx.data();
  const double* __restrict ivy = p.imp_vy.data();
  const double* __restrict iw = p.imp_omega.data();
  double* __restrict xa = p.x.data();
  double* __restrict ya = p.y.data();
  double* __restrict tha = p.theta.data();
  double* __restrict vxa = p.vx.data();
  double* __restrict vya = p.vy.data();
  double* __restrict wa = p.omega.data();
  double* __restrict pvx = p.pred_vx.data();
  double* __restrict pvy = p.pred_vy.data();
  DriftResult* const results = scratch.data();
  detail::for_blocks(n, s.workers, [=](std::size_t blk, std::size_t begin, std::size_t end) {
    double wb = 0.0, dl = 0.0, mv2 = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      const auto m = static_cast<Motion>(motion[i]);
      if (m == Motion::free) {
        const double im = inv_m[i], iI = inv_I[i];
        const double v0x = vxa[i], v0y = vya[i], w0 = wa[i];
        const double vx = v0x + fxa[i] * im * h;  // half kick: v(n+1/2) = v(n) + F(n)/m dt/2 (velocity Verlet)
        const double vy = v0y + fya[i] * im * h;
        const double w = w0 + tqa[i] * iI * h;    // same for rotation: omega += T/I dt/2
        if (local_damping)  // damping work over this half kick: dF . (v_before + v_after)/2 dt/2 (exact KE change)
          dl -= (dfx[i] * (v0x + vx) + dfy[i] * (v0y + vy) + dtq[i] * (w0 + w)) * 0.5 * h;
        vxa[i] = vx;
        vya[i] = vy;
        wa[i] = w;
        xa[i] += vx * dt;  // drift: x(n+1) = x(n) + v(n+1/2) dt
        ya[i] += vy * dt;
        tha[i] += w * dt;
        mv2 = std::max(mv2, vx * vx + vy * vy);
        if (predict) {
          pvx[i] = vx + fxa[i] * im * h;  // v(n+1) estimate = v(n) + a(n) dt (second-order dashpot velocity)
          pvy[i] = vy + fya[i] * im * h;
        }
      } else if (m == Motion::imposed) {
        const double vx = ivx[i], vy = ivy[i], w = iw[i];
        // driver work, first half of the trapezoid -(F(n) + F(n+1))/2 . v dt: the driver does the
        // opposite of the work the contacts do on it
        wb -= (fxa[i] * vx + fya[i] * vy + tqa[i] * w) * h;
        vxa[i] = vx;
        vya[i] = vy;
        wa[i] = w;
        xa[i] += vx * dt;
        ya[i] += vy * dt;
        tha[i] += w * dt;
        pvx[i] = vx;
        pvy[i] = vy;
        mv2 = std::max(mv2, vx * vx + vy * vy);
      }
    }
    DriftResult res;
    res.work_boundary = wb;
    res.dissipated_local = dl;
    res.max_speed2 = mv2;
    results[blk] = res;
  });
  DriftResult r;
  for (const auto& b : scratch) r.add(b);
  return r;
}

KickResult gather_and_kick(Particles& p, const Incidence& inc, const ContactOutputs& out, const KickSettings& s,
                           std::vector<KickResult>& scratch) {
  const std::size_t n = p.size();
  scratch.assign(detail::block_count(n), KickResult{});
  const double dt = s.dt, h = 0.5 * s.dt;
  const SlotForce* __restrict of = out.f.data();
  const std::int32_t* __restrict off = inc.offset.data();
  const std::int32_t* __restrict code = inc.code.data();
  const std::uint8_t* __restrict motion = p.motion.data();
  const double* __restrict radius = p.radius.data();
  const double* __restrict mass = p.mass.data();
  const double* __restrict inertia = p.inertia.data();
  const double* __restrict inv_m = p.inv_mass.data();
  const double* __restrict inv_I = p.inv_inertia.data();
  const double* __restrict efx = p.ext_fx.data();
  const double* __restrict efy = p.ext_fy.data();
  const double* __restrict etq = p.ext_torque.data();
  double* __restrict vxa = p.vx.data();
  double* __restrict vya = p.vy.data();
  double* __restrict wa = p.omega.data();
  double* __restrict fxa = p.fx.data();
  double* __restrict fya = p.fy.data();
  double* __restrict tqa = p.torque.data();
  double* __restrict dfxa = p.damp_fx.data();
  double* __restrict dfya = p.damp_fy.data();
  double* __restrict dtqa = p.damp_torque.data();
  const double gx = s.gx, gy = s.gy, alpha = s.alpha, disp_limit = s.disp_limit;
  const bool kick = s.kick;
  KickResult* const results = scratch.data();
  // pointers captured by value: keeps them in registers in the OpenMP-outlined loop
  detail::for_blocks(n, s.workers, [=](std::size_t blk, std::size_t begin, std::size_t end) {
    KickResult res;
    double ket = 0.0, ker = 0.0, dl = 0.0, wb = 0.0, wg = 0.0, we = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      const auto m = static_cast<Motion>(motion[i]);
      if (m == Motion::inactive) continue;
      // (fx, fy) as one pair of lanes: each lane adds in the same order as two scalar sums would
      Lanes2 fxy{0.0, 0.0};
      double fs = 0.0;
      for (std::int32_t q = off[i]; q < off[i + 1]; ++q) {  // fixed order: increasing slot
        const auto c = static_cast<std::uint32_t>(code[q]);  // row << 1 | column b, never negative
        const SlotForce& sf = of[c >> 1];
        Lanes2 f;
        std::memcpy(&f, reinterpret_cast<const char*>(&sf) + offsetof(SlotForce, fx), sizeof f);  // sf.fx, sf.fy
        // Newton's third law for column b: flip the sign bits (exact negation, no branch)
        const std::uint64_t flip = static_cast<std::uint64_t>(c & 1) << 63;
        fxy += reinterpret_cast<Lanes2>(reinterpret_cast<Bits2>(f) ^ Bits2{flip, flip});
        fs += sf.fs;
      }
      double fx = fxy[0], fy = fxy[1];
      double tq = radius[i] * fs;  // torque of the tangential forces: r_i Fs (same sign on both disks of a pair)
      if (m == Motion::free) {
        fx += efx[i] + mass[i] * gx;  // external load slot and gravity m g
        fy += efy[i] + mass[i] * gy;
        tq += etq[i];
        const double im = inv_m[i], iI = inv_I[i];
        const double vxh = vxa[i], vyh = vya[i], wh = wa[i];  // v(n+1/2)
        if (kick) {  // work over the drift x(n+1) - x(n) = v(n+1/2) dt, exact for loads constant over the step
          wg += mass[i] * (gx * vxh + gy * vyh) * dt;               // gravity: m g . dx
          we += (efx[i] * vxh + efy[i] * vyh + etq[i] * wh) * dt;  // external: F_ext . dx + T_ext dtheta
        }
        double dfx = fx, dfy = fy, dtq = tq;
        if (alpha > 0.0) {  // YADE NewtonIntegrator local damping, sign of v + a dt/2
          dfx = cundall_local_damping(fx, vxh + fx * im * h, alpha);
          dfy = cundall_local_damping(fy, vyh + fy * im * h, alpha);
          dtq = cundall_local_damping(tq, wh + tq * iI * h, alpha);
        }
        fxa[i] = dfx;
        fya[i] = dfy;
        tqa[i] = dtq;
        if (!kick) {
          dfxa[i] = dfx - fx;
          dfya[i] = dfy - fy;
          dtqa[i] = dtq - tq;
          continue;
        }
        const double vx = vxh + dfx * im * h;  // second half kick: v(n+1) = v(n+1/2) + F(n+1)/m dt/2
        const double vy = vyh + dfy * im * h;
        const double w = wh + dtq * iI * h;
        if (alpha > 0.0) {
          dfxa[i] = dfx - fx;
          dfya[i] = dfy - fy;
          dtqa[i] = dtq - tq;
          // damping work over this half kick: (F_damped - F) . (v(n+1/2) + v(n+1))/2 dt/2 (exact KE change)
          dl -= ((dfx - fx) * (vxh + vx) + (dfy - fy) * (vyh + vy) + (dtq - tq) * (wh + w)) * 0.5 * h;
        }
        vxa[i] = vx;
        vya[i] = vy;
        wa[i] = w;
        const double v2 = vx * vx + vy * vy;
        ket += 0.5 * mass[i] * v2;    // m v^2 / 2
        ker += 0.5 * inertia[i] * w * w;  // I omega^2 / 2
        // divergence: |v| dt <= f r and |omega| dt <= f; written so that NaN fails too
        const double lim = disp_limit * radius[i];
        if (!(v2 * dt * dt <= lim * lim) || !(std::abs(w) * dt <= disp_limit)) {
          // the worst disk of the block: largest step displacement / limit (non-finite first)
          const double r_lin = std::sqrt(v2) * dt / lim, r_ang = std::abs(w) * dt / disp_limit;
          const bool lin = std::isnan(r_lin) || !(std::isnan(r_ang) || r_ang > r_lin);  // the non-finite or larger one
          double ratio = lin ? r_lin : r_ang;
          if (!std::isfinite(ratio)) ratio = std::numeric_limits<double>::infinity();
          if (res.bad_particle < 0 || ratio > res.bad_ratio) {
            res.bad_particle = static_cast<std::int64_t>(i);
            res.bad_quantity = lin ? 1 : 2;
            res.bad_value = lin ? std::sqrt(v2) : w;
            res.bad_ratio = ratio;
          }
        }
      } else {
        fxa[i] = fx;  // contact load on a driven disk (its reaction, for output)
        fya[i] = fy;
        tqa[i] = tq;
        if (kick) wb -= (fx * vxa[i] + fy * vya[i] + tq * wa[i]) * h;  // second trapezoid half
      }
    }
    res.kinetic_translational = ket;
    res.kinetic_rotational = ker;
    res.dissipated_local = dl;
    res.work_boundary = wb;
    res.work_gravity = wg;
    res.work_external = we;
    results[blk] = res;
  });
  KickResult r;
  for (const auto& b : scratch) r.add(b);
  return r;
}

}  // namespace lbde::dem
