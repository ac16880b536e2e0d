#include "lb/collide_stream.hpp"

#include <algorithm>
#include <cstdint>
#include <omp.h>
#include <unistd.h>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "lb/collision_bgk.hpp"
#include "lb/collision_trt.hpp"
#include "lb/layout.hpp"

// x86-64 builds that do not target AVX2 themselves (the default: no -march=native) carry AVX2 and
// AVX-512 variants of the row loop as well and choose one at run time from the CPU's features.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define LBDE_RUNTIME_DISPATCH 1
#else
#define LBDE_RUNTIME_DISPATCH 0
#endif

namespace lbde::lb {
namespace {

constexpr int Q = D2Q9::Q;
constexpr std::size_t kMinCellsForThreads = 16384;
// With streaming stores a row is processed in chunks of kChunk nodes: the chunk's post-collision
// populations go to a per-thread buffer (9 x (kLine + kChunk) doubles, 19 KB: it stays in L1), then
// each direction's run of push targets is copied out, whole cache lines with streaming stores.
constexpr int kChunk = 256;
constexpr int kLine = 8;  // doubles per 64-byte cache line

// Doubles from p to the next 64-byte boundary (0 when p is on one).
inline int to_line(const double* p) {
  return int(((std::uintptr_t(0) - std::uintptr_t(p)) / sizeof(double)) & (kLine - 1));
}
// Doubles from the previous 64-byte boundary to p.
inline int past_line(const double* p) { return int((std::uintptr_t(p) / sizeof(double)) & (kLine - 1)); }

// Whole-line copies dst[0, count) = src[0, count) with non-temporal stores: dst on a 64-byte
// boundary and count a multiple of kLine, so that every line is written whole (no partial
// write-combining flushes). One policy per instruction set; wider stores fill a line in fewer
// instructions (16-byte stores cost markedly more per line on current x86 cores).
struct LinesBuildIsa {
  static void copy(double* dst, const double* src, int count) {
#if defined(__AVX512F__)
    for (int c = 0; c < count; c += 8) _mm512_stream_pd(dst + c, _mm512_loadu_pd(src + c));
#elif defined(__AVX__)
    for (int c = 0; c < count; c += 4) _mm256_stream_pd(dst + c, _mm256_loadu_pd(src + c));
#elif defined(__SSE2__)
    for (int c = 0; c < count; c += 2) _mm_stream_pd(dst + c, _mm_loadu_pd(src + c));
#else
    std::copy(src, src + count, dst);
#endif
  }
};
#if LBDE_RUNTIME_DISPATCH
struct LinesAvx2 {
  __attribute__((target("avx2"))) static void copy(double* dst, const double* src, int count) {
    for (int c = 0; c < count; c += 4) _mm256_stream_pd(dst + c, _mm256_loadu_pd(src + c));
  }
};
struct LinesAvx512 {
  __attribute__((target("avx512f"))) static void copy(double* dst, const double* src, int count) {
    for (int c = 0; c < count; c += 8) _mm512_stream_pd(dst + c, _mm512_loadu_pd(src + c));
  }
};
#endif

inline void store_fence() {
#if defined(__SSE2__)
  _mm_sfence();  // streaming stores are weakly ordered: make them visible before the barrier
#endif
}

struct alignas(64) RowBuffer {
  double v[Q][kLine + kChunk];  // v[k][kLine + ii]: node i0 + ii of the current chunk
};

// Collides nodes [0, len) whose populations are s[k][ii]; writes the results to o[k][ii]. The
// outputs may be the inputs' own places (the in-place AA sweep): a node reads all nine values before
// it writes, and no address is read by one node and written by another.
template <class Collision, bool Forced, bool StoreRho>
__attribute__((always_inline)) inline void collide_nodes(const Collision& c, const double* const* s,
                                                         double* const* o, int len, double gx, double gy,
                                                         double* rho_out) {
  const double *s0 = s[0], *s1 = s[1], *s2 = s[2], *s3 = s[3], *s4 = s[4], *s5 = s[5], *s6 = s[6], *s7 = s[7],
               *s8 = s[8];
  double *o0 = o[0], *o1 = o[1], *o2 = o[2], *o3 = o[3], *o4 = o[4], *o5 = o[5], *o6 = o[6], *o7 = o[7],
         *o8 = o[8];
  // Nodes are independent: reads and writes of one node never meet another's (ivdep says so to the
  // vectoriser). (Not `omp simd`: its per-lane copy of fl[] keeps gcc from vectorising once the
  // collision's loops are unrolled.)
#pragma GCC ivdep
  for (int ii = 0; ii < len; ++ii) {
    double fl[Q] = {s0[ii], s1[ii], s2[ii], s3[ii], s4[ii], s5[ii], s6[ii], s7[ii], s8[ii]};
    // Moments with the half-force shift (paper eq. 4; Guo et al. 2002, eq. 20), written out for
    // the D2Q9 order of velocity_set.hpp: e_x = (0,1,0,-1,0,1,-1,-1,1), e_y = (0,0,1,0,-1,1,1,-1,-1).
    const double rho = ((fl[0] + fl[1]) + (fl[2] + fl[3])) + ((fl[4] + fl[5]) + (fl[6] + fl[7])) + fl[8];
    if constexpr (StoreRho) rho_out[ii] = rho;  // the node's density, kept for the disk links
    const double jx = (fl[1] - fl[3]) + (fl[5] - fl[6]) + (fl[8] - fl[7]);
    const double jy = (fl[2] - fl[4]) + (fl[5] + fl[6]) - (fl[7] + fl[8]);
    const double Fx = rho * gx, Fy = rho * gy;  // F = rho g, a uniform acceleration (Guo et al. 2002)
    const double inv = 1.0 / rho;
    const double ux = (jx + 0.5 * Fx) * inv, uy = (jy + 0.5 * Fy) * inv;
    c.template collide<Forced>(fl, rho, ux, uy, Fx, Fy);
    o0[ii] = fl[0];
    o1[ii] = fl[1];
    o2[ii] = fl[2];
    o3[ii] = fl[3];
    o4[ii] = fl[4];
    o5[ii] = fl[5];
    o6[ii] = fl[6];
    o7[ii] = fl[7];
    o8[ii] = fl[8];
  }
}

// Copies nodes [w, e) of one direction to their push targets d[i] from b[i]: plain stores up to
// the first line boundary, streaming stores for whole lines, plain stores for the last partial line.
template <class Lines>
__attribute__((always_inline)) inline void write_out(double* d, const double* b, int w, int e) {
  int i = w;
  const int head = std::min(e - i, to_line(d + i));
  for (const int h = i + head; i < h; ++i) d[i] = b[i];
  const int body = (e - i) / kLine * kLine;
  Lines::copy(d + i, b + i, body);
  i += body;
  for (; i < e; ++i) d[i] = b[i];
}

// One row: collide every node and push its populations to dst[k][i] (the targets, paper eq. 5);
// with `rho`, each node's density to rho[i].
template <class Collision, bool Forced, bool Streaming, class Lines>
__attribute__((always_inline)) inline void sweep_row(const Collision& c, const double* const* src,
                                                     double* const* dst, int nx, double gx, double gy,
                                                     RowBuffer& buf, double* rho) {
  if constexpr (!Streaming) {
    if (rho)
      collide_nodes<Collision, Forced, true>(c, src, dst, nx, gx, gy, rho);
    else
      collide_nodes<Collision, Forced, false>(c, src, dst, nx, gx, gy, nullptr);
  } else {
    int w[Q] = {};  // per direction: first node not yet written out
    for (int i0 = 0; i0 < nx; i0 += kChunk) {
      const int len = std::min(kChunk, nx - i0);
      const double* s[Q];
      double* o[Q];
      for (int k = 0; k < Q; ++k) {
        s[k] = src[k] + i0;
        o[k] = buf.v[k] + kLine;
      }
      if (rho)
        collide_nodes<Collision, Forced, true>(c, s, o, len, gx, gy, rho + i0);
      else
        collide_nodes<Collision, Forced, false>(c, s, o, len, gx, gy, nullptr);
      const bool last = i0 + len == nx;
      for (int k = 0; k < Q; ++k) {
        // Write out up to the last line boundary reached (the whole row in the last chunk); the
        // few nodes beyond it wait in the buffer for the next chunk.
        const int e = last ? nx : i0 + len - past_line(dst[k] + i0 + len);
        write_out<Lines>(dst[k], buf.v[k] + kLine - i0, w[k], e);
        w[k] = e;
        if (!last) std::copy(buf.v[k] + len, buf.v[k] + len + kLine, buf.v[k]);  // carry
      }
    }
  }
}

template <class Collision, bool Forced, bool Streaming>
using RowFn = void (*)(const Collision&, const double* const*, double* const*, int, double, double, RowBuffer&,
                       double*);

// The row loop compiled for the build's instruction set (x86-64 baseline, SSE2, unless LBDE_NATIVE).
template <class Collision, bool Forced, bool Streaming>
void row_build_isa(const Collision& c, const double* const* src, double* const* dst, int nx, double gx, double gy,
                   RowBuffer& buf, double* rho) {
  sweep_row<Collision, Forced, Streaming, LinesBuildIsa>(c, src, dst, nx, gx, gy, buf, rho);
}

#if LBDE_RUNTIME_DISPATCH
// The same loop for AVX2 and AVX-512 CPUs. No FMA contraction (target "avx2" has no FMA; the
// AVX-512 variant turns contraction off): every lane does the baseline's IEEE operations in the
// same order, so all three variants give the same bits.
template <class Collision, bool Forced, bool Streaming>
__attribute__((target("avx2"))) void row_avx2(const Collision& c, const double* const* src, double* const* dst,
                                              int nx, double gx, double gy, RowBuffer& buf, double* rho) {
  sweep_row<Collision, Forced, Streaming, LinesAvx2>(c, src, dst, nx, gx, gy, buf, rho);
}

template <class Collision, bool Forced, bool Streaming>
__attribute__((target("avx512f"), optimize("fp-contract=off"))) void row_avx512(
    const Collision& c, const double* const* src, double* const* dst, int nx, double gx, double gy, RowBuffer& buf,
    double* rho) {
  sweep_row<Collision, Forced, Streaming, LinesAvx512>(c, src, dst, nx, gx, gy, buf, rho);
}

enum class CpuIsa { baseline, avx2, avx512 };
CpuIsa cpu_isa() {
  static const CpuIsa isa = __builtin_cpu_supports("avx512f") ? CpuIsa::avx512
                            : __builtin_cpu_supports("avx2")  ? CpuIsa::avx2
                                                              : CpuIsa::baseline;
  return isa;
}
#endif

// The instruction set the compiler targets for this file.
const char* build_isa_name() {
#if defined(__AVX512F__)
  return "avx512 (compile time)";
#elif defined(__AVX2__)
  return "avx2 (compile time)";
#elif defined(__AVX__)
  return "avx (compile time)";
#elif defined(__SSE2__)
  return "sse2 (x86-64 baseline)";
#else
  return "scalar";
#endif
}

template <class Collision>
class CollideStreamSweep final : public CollideStream {
 public:
  CollideStreamSweep(Collision c, std::string name, StoreMode mode, KernelIsa isa)
      : c_(c), name_(std::move(name)), mode_(mode), isa_(isa) {}
  std::string name() const override { return name_; }
  Relaxation relaxation() const override { return {c_.lambda_plus, c_.lambda_minus}; }
  std::unique_ptr<CollideStream> with_lambda(double lambda) const override {
    return std::make_unique<CollideStreamSweep<Collision>>(c_.with_lambda(lambda), name_, mode_, isa_);
  }

