#include "coupling/particle_boundary.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <omp.h>

namespace lbde::coupling {

using lb::D2Q9;

namespace {
constexpr std::size_t kMinLinksForThreads = 4096;  // below, a thread team costs more than it saves
}  // namespace

double link_wall_fraction(const DiskGeometry& g, std::size_t d, int i, int j, int k) {
  // |d + q e|^2 = r^2 with d = x_FB - c: a q^2 + 2 b q + c0 = 0, a = |e|^2, b = d.e, c0 = |d|^2 - r^2.
  const double dx = i - g.x[d], dy = j - g.y[d];
  const double ex = D2Q9::ex[k], ey = D2Q9::ey[k];
  const double a = ex * ex + ey * ey, b = dx * ex + dy * ey, c0 = dx * dx + dy * dy - g.r[d] * g.r[d];
  const double disc = std::max(0.0, b * b - a * c0);
  // Smaller root (-b - sqrt(disc)) / a, written as c0 / (-b + sqrt(disc)) to avoid cancellation
  // (the FB node is outside, c0 >= 0, and the link points inwards, b < 0).
  const double den = -b + std::sqrt(disc);
  const double q = den > 0 ? c0 / den : 0.5;
  return std::clamp(q, 0.0, 1.0);
}

std::string ParticleBoundary::describe() const {
  return scheme_ == BounceBack::bouzidi ? "moving disks: Bouzidi-Firdaouss-Lallemand interpolated bounce-back"
                                        : "moving disks: Ladd modified bounce-back";
}

void ParticleBoundary::scan_disk(const lb::Lattice& lat, std::size_t d) {
  auto& out = per_disk_[d];
  auto& nodes = nodes_[d];
  auto& segs = segments_[d];
  out.clear();
  nodes.clear();
  segs.clear();
  const SolidMap::Box& b = map_.box(d);
  if (b.i0 > b.i1 || b.j0 > b.j1) return;
  const int nx = lat.nx(), ny = lat.ny();
  // FB nodes lie within one node of the disk's box.
  for (int j = std::max(0, b.j0 - 1); j <= std::min(ny - 1, b.j1 + 1); ++j) {
    const auto l0 = std::uint32_t(out.size()), n0 = std::uint32_t(nodes.size());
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
        out.push_back({p, i, j, k, std::int32_t(d), 0.5, false, second, std::uint32_t(nodes.size() - 1)});
      }
    }
    if (out.size() > l0) segs.push_back({j, l0, std::uint32_t(out.size()), n0, std::uint32_t(nodes.size())});
  }
}

