#include "dem/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/parallel.hpp"

namespace lbde::dem {

void CellList::build(const Particles& p, double min_cell) {
  const std::size_t n = p.size();
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  std::size_t n_active = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_active(i) || !std::isfinite(p.x[i]) || !std::isfinite(p.y[i])) continue;
    xmin = std::min(xmin, p.x[i]);
    xmax = std::max(xmax, p.x[i]);
    ymin = std::min(ymin, p.y[i]);
    ymax = std::max(ymax, p.y[i]);
    ++n_active;
  }
  if (n_active == 0) {
    xmin = ymin = 0.0;
    xmax = ymax = 0.0;
  }
  const double w = xmax - xmin, hgt = ymax - ymin;
  double h = min_cell > 0.0 ? min_cell : 1.0;
  // Cap the number of cells at ~4 per disk (a far outlier would otherwise blow up the grid):
  // larger cells stay correct, only the candidate scan gets longer.
  const double max_cells = std::max(64.0, 4.0 * static_cast<double>(n_active));
  while ((std::floor(w / h) + 1.0) * (std::floor(hgt / h) + 1.0) > max_cells) h *= 1.5;
  h_ = h;
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<int>(std::floor(w / h)) + 1;
  ny_ = static_cast<int>(std::floor(hgt / h)) + 1;
  const std::size_t nc = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cell_start_.assign(nc + 1, 0);
  cell_of_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_active(i) || !std::isfinite(p.x[i]) || !std::isfinite(p.y[i])) continue;
    const int cx = std::clamp(static_cast<int>((p.x[i] - x0_) / h_), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>((p.y[i] - y0_) / h_), 0, ny_ - 1);
    const int c = cy * nx_ + cx;
    cell_of_[i] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
  items_.resize(static_cast<std::size_t>(cell_start_[nc]));
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)  // counting sort: each cell lists its disks in increasing id
    if (cell_of_[i] >= 0) items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[i])]++)] = static_cast<std::int32_t>(i);
}

void CellList::concat(std::vector<std::uint64_t>& out) const {
  std::size_t total = 0;
  for (const auto& b : block_out_) total += b.size();
  out.clear();
  out.reserve(total);
  for (const auto& b : block_out_) out.insert(out.end(), b.begin(), b.end());
}

void CellList::disk_candidates(const Particles& p, double skin, detail::Workers* workers, std::vector<std::uint64_t>& out) {
  const std::size_t n = p.size();
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (p.is_active(i)) rmax = std::max(rmax, p.radius[i]);
  build(p, 2.0 * rmax + skin);  // cell size >= max diameter + skin
  block_out_.resize(detail::block_count(n));
  detail::for_blocks(n, workers, [&](std::size_t blk, std::size_t begin, std::size_t end) {
    auto& o = block_out_[blk];
    o.clear();
    for (std::size_t i = begin; i < end; ++i) {
      const int c = cell_of_[i];
      if (c < 0) continue;
      const int cx = c % nx_, cy = c / nx_;
      const double xi = p.x[i], yi = p.y[i], ri = p.radius[i] + skin;
      const std::size_t first = o.size();
      for (int jy = std::max(cy - 1, 0); jy <= std::min(cy + 1, ny_ - 1); ++jy)
        for (int jx = std::max(cx - 1, 0); jx <= std::min(cx + 1, nx_ - 1); ++jx) {
          const auto cc = static_cast<std::size_t>(jy * nx_ + jx);
          for (auto q = cell_start_[cc]; q < cell_start_[cc + 1]; ++q) {
            const auto j = static_cast<std::size_t>(items_[static_cast<std::size_t>(q)]);
            if (j <= i) continue;
            const double dx = p.x[j] - xi, dy = p.y[j] - yi, cut = ri + p.radius[j];
            if (dx * dx + dy * dy < cut * cut) o.push_back((static_cast<std::uint64_t>(i) << 32) | j);
          }
        }
      std::sort(o.begin() + static_cast<std::ptrdiff_t>(first), o.end());
    }
  });
  concat(out);
}

void CellList::wall_candidates(const Particles& p, const std::vector<Wall>& walls, double skin, detail::Workers* workers,
                               std::vector<std::uint64_t>& out) {
  const std::size_t n = p.size();
  block_out_.resize(detail::block_count(n));
  detail::for_blocks(n, workers, [&](std::size_t blk, std::size_t begin, std::size_t end) {
    auto& o = block_out_[blk];
    o.clear();
    for (std::size_t i = begin; i < end; ++i) {
      if (!p.is_active(i)) continue;
      for (std::size_t w = 0; w < walls.size(); ++w)
        if (!(walls[w].signed_distance(p.x[i], p.y[i]) >= p.radius[i] + skin))
          o.push_back((static_cast<std::uint64_t>(i) << 32) | w);
    }
  });
  concat(out);
}

}  // namespace lbde::dem