  std::string isa() const override {
#if LBDE_RUNTIME_DISPATCH
    if (isa_ == KernelIsa::automatic) {
      if (cpu_isa() == CpuIsa::avx512) return "avx512 (run-time dispatch)";
      if (cpu_isa() == CpuIsa::avx2) return "avx2 (run-time dispatch)";
    }
#endif
    return build_isa_name();
  }

  bool streaming(const Lattice& lat) const override {
    if (mode_ != StoreMode::automatic) return mode_ == StoreMode::streaming;
    return 2 * Q * lat.padded_size() * sizeof(double) > streaming_threshold_bytes();
  }

  void run_in_place(const Lattice& lat, double* f, bool odd, double gx, double gy, const RowHook* rows,
                    double* density) const override {
    const bool forced = !(gx == 0.0 && gy == 0.0);
    forced ? sweep_in_place<true>(lat, f, odd, gx, gy, rows, density)
           : sweep_in_place<false>(lat, f, odd, 0.0, 0.0, rows, density);
  }

  void run(const Lattice& lat, const double* f, double* fn, double gx, double gy, double* density) const override {
    const bool nt = streaming(lat);
    const bool forced = !(gx == 0.0 && gy == 0.0);
    if (nt)
      forced ? sweep<true, true>(lat, f, fn, gx, gy, density) : sweep<false, true>(lat, f, fn, 0.0, 0.0, density);
    else
      forced ? sweep<true, false>(lat, f, fn, gx, gy, density) : sweep<false, false>(lat, f, fn, 0.0, 0.0, density);
  }

