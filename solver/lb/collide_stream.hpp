#pragma once
// Fused collide-and-push-stream sweep over all nodes: f_i(x + e_i, t + 1) = f_i(x, t+)
// (paper eq. 5) applied right after the collision of eq. (2). Populations leaving the domain land in
// the halo, where the boundary operators pick them up.
//
// Memory traffic: the sweep reads 9 and writes 9 doubles per node (144 B). With ordinary stores a
// written line is first read for ownership (write-allocate: 216 B per node); streaming
// (non-temporal) stores write whole cache lines without reading them. Streaming pays only when the
// two population copies do not fit in the caches; StoreMode::automatic decides from their size.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "lb/lattice.hpp"

namespace lbde::lb {

enum class StoreMode {
  automatic,  // streaming stores when both population copies exceed streaming_threshold_bytes()
  ordinary,   // plain stores (write-allocate)
  streaming,  // non-temporal stores for every full cache line of a row (SSE2/AVX/AVX-512)
};

// Instruction set of the row loop (collision and streaming stores). automatic: in builds that do
// not target AVX2 themselves (the default, without LBDE_NATIVE), AVX-512 or AVX2 chosen at run time
// from the CPU's features, else the build's own; every variant gives the same bits (no FMA
// contraction). baseline: always the build's own (x86-64 baseline, SSE2, unless LBDE_NATIVE).
enum class KernelIsa { automatic, baseline };

// The sweep, polymorphic over the collision operator (chosen once per run, not per node).
class CollideStream {
 public:
  virtual ~CollideStream() = default;
  // Reads the post-stream state `f`, writes the streamed post-collision state to `fn`: every node's
  // post-collision f_i lands at x + e_i, halo cells included (those leaving the domain). Halo cells
  // that no population enters are not written. `f` and `fn` must not overlap.
  // (gx, gy): uniform body force per unit mass, lattice units (Guo forcing, F = rho g).
  // `density` (optional, padded indexing): receives each node's density rho = sum f_i (paper eq. 4),
  // the one its collision used (= that of its post-collision populations: the collision conserves
  // mass), for the disk links' moving-wall term.
  virtual void run(const Lattice& lat, const double* f, double* fn, double gx, double gy,
                   double* density = nullptr) const = 0;
  // The in-place AA pattern (Bailey, Myre, Walsh, Lilja & Saar 2009) on one population array `f`:
  // odd = false collides every node in place, leaving f*_k(x) in slot opp(k) of x (the "swapped"
  // layout); odd = true reads the population entering x along e_k from slot opp(k) of x - e_k,
  // collides and writes f*_k to slot k of x + e_k (halo cells included), which is the layout run()
  // leaves. The halo must hold, before an odd sweep, the swapped values its edge nodes read
  // (Boundary::fill_ghosts). Same arithmetic as run(): the same bits after every odd sweep.
  // `rows` (optional): work fused into the sweep, called with the rows [j0, j1) once every row
  // from j0 - 1 to j1 (those on the lattice) has been swept, each row exactly once, from several
  // threads at a time on disjoint rows (RowFusedBoundary::apply_rows: the rows are still in cache).
  using RowHook = std::function<void(int j0, int j1)>;
  virtual void run_in_place(const Lattice& lat, double* f, bool odd, double gx, double gy,
                            const RowHook* rows = nullptr, double* density = nullptr) const = 0;
  virtual std::string name() const = 0;
  // The relaxation times of the even and odd parts (lambda+ and lambda-; both lambda for BGK).
  struct Relaxation {
    double plus, minus;
  };
  virtual Relaxation relaxation() const = 0;
  // The same sweep (collision family, store mode, instruction set) at relaxation time lambda+ =
  // `lambda`; TRT keeps its magic parameter Lambda (Ginzburg et al. 2008), so its walls stay put.
  virtual std::unique_ptr<CollideStream> with_lambda(double lambda) const = 0;
  // Whether run() on this lattice uses streaming stores.
  virtual bool streaming(const Lattice& lat) const = 0;
  // The instruction set run() uses for the row loop, e.g. "avx512 (run-time dispatch)".
  virtual std::string isa() const = 0;
};

std::unique_ptr<CollideStream> make_bgk_sweep(double lambda, StoreMode mode = StoreMode::automatic,
                                              KernelIsa isa = KernelIsa::automatic);
std::unique_ptr<CollideStream> make_trt_sweep(double lambda, double magic, StoreMode mode = StoreMode::automatic,
                                              KernelIsa isa = KernelIsa::automatic);

// Memory traffic of one sweep as the kernel issues it (a model of its access pattern, not a
// hardware count): the cache lines it reads from `f`, the lines it writes whole with streaming
// stores, and the lines it writes with ordinary stores, which are first read for ownership
// (write-allocate). Each line is counted once per sweep. Addresses as lb::Populations lays them out:
// component k of a copy at base + k * padded_size, the base on a 64-byte boundary.
struct SweepTraffic {
  double read_bytes = 0, streamed_bytes = 0, ordinary_bytes = 0, write_allocate_bytes = 0;
  double total() const { return read_bytes + streamed_bytes + ordinary_bytes + write_allocate_bytes; }
};
SweepTraffic sweep_traffic(const Lattice& lat, bool streaming);
// The same for the in-place AA sweep: each line read once and written back once (ordinary stores,
// no write-allocate: the lines are in cache when written).
SweepTraffic sweep_traffic_in_place(const Lattice& lat);

// Size of the two population copies (2 x 9 x padded nodes x 8 B) above which StoreMode::automatic
// streams: eight times the last-level cache the system reports (sysconf; 32 MiB when none).
std::size_t streaming_threshold_bytes();

}  // namespace lbde::lb
