#include "sim/memory_estimate.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "lb/lattice.hpp"
#include "lb/velocity_set.hpp"
#include "scene/dem_scene.hpp"
#include "scene/scene_error.hpp"

namespace lbde::sim {
namespace {

// Bytes per lattice node of the arrays below (see the classes named).
constexpr double kMacroFields = 3 * sizeof(double);                                     // lb::MacroFields rho, ux, uy
constexpr double kSnapshot = 4 * sizeof(double) + sizeof(std::uint8_t);                 // io::FieldSnapshot
constexpr double kVtkEncoding = 3 * sizeof(double) + 4.0 / 3.0 * 3 * sizeof(double);   // io::write_vti: vel + base64
constexpr double kSolidMap = sizeof(std::int32_t) + 2 * sizeof(std::uint8_t);           // owners, refill / seen flags
constexpr double kDiskArrays = 1024;  // DE engine per disk: state, forces, cell list, contacts (generous)
constexpr double kLinkBytes = 32;     // coupling::ParticleBoundary::HotLink

// A "Key:   123 kB" line of a /proc file, in bytes (-1 if absent).
double proc_kb(const char* file, const char* key) {
  std::ifstream in(file);
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) {
      std::istringstream s(line.substr(k.size()));
      double kb = -1;
      s >> kb;
      return kb >= 0 ? kb * 1024.0 : -1;
    }
  return -1;
}

// The first number of a one-line file ("max" or absent: -1).
double file_number(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") return -1;
  try {
    return std::stod(word);
  } catch (...) {
    return -1;
  }
}

// A "key value" line of a cgroup memory.stat file (-1 if absent).
double stat_value(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  std::string k;
  double v = 0;
  while (in >> k >> v)
    if (k == key) return v;
  return -1;
}

// The cgroup's memory limit minus its usage, the inactive page cache (reclaimable) not counted as
// used; -1 without a limit. cgroup v2 ("0::/path": memory.max, memory.current) or v1 ("N:memory:/path":
// memory.limit_in_bytes, memory.usage_in_bytes).
double cgroup_headroom(std::string& from) {
  std::ifstream in("/proc/self/cgroup");
  std::string line, v1, v2;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) == 0) v2 = "/sys/fs/cgroup" + line.substr(3);
    const auto m = line.find(":memory:");
    if (m != std::string::npos) v1 = "/sys/fs/cgroup/memory" + line.substr(m + 8);
  }
  auto headroom = [](double max, double cur, double inactive) {
    if (max < 0 || cur < 0 || max >= 1e18) return -1.0;  // "max" or the v1 "no limit" value
    return std::max(0.0, max - cur + std::max(0.0, inactive));
  };
  if (!v2.empty()) {
    const double h = headroom(file_number(v2 + "/memory.max"), file_number(v2 + "/memory.current"),
                              stat_value(v2 + "/memory.stat", "inactive_file"));
    if (h >= 0) {
      from = "cgroup memory.max - memory.current";
      return h;
    }
  }
  if (!v1.empty()) {
    const double h = headroom(file_number(v1 + "/memory.limit_in_bytes"), file_number(v1 + "/memory.usage_in_bytes"),
                              stat_value(v1 + "/memory.stat", "total_inactive_file"));
    if (h >= 0) {
      from = "cgroup memory.limit_in_bytes - memory.usage_in_bytes";
      return h;
    }
  }
  return -1;
}

}  // namespace

std::string format_bytes(double bytes) {
  char b[96];
  if (bytes >= 1e9)
    std::snprintf(b, sizeof b, "%.3g GB (%.0f bytes)", bytes / 1e9, bytes);
  else if (bytes >= 1e6)
    std::snprintf(b, sizeof b, "%.3g MB (%.0f bytes)", bytes / 1e6, bytes);
  else
    std::snprintf(b, sizeof b, "%.3g kB (%.0f bytes)", bytes / 1e3, bytes);
  return b;
}

