// Exact binary state of an Engine for checkpoint/restart: Engine::save_state / load_state.
//
// Layout (native byte order, checked on load):
//   "LBDEDEMS" (8 bytes) | version u32 | byte-order mark u32 0x01020304 | payload | "ENDS" | FNV-1a 64 of the payload
// The payload is one pass of Engine::visit_state: the writer and the reader walk the same list of
// fields, so they cannot disagree. Vectors are a u64 count and the raw elements. Every read is
// checked (a short read throws), counts are checked against the sizes they must have, the
// checksum is verified and the indices are validated before anything is committed: a truncated or
// corrupted stream throws std::runtime_error and leaves the engine unchanged.
#include <algorithm>
#include <cstring>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "dem/engine.hpp"
#include "dem/format.hpp"
#include "io/fnv1a.hpp"

namespace lbde::dem {

// The visitor lists the fields of these structs one by one: a new field must be added there.
static_assert(sizeof(Energies) == 160, "Energies changed: update Engine::visit_state (state_io.cpp)");
static_assert(sizeof(CriticalTimeStep) == 64, "CriticalTimeStep changed: update Engine::visit_state");
static_assert(sizeof(BondBreakEvent) == 32, "BondBreakEvent changed: update Engine::visit_state");
static_assert(sizeof(MaterialParams) == 7 * sizeof(double), "MaterialParams changed: update Engine::visit_state");
static_assert(sizeof(EngineOptions) == 72, "EngineOptions changed: update Engine::visit_state and options_match");
static_assert(sizeof(Wall) == 6 * sizeof(double) && std::is_trivially_copyable_v<Wall>, "Wall is stored raw");
static_assert(sizeof(SlotForce) == 3 * sizeof(double) && std::is_trivially_copyable_v<SlotForce>, "stored raw");
static_assert(sizeof(PairTable) == 5 * sizeof(std::vector<double>), "PairTable changed: update Engine::visit_state");

namespace {

constexpr char kMagic[8] = {'L', 'B', 'D', 'E', 'D', 'E', 'M', 'S'};
constexpr char kEnd[4] = {'E', 'N', 'D', 'S'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr std::uint64_t kAnySize = ~std::uint64_t{0};
constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 34;  // far above any real state; guards absurd counts

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("dem: load_state: " + what); }

using Fnv1a = io::Fnv1a64;  // the payload checksum (io/fnv1a.hpp)

class Writer {
 public:
  static constexpr bool reading = false;
  explicit Writer(std::ostream& os) : os_(os) {}
  void raw(const void* p, std::size_t n, bool hashed = true) {
    os_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    if (hashed) hash_.add(p, n);
  }
  template <class T>
  void value(const char*, const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    raw(&v, sizeof v);
  }
  void flag(const char*, bool b) { value("", static_cast<std::uint8_t>(b ? 1 : 0)); }
  void count(const char*, std::size_t n) { value("", static_cast<std::uint64_t>(n)); }
  template <class T>
  void vec(const char*, const std::vector<T>& v, std::uint64_t = kAnySize) {
    static_assert(std::is_trivially_copyable_v<T>);
    count("", v.size());
    if (!v.empty()) raw(v.data(), v.size() * sizeof(T));
  }
  std::uint64_t hash() const { return hash_.h; }

