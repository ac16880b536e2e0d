#include "coupling/particle_boundary.hpp"

#include "coupling/curved_link.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <omp.h>

namespace lbde::coupling {

using lb::D2Q9;

namespace {
constexpr std::size_t kMinLinksForThreads = 4096;  // below, a thread team costs more than it saves
// e_k and -2 (3 w_k) as doubles (D2Q9), for the link loop: -2 alpha_k = (-6 w_k) rho, the factor of
// the moving-wall term (paper eq. 6), with the same bits as -2 (3 w_k rho) (scaling by 2 is exact).
constexpr std::array<double, D2Q9::Q> kEx{0, 1, 0, -1, 0, 1, -1, -1, 1};
constexpr std::array<double, D2Q9::Q> kEy{0, 0, 1, 0, -1, 1, 1, -1, -1};
constexpr double k3w(int k) { return 3.0 * D2Q9::w[std::size_t(k)]; }
constexpr std::array<double, D2Q9::Q> kMinus2x3w{-2.0 * k3w(0), -2.0 * k3w(1), -2.0 * k3w(2),
                                                 -2.0 * k3w(3), -2.0 * k3w(4), -2.0 * k3w(5),
                                                 -2.0 * k3w(6), -2.0 * k3w(7), -2.0 * k3w(8)};
static_assert(kEx[5] == D2Q9::ex[5] && kEy[8] == D2Q9::ey[8] && kEx[6] == D2Q9::ex[6] && kEy[4] == D2Q9::ey[4]);
}  // namespace

double link_wall_fraction(const DiskGeometry& g, std::size_t d, int i, int j, int k) {
  // the FB node outside the disk: the smaller root (curved_link.hpp)
  return circle_link_fraction(i - g.x[d], j - g.y[d], D2Q9::ex[k], D2Q9::ey[k], g.r[d], FluidSide::outside);
}

std::string ParticleBoundary::describe() const {
  return scheme_ == BounceBack::bouzidi ? "moving disks: Bouzidi-Firdaouss-Lallemand interpolated bounce-back"
                                        : "moving disks: Ladd modified bounce-back";
}

void ParticleBoundary::scan_disk(const lb::Lattice& lat, std::size_t d) {
  auto& out = per_disk_[d];
  auto& nodes = nodes_[d];
  auto& hot = hot_[d];
  auto& rows = link_rows_[d];
  out.clear();
  nodes.clear();
  hot.clear();
  rows.clear();
  q_[d].clear();
  const SolidMap::Box& b = map_.box(d);
  if (b.i0 > b.i1 || b.j0 > b.j1) return;
  const int nx = lat.nx(), ny = lat.ny();
  // FB nodes lie within one node of the disk's box.
  for (int j = std::max(0, b.j0 - 1); j <= std::min(ny - 1, b.j1 + 1); ++j)
    for (int i = std::max(0, b.i0 - 1); i <= std::min(nx - 1, b.i1 + 1); ++i) {
      if (map_.solid(i, j)) continue;
      for (int k = 1; k < D2Q9::Q; ++k) {
        const int si = i + D2Q9::ex[k], sj = j + D2Q9::ey[k];
        if (si < 0 || sj < 0 || si >= nx || sj >= ny) continue;
        if (map_.owner(si, sj) != std::int32_t(d)) continue;
        // q < 1/2 interpolates with the second fluid node x_FB - e_k (Bouzidi et al. 2001, linear
        // scheme); when that node is solid or off the lattice the link falls back to simple bounce-back.
        const int fi = i - D2Q9::ex[k], fj = j - D2Q9::ey[k];
        const bool second = fi >= 0 && fj >= 0 && fi < nx && fj < ny && !map_.solid(fi, fj);
        const std::size_t p = lat.index(i, j);
        if (nodes.empty() || nodes.back() != p) nodes.push_back(p);
        if (rows.empty() || rows.back() != j) rows.push_back(j);  // links come row by row
        out.push_back({p, i, j, k, std::int32_t(d), 0.5, false, second, std::uint32_t(nodes.size() - 1)});
        const std::size_t n = lat.padded_size();
        const std::size_t a = std::size_t(D2Q9::opp[k]) * n + p, b = std::size_t(k) * n + p + lat.shift(k);
        hot.push_back({std::uint32_t(a), std::uint32_t(b), std::uint32_t(nodes.size() - 1), std::uint8_t(k), 0,
                       i + 0.5 * D2Q9::ex[k], j + 0.5 * D2Q9::ey[k]});
      }
    }
}

void ParticleBoundary::rebuild_links(const lb::Lattice& lat, const std::vector<NodeChange>& changes) {
  const std::size_t nd = disks_.size();
  const int nx = lat.nx(), ny = lat.ny();
  // The link loop addresses populations with 32-bit slots (HotLink).
  if (double(lb::D2Q9::Q) * double(lat.padded_size()) >= 4294967296.0)
    throw std::invalid_argument("disk links: lattice of " + std::to_string(lat.padded_size()) +
                                " padded nodes is too large (9 x nodes must stay below 2^32)");
  if (per_disk_.size() != nd) {
    per_disk_.assign(nd, {});
    nodes_.assign(nd, {});
    hot_.assign(nd, {});
    link_rows_.assign(nd, {});
    q_.assign(nd, {});
    for (std::size_t d = 0; d < nd; ++d) scan_disk(lat, d);
  } else {
    affected_.assign(nd, 0);
    for (const NodeChange& c : changes) {
      if (c.before >= 0) affected_[std::size_t(c.before)] = 1;
      if (c.after >= 0) affected_[std::size_t(c.after)] = 1;
      for (int j = std::max(0, c.j - 2); j <= std::min(ny - 1, c.j + 2); ++j)
        for (int i = std::max(0, c.i - 2); i <= std::min(nx - 1, c.i + 2); ++i)
          if (const std::int32_t o = map_.owner(i, j); o >= 0) affected_[std::size_t(o)] = 1;
    }
    for (std::size_t d = 0; d < nd; ++d)
      if (affected_[d]) scan_disk(lat, d);
  }
  nlinks_ = 0;
  fallbacks_ = 0;
  n_ = lat.padded_size();
  for (int k = 0; k < D2Q9::Q; ++k) {
    shift_[k] = lat.shift(k);
    fb_of_a_[k] = std::size_t(D2Q9::opp[k]) * n_;  // HotLink::a - this = the FB node's padded index
  }
  node_offset_.assign(per_disk_.size() + 1, 0);
  for (std::size_t d = 0; d < per_disk_.size(); ++d) {
    nlinks_ += per_disk_[d].size();
    node_offset_[d + 1] = node_offset_[d] + nodes_[d].size();
  }
  rho_.resize(node_offset_.back());
  // Visit the disks row by row (box origin j0, then i0, then index): neighbouring disks share
  // cache lines of the populations, so a band of rows stays in cache while its disks' links run.
  // Each disk's sums are its own, over its links in their fixed order: the visiting order and
  // the threads change no bit.
  order_.resize(per_disk_.size());
  for (std::size_t d = 0; d < order_.size(); ++d) order_[d] = std::uint32_t(d);
  std::sort(order_.begin(), order_.end(), [this](std::uint32_t a, std::uint32_t b) {
    const SolidMap::Box &ba = map_.box(a), &bb = map_.box(b);
    return ba.j0 != bb.j0 ? ba.j0 < bb.j0 : ba.i0 != bb.i0 ? ba.i0 < bb.i0 : a < b;
  });
  // Each disk with links under the last row of its FB nodes, for the row-fused form; a counting
  // sort by row, within a row in disk order.
  const auto each_last_row = [this](auto&& f) {  // f(disk, row)
    for (std::size_t d = 0; d < link_rows_.size(); ++d)
      if (!link_rows_[d].empty()) f(d, std::size_t(link_rows_[d].back()));
  };
  row_start_.assign(std::size_t(ny) + 2, 0);
  each_last_row([this](std::size_t, std::size_t j) { ++row_start_[j + 2]; });
  for (std::size_t j = 2; j < row_start_.size(); ++j) row_start_[j] += row_start_[j - 1];
  row_disks_.resize(row_start_.back());
  each_last_row([this](std::size_t d, std::size_t j) { row_disks_[row_start_[j + 1]++] = std::uint32_t(d); });
  row_start_.pop_back();  // row j's disks now start at row_start_[j]
  handed_.assign(std::size_t(ny), epoch_);
  ran_.assign(per_disk_.size(), epoch_);
  if (scheme_ != BounceBack::bouzidi) return;
  for (std::size_t d = 0; d < per_disk_.size(); ++d) {
    q_[d].resize(per_disk_[d].size());
    for (std::size_t l = 0; l < per_disk_[d].size(); ++l) {
      BoundaryLink& L = per_disk_[d][l];
      L.q = link_wall_fraction(disks_, std::size_t(L.disk), L.i, L.j, L.k);
      L.interpolated = L.q >= 0.5 || L.second_fluid;
      if (!L.interpolated) {
        L.q = 0.5;
        ++fallbacks_;
      }
      HotLink& H = hot_[d][l];
      H.interpolated = L.interpolated;
      H.wx = L.i + L.q * D2Q9::ex[L.k];
      H.wy = L.j + L.q * D2Q9::ey[L.k];
      q_[d][l] = L.q;
    }
  }
}

std::vector<BoundaryLink> ParticleBoundary::links() const {
  std::vector<BoundaryLink> all;
  all.reserve(nlinks_);
  for (const auto& v : per_disk_) all.insert(all.end(), v.begin(), v.end());
  return all;
}

void ParticleBoundary::apply(const lb::Lattice&, double* fn, double, double) { exchange<false>(fn); }

void ParticleBoundary::fill_ghosts(const lb::Lattice&, double* f, double, double) { exchange<true>(f); }

void ParticleBoundary::reset_sums() {
  const std::size_t nd = disks_.size();
  fx_.assign(nd, 0.0);
  fy_.assign(nd, 0.0);
  tq_.assign(nd, 0.0);
  mass_.assign(nd, 0.0);
}

void ParticleBoundary::sum_mass() {
  double mass = 0.0;
  for (std::size_t d = 0; d < mass_.size(); ++d) mass += mass_[d];  // disk order: deterministic
  link_mass_ = mass;
}

void ParticleBoundary::begin_rows(const lb::Lattice&) {
  reset_sums();
  ++epoch_;  // rows and disks marked with an older epoch are not handed over / not run this sweep
  if (epoch_ == 0) {  // wrapped: no stale mark may equal the new epoch
    std::fill(handed_.begin(), handed_.end(), 0u);
    std::fill(ran_.begin(), ran_.end(), 0u);
    epoch_ = 1;
  }
}

void ParticleBoundary::apply_rows(const lb::Lattice&, double* f, bool swapped, int j0, int j1) {
  swapped ? exchange_rows<true>(f, j0, j1) : exchange_rows<false>(f, j0, j1);
}

template <bool Swapped>
void ParticleBoundary::run_disk(std::size_t d, double* f) {
  mass_[d] = scheme_ == BounceBack::bouzidi ? exchange_disk<Swapped, true>(d, f) : exchange_disk<Swapped, false>(d, f);
}

template <bool Swapped>
void ParticleBoundary::exchange_rows(double* f, int j0, int j1) {
  if (row_start_.empty() || ran_.size() != per_disk_.size()) return;  // no links found yet
  const std::size_t nd = std::min(per_disk_.size(), disks_.size());
  const std::size_t rows = row_start_.size() - 1;
  // The first thread's time in the links, taken only around rows where a disk's links run.
  const bool timed = omp_get_thread_num() == 0;
  std::chrono::steady_clock::time_point t0{};
  bool ran = false;
  for (std::size_t j = std::size_t(j0); j < std::size_t(j1) && j < rows; ++j) {
    // Row j and the rows next to it are swept: publish it (release: the sweep's writes of those
    // rows are visible to whichever thread sees the mark).
    std::atomic_ref<std::uint32_t>(handed_[j]).store(epoch_, std::memory_order_release);
    // A disk whose last FB row this is runs now if its other FB rows were handed over already (the
    // common case: one thread hands its rows in increasing order); otherwise after the sweep
    // (finish_rows). Only this thread decides for it: no counter, no read-modify-write.
    for (std::size_t s = row_start_[j]; s < row_start_[j + 1]; ++s) {
      const std::size_t d = row_disks_[s];
      if (d >= nd) continue;
      bool ready = true;
      for (int r = link_rows_[d].front(); r < int(j) && ready; ++r)
        ready = std::atomic_ref<std::uint32_t>(handed_[std::size_t(r)]).load(std::memory_order_acquire) == epoch_;
      if (!ready) continue;
      if (timed && !ran) t0 = std::chrono::steady_clock::now();
      ran = true;
      run_disk<Swapped>(d, f);
      ran_[d] = epoch_;  // read after the sweep's barrier only
    }
  }
  if (timed && ran) apply_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ParticleBoundary::finish_rows(const lb::Lattice&, double* f, bool swapped) {
  // The disks whose FB rows were not all handed over when their last one was (rows next to another
  // thread's block): every row is swept now. Their links touch populations no other disk's do, so
  // running them later changes no bit.
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t nd = std::min(per_disk_.size(), disks_.size());
  for (std::size_t d = 0; d < nd && d < ran_.size(); ++d)
    if (!link_rows_[d].empty() && ran_[d] != epoch_) swapped ? run_disk<true>(d, f) : run_disk<false>(d, f);
  apply_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum_mass();
}

template <bool Swapped>
void ParticleBoundary::exchange(double* fn) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t nd = disks_.size();
  reset_sums();
  // Links are grouped by disk and a disk's links run on one thread in a fixed order, so every sum
  // is the same whatever the thread count. No link writes what another reads: each writes the
  // population entering its FB node from its solid node, and links read FB nodes' post-collision
  // populations and populations entering from fluid nodes.
  const long ndisks = long(std::min(per_disk_.size(), nd));
  const bool threaded = nlinks_ >= kMinLinksForThreads;
  const bool bouzidi = scheme_ == BounceBack::bouzidi;
#pragma omp parallel for schedule(static) if (threaded)
  for (long n = 0; n < long(order_.size()); ++n) {
    const std::size_t d = order_[std::size_t(n)];
    if (n + 1 < long(order_.size()) && long(order_[std::size_t(n) + 1]) < ndisks) {
      // the next disk's records into L2 while this disk's links run (their misses overlap)
      const auto& next = hot_[order_[std::size_t(n) + 1]];
      for (std::size_t l = 0; l < next.size(); l += 64 / sizeof(HotLink)) __builtin_prefetch(next.data() + l, 0, 2);
    }
    if (long(d) < ndisks)
      mass_[d] = bouzidi ? exchange_disk<Swapped, true>(d, fn) : exchange_disk<Swapped, false>(d, fn);
  }
  sum_mass();
  apply_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <bool Swapped, bool Interpolating>
double ParticleBoundary::exchange_disk(std::size_t d, double* fn) {
  const HotLink* links = hot_[d].data();
  const double* qs = q_[d].data();
  const std::vector<std::size_t>& nodes = nodes_[d];
  const std::size_t nl = hot_[d].size(), nn = nodes.size();
  double* rho = rho_.data() + node_offset_[d];
  // The disk's link records come from beyond the L2 cache (the sweep passed in between): ask for
  // all their lines at once, so that their misses overlap (and with pass 1, when it runs).
  for (std::size_t l = 0; l < nl; l += 64 / sizeof(HotLink)) __builtin_prefetch(links + l);
  // Pass 1 (without the fluid's density field): density of each FB node, the sum of its
  // post-collision populations f_m(x, t+) (after an even AA sweep in slot opp(m) of x, after a push
  // sweep at x + e_m: lb/layout.hpp). The links write only populations entering a node, never its
  // post-collision ones, so the sum holds for all its links. No branch and no node waits on
  // another: the sums of the disk's nodes overlap.
  if (!density_) {
    std::ptrdiff_t post[D2Q9::Q];
    for (int m = 0; m < D2Q9::Q; ++m)
      post[m] = Swapped ? std::ptrdiff_t(D2Q9::opp[m] * n_) : std::ptrdiff_t(m * n_) + shift_[m];
    for (std::size_t u = 0; u < nn; ++u) {
      const double* x = fn + nodes[u];
      double r = 0.0;
      for (int m = 0; m < D2Q9::Q; ++m) r += x[post[m]];
      rho[u] = r;
    }
  }
  // Pass 2: bounce-back and momentum exchange per link; the disk's sums in locals. rho_of(L) is
  // the FB node's density: from the fluid's density field or from pass 1 (one loop for each, so
  // that the choice is not made per link).
  const double xc = disks_.x[d], yc = disks_.y[d];
  const double vx = disks_.vx[d], vy = disks_.vy[d], om = disks_.omega[d];
  double mass = 0.0, sfx = 0.0, sfy = 0.0, stq = 0.0;
  const auto links_loop = [&](auto rho_of) {
    for (std::size_t l = 0; l < nl; ++l) {
      const HotLink& L = links[l];
      const int k = L.k;
      const double ex = kEx[k], ey = kEy[k];
      // f_k(x_FB, t+), the FB node's post-collision population towards the SB node, is read at
      // `in`; f_o(x_FB, t + dt), the population entering x_FB from the wall, is written at `out`.
      const std::size_t in = Swapped ? L.a : L.b, out = Swapped ? L.b : L.a;
      const double fk = fn[in];
      // Boundary velocity at the wall point x_FB + q e_k, V_b = v + omega x r (paper eq. 6; simple: q = 1/2).
      const double rx = L.wx - xc, ry = L.wy - yc;
      const double ubx = vx - om * ry, uby = vy + om * rx;  // DiskGeometry::surface_velocity
      const double eu = ex * ubx + ey * uby;
      // alpha_i = 3 w_i rho C^2 (paper, after eq. 6) with the FB node's density: the wall then imposes
      // the fluid velocity V_b whatever the local density (README.md: why not the reference density).
      const double moving = kMinus2x3w[k] * rho_of(L) * eu;  // moving-wall term -2 alpha V_b . e_i (paper eq. 6)
      // simple (paper eq. 6) or Bouzidi et al. (2001) with the moving-wall term (curved_link.hpp)
      const double fo = curved_bounce_back<Interpolating>(fn, in, out, shift_[k], L.interpolated,
                                                              Interpolating ? qs[l] : 0.5, fk, moving);
      fn[out] = fo;
      mass += fo - fk;  // f_k left the fluid into the SB node, f_o entered it
      // Momentum the fluid loses through the link: F = (f_k(t+) + f_o(t + dt)) e_k (Ladd 1994; Mei et
      // al. 2002); for simple bounce-back it equals 2 [f_k - alpha V_b . e_k] e_k (paper eq. 7).
      const double f = fk + fo;
      const double Fx = f * ex, Fy = f * ey;
      sfx += Fx;
      sfy += Fy;
      // T_sigma = r_c x F_sigma, r_c from the centre to the wall point of the link   (paper eq. 8)
      stq += rx * Fy - ry * Fx;
    }
  };
  if (wall_rho0_)  // coupling.wall_density = "rho0": alpha = 3 w_k rho0 C^2, rho0 = 1 in lattice units (Ladd 1994)
    links_loop([](const HotLink&) { return 1.0; });
  else if (density_)  // the FB node's padded index is a - opp(k) n (BoundaryLink::a)
    links_loop([this](const HotLink& L) { return density_[L.a - fb_of_a_[L.k]]; });
  else
    links_loop([rho](const HotLink& L) { return rho[L.node]; });
  fx_[d] = sfx;
  fy_[d] = sfy;
  tq_[d] = stq;
  return mass;
}

}  // namespace lbde::coupling