 private:
  template <bool Forced, bool Streaming>
  RowFn<Collision, Forced, Streaming> row_fn() const {
#if LBDE_RUNTIME_DISPATCH
    if (isa_ == KernelIsa::automatic) {
      if (cpu_isa() == CpuIsa::avx512) return &row_avx512<Collision, Forced, Streaming>;
      if (cpu_isa() == CpuIsa::avx2) return &row_avx2<Collision, Forced, Streaming>;
    }
#endif
    return &row_build_isa<Collision, Forced, Streaming>;
  }

  // The row loop over all rows, threaded on large lattices; pointers(r, src, dst) gives row r's
  // nine source and nine target runs (r = padded index of the row's first node). Each thread sweeps
  // one contiguous block of rows; `rows` (in-place sweeps) is handed each row one row behind the
  // sweep, where its neighbour rows are done, and the rows next to another thread's block after all
  // threads have swept.
  template <bool Forced, bool Streaming, class Pointers>
  void sweep_rows(const Lattice& lat, double gx, double gy, const Pointers& pointers, const RowHook* rows,
                  double* density) const {
    const RowFn<Collision, Forced, Streaming> row = row_fn<Forced, Streaming>();
    const int nx = lat.nx(), ny = lat.ny();
    // Threads only pay on lattices well beyond the cache-resident size.
    const bool threaded = lat.cells() >= kMinCellsForThreads;
#pragma omp parallel if (threaded)
    {
      RowBuffer buf;  // used by the streaming-store row loop only
      const long nt = omp_get_num_threads(), t = omp_get_thread_num();
      const int c0 = int(ny * t / nt), c1 = int(ny * (t + 1) / nt);  // this thread's block [c0, c1)
      // Rows of the block whose neighbour rows are all in the block (or off the lattice).
      const int lo = c0 == 0 ? 0 : c0 + 1, hi = c1 == ny ? ny : c1 - 1;
      for (int j = c0; j < c1; ++j) {
        const double* src[Q];
        double* dst[Q];
        pointers(lat.index(0, j), src, dst);
        row(c_, src, dst, nx, gx, gy, buf, density ? density + lat.index(0, j) : nullptr);
        if (rows && j - 1 >= lo && j - 1 < hi) (*rows)(j - 1, j);
      }
      if constexpr (Streaming) store_fence();
      if (rows) {
        if (hi == ny && ny - 1 >= lo && c1 > c0) (*rows)(ny - 1, ny);
#pragma omp barrier
        for (int r = c0; r < c1; ++r)
          if (r < lo || r >= hi) (*rows)(r, r + 1);
      }
    }
  }

