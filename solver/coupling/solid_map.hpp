#pragma once
// Which disk, if any, covers each lattice node, updated only around the disks: a node is solid when
// it lies inside a disk (paper section 2.2). Reports the nodes each update covers and uncovers.
#include <cstdint>
#include <vector>

#include "coupling/disk_geometry.hpp"

namespace lbde::coupling {

struct NodeChange {
  int i, j;
  std::int32_t before, after;  // owners (-1: fluid)
};

class SolidMap {
 public:
  SolidMap(int nx, int ny) : nx_(nx), ny_(ny), owner_(std::size_t(nx) * ny, -1) {}
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::int32_t owner(int i, int j) const { return owner_[std::size_t(i) + std::size_t(nx_) * j]; }
  bool solid(int i, int j) const { return owner(i, j) >= 0; }
  const std::vector<std::int32_t>& owners() const { return owner_; }

  // Maps the disks: each node inside a disk belongs to it; a node inside several disks belongs to
  // the lowest index. `changes` receives the nodes whose owner changed, in row-major order.
  // Incremental (the default): a disk that moved less than its margin since it was last marked (the
  // distance from its circle to the nearest node, so no node can have crossed it) is not re-marked,
  // unless a disk that did move shares nodes of its box; the result is the full re-map's, bit for
  // bit. Cost: the old and new bounding boxes of the disks that moved only.
  void update(const DiskGeometry& disks, std::vector<NodeChange>& changes);
  // false: re-map every disk at every update (the reference of the incremental form).
  void set_incremental(bool on) { incremental_ = on; }
  // Node bounding box of disk d at its last update (inclusive), or empty (i0 > i1).
  struct Box { int i0 = 0, i1 = -1, j0 = 0, j1 = -1; };
  const Box& box(std::size_t d) const { return boxes_[d]; }

 private:
  Box box_of(const DiskGeometry& g, std::size_t d) const;
  int nx_, ny_;
  std::vector<std::int32_t> owner_;
  std::vector<Box> boxes_;
  // Scratch of update(): the nodes of the boxes, each once (seen_ flags them), and their owners before.
  std::vector<std::size_t> touched_;
  std::vector<std::int32_t> touched_before_;
  std::vector<std::uint8_t> seen_;
  std::vector<Box> fresh_;
  // Incremental form: each disk's geometry when it was last marked, and its margin then (lattice
  // units; 0: never marked).
  bool incremental_ = true;
  std::vector<double> ref_x_, ref_y_, ref_r_, margin_;
  std::vector<std::uint8_t> ref_active_;
  std::vector<std::size_t> moved_;
  std::vector<Box> region_;
  void mark(const DiskGeometry& g, std::size_t d, bool only_touched);
  void full_update(const DiskGeometry& g);
  void partial_update(const DiskGeometry& g);
  void touch(const Box& b);
  void collect_changes(std::vector<NodeChange>& changes);
};

}  // namespace lbde::coupling