void ParticleBoundary::rebuild_links(const lb::Lattice& lat, const std::vector<NodeChange>& changes) {
  const std::size_t nd = disks_.size();
  const int nx = lat.nx(), ny = lat.ny();
  if (per_disk_.size() != nd) {
    per_disk_.assign(nd, {});
    nodes_.assign(nd, {});
    segments_.assign(nd, {});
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
  node_offset_.assign(per_disk_.size() + 1, 0);
  link_offset_.assign(per_disk_.size() + 1, 0);
  for (std::size_t d = 0; d < per_disk_.size(); ++d) {
    nlinks_ += per_disk_[d].size();
    node_offset_[d + 1] = node_offset_[d] + nodes_[d].size();
    link_offset_[d + 1] = link_offset_[d] + per_disk_[d].size();
  }
  rho_.resize(node_offset_.back());
  link_f_.resize(nlinks_);
  link_t_.resize(nlinks_);
  link_m_.resize(nlinks_);
  // The segments by FB row (a counting sort; within a row in disk order), for the row-by-row
  // passes: a row's links then read and write only populations of the rows around it.
  row_start_.assign(std::size_t(ny) + 2, 0);
  for (const auto& segs : segments_)
    for (const RowSegment& g : segs) ++row_start_[std::size_t(g.j) + 2];
  for (std::size_t j = 2; j < row_start_.size(); ++j) row_start_[j] += row_start_[j - 1];
  row_segments_.resize(row_start_.back());
  for (std::size_t d = 0; d < segments_.size(); ++d)
    for (std::size_t g = 0; g < segments_[d].size(); ++g)
      row_segments_[row_start_[std::size_t(segments_[d][g].j) + 1]++] = {std::uint32_t(d), std::uint32_t(g)};
  row_start_.pop_back();  // now row j's segments start at row_start_[j]
  if (scheme_ != BounceBack::bouzidi) return;
  for (auto& v : per_disk_)
    for (BoundaryLink& L : v) {
      L.q = link_wall_fraction(disks_, std::size_t(L.disk), L.i, L.j, L.k);
      L.interpolated = L.q >= 0.5 || L.second_fluid;
      if (!L.interpolated) {
        L.q = 0.5;
        ++fallbacks_;
      }
    }
}

std::vector<BoundaryLink> ParticleBoundary::links() const {
  std::vector<BoundaryLink> all;
  all.reserve(nlinks_);
  for (const auto& v : per_disk_) all.insert(all.end(), v.begin(), v.end());
  return all;
}

void ParticleBoundary::apply(const lb::Lattice& lat, double* fn, double, double) {
  exchange(lat, fn, lb::StreamedLayout{lat.padded_size(), lat});
}

void ParticleBoundary::fill_ghosts(const lb::Lattice& lat, double* f, double, double) {
  exchange(lat, f, lb::SwappedLayout{lat.padded_size(), lat});
}

void ParticleBoundary::apply_rows(const lb::Lattice& lat, double* f, bool swapped, int j0, int j1) {
  const bool timed = omp_get_thread_num() == 0;
  const auto t0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  if (swapped)
    exchange_rows(f, lb::SwappedLayout{lat.padded_size(), lat}, j0, j1);
  else
    exchange_rows(f, lb::StreamedLayout{lat.padded_size(), lat}, j0, j1);
  if (timed) apply_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ParticleBoundary::finish_rows(const lb::Lattice&, double*, bool) {
  const auto t0 = std::chrono::steady_clock::now();
  sum_disks();
  apply_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class Layout>
void ParticleBoundary::exchange(const lb::Lattice& lat, double* fn, const Layout& at) {
  const auto t0 = std::chrono::steady_clock::now();
  // No link writes what another reads (each writes the population entering its FB node from its
  // solid node; links read FB nodes' post-collision populations and populations entering from
  // fluid nodes), and each link's terms have their own place: rows in any order, on any thread.
  const bool threaded = nlinks_ >= kMinLinksForThreads;
#pragma omp parallel for schedule(static) if (threaded)
  for (int j = 0; j < lat.ny(); ++j) exchange_rows(fn, at, j, j + 1);
  sum_disks();
  apply_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class Layout>
void ParticleBoundary::exchange_rows(double* f, const Layout& at, int j0, int j1) {
  if (row_start_.empty()) return;  // no links found yet
  const std::size_t nd = std::min(per_disk_.size(), disks_.size());
  const std::size_t rows = row_start_.size() - 1;
  for (std::size_t j = std::size_t(j0); j < std::size_t(j1) && j < rows; ++j)
    for (std::size_t s = row_start_[j]; s < row_start_[j + 1]; ++s) {
      const auto [d, g] = row_segments_[s];
      if (d < nd) exchange_segment(d, segments_[d][g], f, at);
    }
}

void ParticleBoundary::sum_disks() {
  // Each disk's sums over its links in their fixed order (box scan order), whatever the order in
  // which rows ran and the thread count: the same bits. Mass: over disks in disk order.
  const std::size_t nd = disks_.size();
  fx_.assign(nd, 0.0);
  fy_.assign(nd, 0.0);
  tq_.assign(nd, 0.0);
  double mass = 0.0;
  for (std::size_t d = 0; d < std::min(per_disk_.size(), nd); ++d) {
    const std::vector<BoundaryLink>& links = per_disk_[d];
    const double* lf = link_f_.data() + link_offset_[d];
    const double* lt = link_t_.data() + link_offset_[d];
    const double* lm = link_m_.data() + link_offset_[d];
    double sfx = 0.0, sfy = 0.0, stq = 0.0, m = 0.0;
    for (std::size_t l = 0; l < links.size(); ++l) {
      sfx += lf[l] * D2Q9::ex[links[l].k];
      sfy += lf[l] * D2Q9::ey[links[l].k];
      stq += lt[l];
      m += lm[l];
    }
    fx_[d] = sfx;
    fy_[d] = sfy;
    tq_[d] = stq;
    mass += m;
  }
  link_mass_ = mass;
}

template <class Layout>
void ParticleBoundary::exchange_segment(std::size_t d, const RowSegment& s, double* fn, const Layout& at) {
  // `at` finds a node's post-collision populations f_m(x, t+) (after a push sweep: at x + e_m; in
  // the AA swapped layout: in slot opp(m) of x) and the populations entering a node.
  const BoundaryLink* links = per_disk_[d].data();
  const std::size_t* nodes = nodes_[d].data();
  double* rho = rho_.data() + node_offset_[d];
  // Pass 1: density of each FB node, the sum of its post-collision populations (the links write
  // only populations entering a node, never its post-collision ones, so the sum holds for all its
  // links). No branch and no node waits on another: the sums of the nodes overlap.
  for (std::size_t u = s.n0; u < s.n1; ++u) {
    const std::size_t p = nodes[u];
    double r = 0.0;
    for (int m = 0; m < D2Q9::Q; ++m) r += fn[at.post(m, p)];
    rho[u] = r;
  }
  // Pass 2: bounce-back and momentum exchange per link; each link's terms to its own place.
  const double xc = disks_.x[d], yc = disks_.y[d];
  const double vx = disks_.vx[d], vy = disks_.vy[d], om = disks_.omega[d];
  double* lf = link_f_.data() + link_offset_[d];
  double* lt = link_t_.data() + link_offset_[d];
  double* lm = link_m_.data() + link_offset_[d];
  for (std::size_t l = s.l0; l < s.l1; ++l) {
    const BoundaryLink& L = links[l];
    const int k = L.k, o = D2Q9::opp[k];
    // f_k(x_FB, t+): the FB node's post-collision population towards the SB node.
    const double fk = fn[at.post(k, L.p)];
    // Boundary velocity at the wall point x_FB + q e_k, V_b = v + omega x r (paper eq. 6; simple: q = 1/2).
    const double q = L.q;
    const double rx = L.i + q * D2Q9::ex[k] - xc, ry = L.j + q * D2Q9::ey[k] - yc;
    const double ubx = vx - om * ry, uby = vy + om * rx;  // DiskGeometry::surface_velocity
    const double eu = D2Q9::ex[k] * ubx + D2Q9::ey[k] * uby;
    // alpha_i = 3 w_i rho C^2 (paper, after eq. 6) with the FB node's density: the wall then imposes
    // the fluid velocity V_b whatever the local density (README.md: why not the reference density).
    const double alpha = 3.0 * D2Q9::w[k] * rho[L.node];
    const double moving = -2.0 * alpha * eu;  // moving-wall term -2 alpha V_b . e_i (paper eq. 6)
    double fo;
    if (!L.interpolated) {
      // f_{-sigma i}(x_FB, t + dt) = f_{sigma i}(x_FB, t+) - 2 alpha V_b . e_i   (paper eq. 6)
      fo = fk + moving;
    } else if (q < 0.5) {
      // f_o(x_FB, t+1) = 2q f_k(x_FB, t+) + (1 - 2q) f_k(x_FB - e_k, t+) + moving term
      // (Bouzidi, Firdaouss & Lallemand 2001, linear, q < 1/2; moving-wall term: Lallemand & Luo 2003).
      // f_k(x_FB - e_k, t+) is the population k entering x_FB.
      fo = 2.0 * q * fk + (1.0 - 2.0 * q) * fn[at.entering(k, L.p)] + moving;
    } else {
      // f_o(x_FB, t+1) = [f_k(x_FB, t+) + (2q - 1) f_o(x_FB, t+) + moving term] / (2q)
      // (Bouzidi et al. 2001, linear, q >= 1/2; moving-wall term / 2q: Lallemand & Luo 2003).
      fo = (fk + (2.0 * q - 1.0) * fn[at.post(o, L.p)] + moving) / (2.0 * q);
    }
    fn[at.entering(o, L.p)] = fo;  // f_o(x_FB, t + dt), the population entering x_FB from the wall
    lm[l] = fo - fk;               // f_k left the fluid into the SB node, f_o entered it
    // Momentum the fluid loses through the link: F = (f_k(t+) + f_o(t + dt)) e_k (Ladd 1994; Mei et
    // al. 2002); for simple bounce-back it equals 2 [f_k - alpha V_b . e_k] e_k (paper eq. 7).
    const double f = fk + fo;
    const double Fx = f * D2Q9::ex[k], Fy = f * D2Q9::ey[k];
    lf[l] = f;
    // T_sigma = r_c x F_sigma, r_c from the centre to the wall point of the link   (paper eq. 8)
    lt[l] = rx * Fy - ry * Fx;
  }
}

}  // namespace lbde::coupling
