#include "coupling/solid_map.hpp"

#include <algorithm>
#include <cmath>

namespace lbde::coupling {

SolidMap::Box SolidMap::box_of(const DiskGeometry& g, std::size_t d) const {
  Box b;
  if (!g.active[d]) return b;
  b.i0 = std::max(0, int(std::ceil(g.x[d] - g.r[d])));
  b.i1 = std::min(nx_ - 1, int(std::floor(g.x[d] + g.r[d])));
  b.j0 = std::max(0, int(std::ceil(g.y[d] - g.r[d])));
  b.j1 = std::min(ny_ - 1, int(std::floor(g.y[d] + g.r[d])));
  return b;
}

void SolidMap::touch(const Box& b) {
  for (int j = b.j0; j <= b.j1; ++j)
    for (int i = b.i0; i <= b.i1; ++i) {
      const std::size_t c = std::size_t(i) + std::size_t(nx_) * j;
      if (seen_[c]) continue;
      seen_[c] = 1;
      touched_.push_back(c);
      touched_before_.push_back(owner_[c]);
    }
}

void SolidMap::mark(const DiskGeometry& g, std::size_t d, bool only_touched) {
  // Node (i, j) is inside disk d when (i - x)^2 + (j - y)^2 < r^2 (paper 2.2: solid nodes). The
  // margin: the smallest |distance - r| over the nodes of the box grown by one node (the nodes
  // two or more beyond the box are more than one spacing outside the circle), at most 1; a move
  // below it takes no node across the circle.
  const Box& b = fresh_[d];
  const double x = g.x[d], y = g.y[d], r = g.r[d];
  double margin = 1.0;
  for (int j = std::max(0, b.j0 - 1); j <= std::min(ny_ - 1, b.j1 + 1); ++j)
    for (int i = std::max(0, b.i0 - 1); i <= std::min(nx_ - 1, b.i1 + 1); ++i) {
      const double dx = i - x, dy = j - y, d2 = dx * dx + dy * dy;
      margin = std::min(margin, std::abs(std::sqrt(d2) - r));
      if (i < b.i0 || i > b.i1 || j < b.j0 || j > b.j1) continue;
      const std::size_t c = std::size_t(i) + std::size_t(nx_) * j;
      if (only_touched && !seen_[c]) continue;
      auto& o = owner_[c];
      if (o < 0 && d2 < r * r) o = std::int32_t(d);
    }
  ref_x_[d] = x, ref_y_[d] = y, ref_r_[d] = r, ref_active_[d] = g.active[d];
  // less a rounding allowance far above that of the two inside tests compared
  margin_[d] = g.active[d] ? std::max(0.0, margin - 1e-9) : 0.0;
}

void SolidMap::full_update(const DiskGeometry& g) {
  for (std::size_t d = 0; d < g.size(); ++d) {
    touch(boxes_[d]);
    touch(fresh_[d]);
  }
  for (const std::size_t c : touched_) owner_[c] = -1;
  for (std::size_t d = 0; d < g.size(); ++d) mark(g, d, false);
}

void SolidMap::partial_update(const DiskGeometry& g) {
  // Clear the old and new boxes of the disks that moved; re-mark, in index order, every disk whose
  // box meets them, on the cleared nodes only (elsewhere no owner can change: no disk that covers
  // such a node moved, and no disk that moved covered it or covers it now).
  region_.clear();
  for (const std::size_t d : moved_) {
    touch(boxes_[d]);
    touch(fresh_[d]);
    region_.push_back(boxes_[d]);
    region_.push_back(fresh_[d]);
  }
  for (const std::size_t c : touched_) owner_[c] = -1;
  const auto meets = [](const Box& a, const Box& b) {
    return a.i0 <= b.i1 && b.i0 <= a.i1 && a.j0 <= b.j1 && b.j0 <= a.j1;
  };
  std::size_t next = 0;  // moved_ is in index order
  for (std::size_t d = 0; d < g.size(); ++d) {
    const bool moved = next < moved_.size() && moved_[next] == d;
    if (moved) {
      ++next;
      mark(g, d, true);
      continue;
    }
    const Box& b = fresh_[d];
    if (b.i0 > b.i1 || b.j0 > b.j1) continue;
    for (const Box& r : region_)
      if (meets(b, r)) {
        // same inside tests on the cleared nodes; its margin and reference stay those of its marking
        const double x = g.x[d], y = g.y[d], rr = g.r[d];
        for (int j = std::max(b.j0, r.j0); j <= std::min(b.j1, r.j1); ++j)
          for (int i = std::max(b.i0, r.i0); i <= std::min(b.i1, r.i1); ++i) {
            const std::size_t c = std::size_t(i) + std::size_t(nx_) * j;
            const double dx = i - x, dy = j - y;
            auto& o = owner_[c];
            if (o < 0 && dx * dx + dy * dy < rr * rr) o = std::int32_t(d);
          }
      }
  }
}

void SolidMap::collect_changes(std::vector<NodeChange>& changes) {
  for (std::size_t t = 0; t < touched_.size(); ++t) {
    const std::size_t c = touched_[t];
    seen_[c] = 0;
    if (owner_[c] != touched_before_[t])
      changes.push_back({int(c % std::size_t(nx_)), int(c / std::size_t(nx_)), touched_before_[t], owner_[c]});
  }
  // Row-major order, whatever the order of the disks.
  std::sort(changes.begin(), changes.end(),
            [](const NodeChange& a, const NodeChange& b) { return a.j != b.j ? a.j < b.j : a.i < b.i; });
}

void SolidMap::update(const DiskGeometry& g, std::vector<NodeChange>& changes) {
  changes.clear();
  const std::size_t n = g.size();
  const std::size_t before = margin_.size();
  boxes_.resize(n);
  fresh_.resize(n);
  ref_x_.resize(n), ref_y_.resize(n), ref_r_.resize(n), ref_active_.resize(n, 0);
  margin_.resize(n, 0.0);
  if (seen_.size() != owner_.size()) seen_.assign(owner_.size(), 0);
  touched_.clear();
  touched_before_.clear();
  moved_.clear();
  for (std::size_t d = 0; d < n; ++d) {
    fresh_[d] = box_of(g, d);
    const bool same_kind = d < before && ref_active_[d] == std::uint8_t(g.active[d]);
    const double shift = std::hypot(g.x[d] - ref_x_[d], g.y[d] - ref_y_[d]) + std::abs(g.r[d] - ref_r_[d]);
    // `!(shift < margin)`: a non-finite position counts as moved
    if (!incremental_ || !same_kind || !(shift < margin_[d]) || !g.active[d]) {
      if (g.active[d] || d >= before || ref_active_[d]) moved_.push_back(d);
    }
  }
  if (!incremental_ || 4 * moved_.size() > n)
    full_update(g);
  else if (!moved_.empty())
    partial_update(g);
  boxes_ = fresh_;
  collect_changes(changes);
}

}  // namespace lbde::coupling