 private:
  std::ostream& os_;
  Fnv1a hash_;
};

class Reader {
 public:
  static constexpr bool reading = true;
  explicit Reader(std::istream& is) : is_(is) {}
  void raw(void* p, std::size_t n, const char* what, bool hashed = true) {
    is_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(is_.gcount()) != n)
      fail(std::string("the stream ends early (truncated state?) while reading ") + what);
    if (hashed) hash_.add(p, n);
  }
  template <class T>
  void value(const char* what, T& v) {
    static_assert(std::is_arithmetic_v<T>);
    raw(&v, sizeof v, what);
  }
  void flag(const char* what, bool& b) {
    std::uint8_t u = 0;
    value(what, u);
    if (u > 1) fail(std::string("corrupted state: flag ") + what + " is " + std::to_string(u));
    b = u != 0;
  }
  void count(const char* what, std::size_t& n) {
    std::uint64_t u = 0;
    value(what, u);
    if (u > kMaxElements) fail(std::string("corrupted state: count of ") + what + " is " + std::to_string(u));
    n = static_cast<std::size_t>(u);
  }
  template <class T>
  void vec(const char* what, std::vector<T>& v, std::uint64_t expected = kAnySize) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::size_t n = 0;
    count(what, n);
    if (expected != kAnySize && n != expected)
      fail(std::string("corrupted state: ") + what + " has " + std::to_string(n) + " elements, expected " +
           std::to_string(expected));
    // grow while reading, so that a corrupted count fails as a short read, not as a huge allocation
    v.clear();
    constexpr std::size_t kChunk = std::size_t{1} << 16;
    for (std::size_t done = 0; done < n;) {
      const std::size_t c = std::min(kChunk, n - done);
      v.resize(done + c);
      raw(v.data() + done, c * sizeof(T), what);
      done += c;
    }
  }
  std::uint64_t hash() const { return hash_.h; }

 private:
  std::istream& is_;
  Fnv1a hash_;
};

template <class IO, class E>
void visit_energies(IO& io, E& e) {
  io.value("energies", e.kinetic_translational);
  io.value("energies", e.kinetic_rotational);
  io.value("energies", e.elastic_normal);
  io.value("energies", e.elastic_shear);
  io.value("energies", e.dissipated_viscous);
  io.value("energies", e.dissipated_local_damping);
  io.value("energies", e.dissipated_friction);
  io.value("energies", e.released_bond_breakage);
  io.value("energies", e.removed);
  io.value("energies", e.work_gravity);
  io.value("energies", e.work_external);
  io.value("energies", e.work_boundaries);
  io.value("energies", e.reference);
  io.value("energies", e.balance_residual);
  io.count("energies", e.n_contacts);
  io.count("energies", e.n_bonds);
  io.value("energies", e.bonds_broken_tensile);
  io.value("energies", e.bonds_broken_shear);
  io.value("energies", e.step);
  io.value("energies", e.time);
}

template <class IO, class T>
void visit_table(IO& io, T& t, const char* name) {
  io.vec(name, t.a);
  const std::uint64_t rows = t.a.size();
  io.vec(name, t.b, rows);
  io.vec(name, t.fs, rows);
  io.vec(name, t.delta0, rows);
  io.vec(name, t.flags, rows);
}

template <class IO, class O>
void visit_options(IO& io, O& o) {
  std::uint8_t mc = static_cast<std::uint8_t>(o.mass_convention);
  io.value("options", mc);
  if constexpr (IO::reading) {
    if (mc > 1) fail("corrupted state: mass convention code " + std::to_string(mc));
    o.mass_convention = mc == 0 ? MassConvention::disk : MassConvention::sphere;
  }
  io.value("options", o.thickness);
  io.value("options", o.verlet_skin);
  io.value("options", o.dt_safety);
  io.value("options", o.divergence.max_step_displacement_ratio);
  io.value("options", o.divergence.max_overlap_ratio);
  io.value("options", o.divergence.max_energy_growth);
  io.flag("options", o.record_bond_breaks);
}

// Options that change results (all but the thread count, which does not).
bool options_match(const EngineOptions& a, const EngineOptions& b, std::string& diff) {
  auto cmp = [&](const char* name, double x, double y) {
    if (!(x == y)) diff += std::string(diff.empty() ? "" : ", ") + name + " " + format_g6(x) + " vs " + format_g6(y);
  };
  cmp("mass_convention", a.mass_convention == MassConvention::disk ? 0 : 1, b.mass_convention == MassConvention::disk ? 0 : 1);
  cmp("thickness", a.thickness, b.thickness);
  cmp("verlet_skin", a.verlet_skin, b.verlet_skin);
  cmp("dt_safety", a.dt_safety, b.dt_safety);
  cmp("max_step_displacement_ratio", a.divergence.max_step_displacement_ratio, b.divergence.max_step_displacement_ratio);
  cmp("max_overlap_ratio", a.divergence.max_overlap_ratio, b.divergence.max_overlap_ratio);
  cmp("max_energy_growth", a.divergence.max_energy_growth, b.divergence.max_energy_growth);
  cmp("record_bond_breaks", a.record_bond_breaks, b.record_bond_breaks);
  return diff.empty();
}

}  // namespace

