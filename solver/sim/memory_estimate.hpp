#pragma once
// What a scene needs in memory, estimated from the scene alone (before anything is allocated), and
// what the process may still use. `lbde run` and `lbde info` refuse a scene whose estimate exceeds
// the available memory (exit status 2, naming the key that sets the size), instead of ending in
// std::bad_alloc or the kernel's out-of-memory killer.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.hpp"

namespace lbde::sim {

struct MemoryEstimate {
  std::vector<std::pair<std::string, double>> parts;  // (what, bytes), in the order of the scene
  double lattice_bytes = 0;                           // the part that scales with the node count
  double total = 0;                                   // bytes
};

// Peak bytes of the arrays the scene allocates: fluid populations (one D2Q9 copy with the halo ring:
// every boundary has an in-place form), the macroscopic and solid fields, the steady-state check's
// fields, the output buffers (field snapshots, VTK encoding, output.mean_last sums), and the DE and
// coupling arrays per disk.
MemoryEstimate estimate_memory(const scene::Scene& sc);

struct AvailableMemory {
  double bytes = 0;    // the smallest of the limits below that applies
  std::string from;    // which one, e.g. "MemAvailable of /proc/meminfo"
};

// What this process may still allocate: the smallest of MemAvailable (/proc/meminfo), the cgroup's
// limit minus its usage (v2 memory.max - memory.current, v1 memory.limit_in_bytes -
// memory.usage_in_bytes; the inactive page cache counted as free, the kernel reclaims it), and the
// soft RLIMIT_AS / RLIMIT_DATA minus the address space / data segment already in use
// (/proc/self/status), so that `ulimit -v` lowers it.
AvailableMemory available_memory();

// Throws scene::SceneError naming domain.h / domain.nx / domain.ny (the resolution the scene gave),
// or the particle source when the disks dominate, if the estimate exceeds the available memory.
void check_memory(const scene::Scene& sc, const MemoryEstimate& need, const AvailableMemory& have);

// "12.3 GB (12345678901 bytes)"
std::string format_bytes(double bytes);

}  // namespace lbde::sim