  template <bool Forced, bool Streaming>
  void sweep(const Lattice& lat, const double* f, double* fn, double gx, double gy, double* density) const {
    const StreamedLayout at{lat.padded_size(), lat};
    sweep_rows<Forced, Streaming>(lat, gx, gy, [&](std::size_t r, const double** src, double** dst) {
      for (int k = 0; k < Q; ++k) {
        src[k] = f + at.entering(k, r);
        dst[k] = fn + at.post(k, r);  // push streaming target x + e_k, paper eq. 5
      }
    }, nullptr, density);
  }

  // The AA pattern (Bailey et al. 2009) on one array. Even step: node x collides its own slots and
  // writes f*_k to slot opp(k) of x. Odd step: node x reads the population entering along e_k from
  // slot opp(k) of x - e_k (where the even step left it), collides, and writes f*_k to slot k of
  // x + e_k (paper eq. 5): the natural post-stream layout again. Ordinary stores: every line written
  // was just read, so nothing is read for ownership (144 B per node).
  template <bool Forced>
  void sweep_in_place(const Lattice& lat, double* f, bool odd, double gx, double gy, const RowHook* rows,
                      double* density) const {
    // Even: read the natural layout, write the swapped one; odd: read the swapped layout, write
    // the natural one (the places a push sweep writes).
    const StreamedLayout streamed{lat.padded_size(), lat};
    const SwappedLayout swapped{lat.padded_size(), lat};
    sweep_rows<Forced, false>(lat, gx, gy, [&](std::size_t r, const double** src, double** dst) {
      for (int k = 0; k < Q; ++k) {
        src[k] = f + (odd ? swapped.entering(k, r) : streamed.entering(k, r));
        dst[k] = f + (odd ? streamed.post(k, r) : swapped.post(k, r));
      }
    }, rows, density);
  }