template <class Self, class IO>
void Engine::visit_state(Self& e, IO& io) {
  // options: written, and on reading compared with the engine's (they are not state)
  {
    EngineOptions o = e.opt_;
    visit_options(io, o);
    if constexpr (IO::reading) {
      std::string diff;
      if (!options_match(o, e.opt_, diff))
        fail("the state was saved with other EngineOptions (saved vs this engine: " + diff +
             "): construct the engine with the options of the saved one");
    }
  }
  // material (the one last set: restored)
  io.value("material", e.material_.kn_over_d);
  io.value("material", e.material_.ks_over_kn);
  io.value("material", e.material_.friction_deg);
  io.value("material", e.material_.cn_over_d);
  io.value("material", e.material_.cs_over_d);
  io.value("material", e.material_.restitution);
  io.value("material", e.material_.local_damping);
  // scene-wide and step bookkeeping
  io.value("gravity", e.gx_);
  io.value("gravity", e.gy_);
  io.value("time", e.time_);
  io.value("step count", e.steps_);
  io.value("rebuild count", e.rebuilds_);
  io.value("break counts", e.broken_tensile_);
  io.value("break counts", e.broken_shear_);
  io.value("kinetic energy", e.kinetic_now_);
  io.value("current dt", e.current_dt_);
  io.value("largest radius", e.r_max_);
  io.value("energy-check floor", e.mr2_free_);
  io.value("displacement bound", e.disp_bound_);
  io.value("list skin", e.list_skin_);
  io.flag("neighbours_dirty", e.neighbours_dirty_);
  io.flag("loads_stale", e.loads_stale_);
  io.flag("energy_stale", e.energy_stale_);
  io.flag("diverged", e.diverged_);
  io.flag("dt cache valid", e.dt_cache_valid_);
  io.value("dt cache", e.dt_cache_.dt_crit);
  io.value("dt cache", e.dt_cache_.dt_current_contacts);
  io.value("dt cache", e.dt_cache_.omega_max);
  io.value("dt cache", e.dt_cache_.damping_factor);
  io.value("dt cache", e.dt_cache_.safety);
  io.value("dt cache", e.dt_cache_.dt_allowed);
  io.value("dt cache", e.dt_cache_.limiting_disk);
  io.value("dt cache", e.dt_cache_.max_neighbours);
  visit_energies(io, e.acc_);
  // disks: every array of Particles
  std::size_t n = e.p_.size();
  io.count("disk count", n);
  Particles::for_each_array(e.p_, [&](const char* name, auto& v) { io.vec(name, v, n); });
  // walls and their bookkeeping
  io.vec("walls", e.walls_);
  const std::uint64_t nw = e.walls_.size();
  io.vec("wall forces", e.wall_fx_, nw);
  io.vec("wall forces", e.wall_fy_, nw);
  io.vec("wall references", e.wall_ref_, nw);
  // contacts and bonds (rows of the neighbour list with their shear force, reference overlap, flags)
  visit_table(io, e.disk_pairs_, "disk pairs");
  visit_table(io, e.wall_pairs_, "wall pairs");
  io.vec("contact forces", e.out_.f, e.disk_pairs_.size() + e.wall_pairs_.size());
  // broken-bond registries
  for (auto* reg : {&e.broken_disk_, &e.broken_wall_}) {
    std::vector<std::uint64_t> keys;
    bool sorted = true;
    if constexpr (!IO::reading) {
      keys = reg->keys();
      sorted = reg->sorted();
    }
    io.vec("broken-bond registry", keys);
    io.flag("broken-bond registry", sorted);
    if constexpr (IO::reading) reg->restore(std::move(keys), sorted);
  }
  // break log
  std::size_t nb = e.break_log_.size();
  io.count("break log", nb);
  if constexpr (IO::reading) e.break_log_.assign(std::min<std::size_t>(nb, 1024), BondBreakEvent{});
  for (std::size_t k = 0; k < nb; ++k) {
    if constexpr (IO::reading) {
      if (k >= e.break_log_.size()) e.break_log_.emplace_back();  // grows while reading (see Reader::vec)
    }
    auto& b = e.break_log_[k];
    io.value("break log", b.step);
    io.value("break log", b.time);
    io.value("break log", b.i);
    io.value("break log", b.j);
    io.value("break log", b.wall);
    io.flag("break log", b.shear);
  }
}