MemoryEstimate estimate_memory(const scene::Scene& sc) {
  MemoryEstimate e;
  auto add = [&](const std::string& what, double bytes, bool lattice) {
    if (bytes <= 0) return;
    e.parts.emplace_back(what, bytes);
    e.total += bytes;
    if (lattice) e.lattice_bytes += bytes;
  };
  const bool coupled = sc.has_fluid && sc.dem.present;
  if (sc.has_fluid) {
    const double cells = double(sc.domain.nx) * sc.domain.ny;
    const double padded = double(sc.domain.nx + 2) * (sc.domain.ny + 2);  // lb::Lattice's halo ring
    add("populations", lb::D2Q9::Q * sizeof(double) * padded, true);
    if (coupled) add("solid map and node densities", kSolidMap * cells + sizeof(double) * padded, true);
    if (sc.run.mode == scene::RunSpec::Mode::Steady) add("steady-state check fields", 4 * kMacroFields * cells, true);
    add("output snapshot", (kMacroFields + kSnapshot + (sc.output.vtk ? kVtkEncoding : 0.0)) * cells, true);
    if (sc.output.mean_last > 0) add("output.mean_last sums", (2 * kSnapshot + kMacroFields) * cells, true);
  }
  if (sc.dem.present) {
    const double n = double(sc.dem.particles.size());
    double links = 0;
    if (coupled)  // boundary links: the 9 directions at each node along a disk's perimeter (2 pi r / h)
      for (const auto& p : sc.dem.particles)
        links += lb::D2Q9::Q * kLinkBytes * (2.0 * std::numbers::pi * p.radius / sc.domain.h + 4.0);
    add("discrete elements", kDiskArrays * n + links, false);
  }
  return e;
}

AvailableMemory available_memory() {
  AvailableMemory a;
  a.bytes = INFINITY;
  auto consider = [&](double bytes, const std::string& from) {
    if (bytes >= 0 && bytes < a.bytes) a.bytes = bytes, a.from = from;
  };
  consider(proc_kb("/proc/meminfo", "MemAvailable"), "MemAvailable of /proc/meminfo");
  std::string cg_from;
  const double cg = cgroup_headroom(cg_from);
  consider(cg, cg_from);
  rlimit lim{};
  if (getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
    const double used = std::max(0.0, proc_kb("/proc/self/status", "VmSize"));
    consider(std::max(0.0, double(lim.rlim_cur) - used), "RLIMIT_AS (ulimit -v) - VmSize");
  }
  if (getrlimit(RLIMIT_DATA, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
    const double used = std::max(0.0, proc_kb("/proc/self/status", "VmData"));
    consider(std::max(0.0, double(lim.rlim_cur) - used), "RLIMIT_DATA (ulimit -d) - VmData");
  }
  return a;
}

void check_memory(const scene::Scene& sc, const MemoryEstimate& need, const AvailableMemory& have) {
  if (need.total <= have.bytes) return;
  std::string key = "dem.particles_csv";
  if (need.lattice_bytes >= 0.5 * need.total)
    key = sc.domain.resolution_key.empty() ? "domain.h" : sc.domain.resolution_key;
  else if (sc.dem.particles_csv.empty())
    key = "particles";
  std::string size = sc.has_fluid ? std::to_string(sc.domain.nx) + " x " + std::to_string(sc.domain.ny) + " nodes"
                                  : std::to_string(sc.dem.particles.size()) + " disks";
  std::string parts;
  for (const auto& [what, bytes] : need.parts)
    parts += (parts.empty() ? "" : ", ") + what + " " + format_bytes(bytes).substr(0, format_bytes(bytes).find(" ("));
  throw scene::SceneError(sc.file, key,
                          "the scene (" + size + ") needs an estimated " + format_bytes(need.total) + " (" + parts +
                              ") but " + format_bytes(have.bytes) + " are available (" + have.from +
                              "): " + (key.rfind("domain.", 0) == 0 ? "a coarser " + key + " (fewer nodes)" : "fewer disks"));
}

}  // namespace lbde::sim
