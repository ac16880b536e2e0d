#pragma once
// Neighbour search by a uniform cell list (linked-cell method): cost linear in the disk count.
#include <cstdint>
#include <vector>

#include "dem/particles.hpp"
#include "dem/wall.hpp"

namespace lbde::dem {

namespace detail {
class Workers;
}

class CellList {
 public:
  /// Sorted unique keys (i << 32 | j), i < j, of the active disk pairs with
  /// |x_j - x_i| < r_i + r_j + skin. The cell size is at least 2 r_max + skin.
  void disk_candidates(const Particles& p, double skin, detail::Workers* workers, std::vector<std::uint64_t>& out);

  /// Sorted keys (disk << 32 | wall) of the active disks within r + skin of a wall's line
  /// (or behind it).
  void wall_candidates(const Particles& p, const std::vector<Wall>& walls, double skin, detail::Workers* workers,
                       std::vector<std::uint64_t>& out);

  double cell_size() const { return h_; }
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }

 private:
  void build(const Particles& p, double min_cell);
  void concat(std::vector<std::uint64_t>& out) const;

  double x0_ = 0.0, y0_ = 0.0, h_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> cell_start_, items_, cell_of_;
  std::vector<std::vector<std::uint64_t>> block_out_;
};

}  // namespace lbde::dem