void Engine::save_state(std::ostream& os) const {
  Writer w(os);
  w.raw(kMagic, sizeof kMagic, false);
  const std::uint32_t version = kStateVersion, bom = kByteOrder;
  w.raw(&version, sizeof version, false);
  w.raw(&bom, sizeof bom, false);
  visit_state(*this, w);
  w.raw(kEnd, sizeof kEnd, false);
  const std::uint64_t h = w.hash();
  w.raw(&h, sizeof h, false);
  os.flush();
  if (!os) throw std::runtime_error("dem: save_state: writing the state failed (stream error)");
}

void Engine::load_state(std::istream& is) {
  Reader r(is);
  char magic[sizeof kMagic];
  r.raw(magic, sizeof magic, "the header", false);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) fail("not an lbde DEM engine state (bad magic header)");
  std::uint32_t version = 0, bom = 0;
  r.raw(&version, sizeof version, "the header", false);
  r.raw(&bom, sizeof bom, "the header", false);
  if (bom != kByteOrder) fail("the state was written with another byte order");
  if (version != kStateVersion)
    fail("state format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kStateVersion));

  Engine fresh(material_, opt_);  // filled, checked, then swapped in: *this is untouched on failure
  visit_state(fresh, r);
  char end[sizeof kEnd];
  r.raw(end, sizeof end, "the end marker", false);
  std::uint64_t stored = 0;
  const std::uint64_t computed = r.hash();
  r.raw(&stored, sizeof stored, "the checksum", false);
  if (std::memcmp(end, kEnd, sizeof kEnd) != 0) fail("corrupted state: no end marker where expected");
  if (stored != computed) fail("corrupted state: checksum mismatch");

  // structural validation: everything that indexes memory
  const std::size_t n = fresh.p_.size(), nw = fresh.walls_.size();
  if (n >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) fail("corrupted state: disk count");
  for (std::size_t i = 0; i < n; ++i)
    if (fresh.p_.motion[i] > static_cast<std::uint8_t>(Motion::inactive))
      fail("corrupted state: motion code of disk " + std::to_string(i));
  for (std::size_t k = 0; k < fresh.disk_pairs_.size(); ++k) {
    const auto a = fresh.disk_pairs_.a[k], b = fresh.disk_pairs_.b[k];
    if (a < 0 || b <= a || static_cast<std::size_t>(b) >= n) fail("corrupted state: disk pair row " + std::to_string(k));
  }
  for (std::size_t k = 0; k < fresh.wall_pairs_.size(); ++k) {
    const auto a = fresh.wall_pairs_.a[k], b = fresh.wall_pairs_.b[k];
    if (a < 0 || static_cast<std::size_t>(a) >= n || b < 0 || static_cast<std::size_t>(b) >= nw)
      fail("corrupted state: wall pair row " + std::to_string(k));
  }
  try {
    validate(fresh.material_);
    for (const Wall& w : fresh.walls_) (void)normalised(w);
  } catch (const std::invalid_argument& ex) {
    fail(std::string("corrupted state: ") + ex.what());
  }
  // derived state, rebuilt exactly as the saved engine built it
  fresh.law_ = LawConstants::from(fresh.material_);
  fresh.incidence_.build(n, fresh.disk_pairs_, fresh.wall_pairs_);
  fresh.threads_ = threads_;
  fresh.workers_ = detail::WorkersHandle(threads_);
  *this = std::move(fresh);
}

}  // namespace lbde::dem