  Collision c_;
  std::string name_;
  StoreMode mode_;
  KernelIsa isa_;
};

}  // namespace

std::unique_ptr<CollideStream> make_bgk_sweep(double lambda, StoreMode mode, KernelIsa isa) {
  return std::make_unique<CollideStreamSweep<BGKCollision>>(BGKCollision(lambda), "bgk", mode, isa);
}

std::unique_ptr<CollideStream> make_trt_sweep(double lambda, double magic, StoreMode mode, KernelIsa isa) {
  return std::make_unique<CollideStreamSweep<TRTCollision>>(TRTCollision(lambda, magic), "trt", mode, isa);
}

SweepTraffic sweep_traffic(const Lattice& lat, bool streaming) {
  // Mirrors the sweep: per row and direction it reads [src, src + nx) and writes [dst, dst + nx)
  // with write_out()'s split (head and tail lines ordinary, whole lines streamed). Element offsets
  // from a 64-byte aligned base (lb::Populations); line = offset / 8.
  const std::size_t n = lat.padded_size();
  const int nx = lat.nx(), ny = lat.ny();
  double read = 0, streamed = 0, ordinary = 0;
  for (int k = 0; k < Q; ++k) {
    std::ptrdiff_t last_read = -1, last_ord = -1;  // a line shared by consecutive rows counts once
    const auto count = [](std::ptrdiff_t first, std::ptrdiff_t end, std::ptrdiff_t& last) {
      if (end <= first) return 0.0;
      const std::ptrdiff_t u = first / kLine, v = (end - 1) / kLine;
      const double lines = double(v - u + 1) - (u == last ? 1.0 : 0.0);
      last = v;
      return lines;
    };
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t src = std::ptrdiff_t(k * n + lat.index(0, j));
      const std::ptrdiff_t dst = src + lat.shift(k);
      read += count(src, src + nx, last_read);
      if (!streaming) {
        ordinary += count(dst, dst + nx, last_ord);
        continue;
      }
      const std::ptrdiff_t head = std::min<std::ptrdiff_t>(nx, (kLine - dst % kLine) % kLine);
      const std::ptrdiff_t body = (nx - head) / kLine * kLine;
      ordinary += count(dst, dst + head, last_ord);
      streamed += double(body / kLine);
      ordinary += count(dst + head + body, dst + nx, last_ord);
    }
  }
  SweepTraffic t;
  t.read_bytes = 64.0 * read;
  t.streamed_bytes = 64.0 * streamed;
  t.ordinary_bytes = 64.0 * ordinary;
  t.write_allocate_bytes = 64.0 * ordinary;  // each ordinary line is read for ownership first
  return t;
}

SweepTraffic sweep_traffic_in_place(const Lattice& lat) {
  // Per row and direction the AA sweep reads one run of nx values and writes one run of nx values
  // over the same lines (even step) or over lines of the neighbouring rows (odd step) that the
  // sweep also reads: a line is fetched once and written back once, never read for ownership.
  // Counted for the even step (the odd step's runs are shifted by one row or column: the same
  // count up to the few lines at row ends).
  const std::size_t n = lat.padded_size();
  double lines = 0;
  for (int k = 0; k < Q; ++k) {
    std::ptrdiff_t last = -1;
    for (int j = 0; j < lat.ny(); ++j) {
      const std::ptrdiff_t first = std::ptrdiff_t(k * n + lat.index(0, j)), end = first + lat.nx();
      const std::ptrdiff_t u = first / kLine, v = (end - 1) / kLine;
      lines += double(v - u + 1) - (u == last ? 1.0 : 0.0);
      last = v;
    }
  }
  SweepTraffic t;
  t.read_bytes = 64.0 * lines;
  t.ordinary_bytes = 64.0 * lines;  // written back, no write-allocate
  return t;
}

std::size_t streaming_threshold_bytes() {
  // Eight times the last-level cache. On the reference machine (lbde_bench size sweep 64^2 .. 4096^2,
  // 1 and 2 threads; the figures are in the performance report) ordinary stores were faster at every
  // size, because the streaming path's chunk buffer costs more than the write-allocate it saves
  // there. Streaming stays selectable (StoreMode::streaming) and is chosen automatically only for
  // lattices far beyond any cache.
  static const std::size_t bytes = [] {
    long llc = -1;
#ifdef _SC_LEVEL3_CACHE_SIZE
    llc = sysconf(_SC_LEVEL3_CACHE_SIZE);
#endif
    return (llc > 0 ? std::size_t(llc) : std::size_t(32) << 20) * 8;
  }();
  return bytes;
}

}  // namespace lbde::lb
