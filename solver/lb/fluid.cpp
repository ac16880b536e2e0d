#include "lb/fluid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "lb/equilibrium.hpp"
#include "lb/time_rescale.hpp"

namespace lbde::lb {

Fluid::Fluid(int nx, int ny, std::unique_ptr<CollideStream> sweep,
             std::vector<std::unique_ptr<Boundary>> boundaries, double gx, double gy, Storage storage)
    : lat_(nx, ny), pop_(lat_, 1), sweep_(std::move(sweep)), boundaries_(std::move(boundaries)),
      gx_(gx), gy_(gy), gx0_(gx), gy0_(gy), storage_(storage) {
  std::stable_sort(boundaries_.begin(), boundaries_.end(),
                   [](const auto& a, const auto& b) { return a->stage() < b->stage(); });
  const bool ready = std::all_of(boundaries_.begin(), boundaries_.end(),
                                 [](const auto& b) { return b->in_place_ready(); });
  if (storage_ == Storage::in_place && !ready)
    throw std::invalid_argument("in-place (AA) storage: a boundary has no in-place form");
  in_place_ = storage_ != Storage::two_lattice && ready;
  if (!in_place_) pop_.ensure_two();  // the in-place scheme keeps one array
  index_fused();
}

void Fluid::index_fused() {
  fused_of_.clear();
  fused_.clear();
  for (const auto& b : boundaries_) {
    auto* r = dynamic_cast<RowFusedBoundary*>(b.get());
    fused_of_.push_back(r);
    if (r) fused_.push_back(r);
  }
}

void Fluid::init_equilibrium(double rho, double ux, double uy) {
  init_equilibrium([&](int, int, double& r, double& vx, double& vy) {
    r = rho;
    vx = ux;
    vy = uy;
  });
}

void Fluid::init_equilibrium(const std::function<void(int, int, double&, double&, double&)>& set) {
  // Halo nodes take the state of the nearest node, so that nothing undefined is ever streamed.
  for (int j = -1; j <= lat_.ny(); ++j)
    for (int i = -1; i <= lat_.nx(); ++i) {
      double rho = 1.0, ux = 0.0, uy = 0.0;
      set(std::clamp(i, 0, lat_.nx() - 1), std::clamp(j, 0, lat_.ny() - 1), rho, ux, uy);
      // Populations carry j = rho u - F/2 so that the Guo velocity (eq. 4 shifted) equals u.
      const double vx = ux - 0.5 * gx_, vy = uy - 0.5 * gy_;
      const std::size_t p = lat_.index(i, j);
      for (int k = 0; k < D2Q9::Q; ++k) {
        pop_.cur(k)[p] = equilibrium(k, rho, vx, vy);
        if (pop_.two()) pop_.next(k)[p] = pop_.cur(k)[p];
      }
    }
  steps_ = 0;
  swapped_ = false;
}

Boundary& Fluid::add_boundary(std::unique_ptr<Boundary> b) {
  Boundary& ref = *b;
  if (in_place_ && !b->in_place_ready()) {
    if (storage_ == Storage::in_place)
      throw std::invalid_argument("in-place (AA) storage: boundary '" + b->describe() + "' has no in-place form");
    unswap();
    pop_.ensure_two();
    in_place_ = false;
  }
  boundaries_.push_back(std::move(b));
  std::stable_sort(boundaries_.begin(), boundaries_.end(),
                   [](const auto& a, const auto& c) { return a->stage() < c->stage(); });
  index_fused();
  return ref;
}

void Fluid::set_equilibrium(int i, int j, double rho, double ux, double uy) {
  const std::size_t p = lat_.index(i, j);
  const double vx = ux - 0.5 * gx_, vy = uy - 0.5 * gy_;  // populations carry rho u - F/2
  for (int k = 0; k < D2Q9::Q; ++k) pop_.cur_base()[slot(k, p)] = equilibrium(k, rho, vx, vy);
}

void Fluid::set_time_scale(double scale, std::unique_ptr<CollideStream> next) {
  sweep_ = std::move(next);
  gx_ = scale * scale * gx0_, gy_ = scale * scale * gy0_;  // F_lat = F dt^2 / h (per unit mass)
  for (const auto& b : boundaries_) b->set_time_scale(scale);
}

void Fluid::rescale_time(double s, double scale, std::unique_ptr<CollideStream> next, double rho_ref,
                         const std::int32_t* skip) {
  if (swapped_) throw std::logic_error("Fluid::rescale_time: the populations are in the swapped (AA) layout");
  const auto before = sweep_->relaxation(), after = next->relaxation();
  TimeRescale t;
  t.s = s;
  t.c_even = after.plus / before.plus * s;       // lb/time_rescale.hpp: n+ ~ lambda+ grad u
  t.c_odd = after.minus / before.minus * s * s;  // n- (beyond its first moment) ~ lambda- s^2
  t.rho_ref = rho_ref;
  t.gx = gx_, t.gy = gy_;
  set_time_scale(scale, std::move(next));
  t.gx2 = gx_, t.gy2 = gy_;
  const int nx = lat_.nx(), ny = lat_.ny();
  double* base = pop_.cur_base();
#pragma omp parallel for schedule(static) if (lat_.cells() >= 16384)
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (skip && skip[std::size_t(i) + std::size_t(nx) * j] >= 0) continue;
      const std::size_t p = lat_.index(i, j);
      double f[D2Q9::Q];
      for (int k = 0; k < D2Q9::Q; ++k) f[k] = base[slot(k, p)];
      t.apply(f);
      for (int k = 0; k < D2Q9::Q; ++k) base[slot(k, p)] = f[k];
    }
}

double Fluid::max_speed(const std::int32_t* skip) const {
  const int nx = lat_.nx(), ny = lat_.ny();
  double u2max = 0;
#pragma omp parallel reduction(max : u2max) if (lat_.cells() >= 16384)
  {
    std::vector<Moments> row(static_cast<std::size_t>(nx));
#pragma omp for schedule(static)
    for (int j = 0; j < ny; ++j) {
      row_moments(j, row.data());
      for (int i = 0; i < nx; ++i) {
        if (skip && skip[std::size_t(i) + std::size_t(nx) * j] >= 0) continue;
        const Moments& m = row[std::size_t(i)];
        const double u2 = m.ux * m.ux + m.uy * m.uy;
        if (!(u2 <= u2max)) u2max = std::isnan(u2) ? INFINITY : u2;  // a non-finite node reads as infinitely fast
      }
    }
  }
  return std::sqrt(u2max);
}

double Fluid::mean_density(const std::int32_t* skip) const {
  const int nx = lat_.nx(), ny = lat_.ny();
  double sum = 0;
  long long count = 0;
  std::vector<Moments> row(static_cast<std::size_t>(nx));
  for (int j = 0; j < ny; ++j) {  // serial: the same sum, in the same order, for any thread count
    row_moments(j, row.data());
    for (int i = 0; i < nx; ++i) {
      if (skip && skip[std::size_t(i) + std::size_t(nx) * j] >= 0) continue;
      sum += row[std::size_t(i)].rho;
      ++count;
    }
  }
  return count ? sum / double(count) : 1.0;
}

void Fluid::step() {
  if (!in_place_) {
    sweep_->run(lat_, pop_.cur_base(), pop_.next_base(), gx_, gy_, density_out());
    for (const auto& b : boundaries_) b->apply(lat_, pop_.next_base(), gx_, gy_);
    pop_.swap();
  } else {
    // AA even step (!swapped_): collide in place; then the halo ghosts, so that the odd sweep (and
    // any reader of the post-stream state meanwhile) finds every population entering an edge node.
    // Odd step: the sweep back to the natural layout, then the boundaries as after a push sweep.
    step_in_place(!swapped_);
    swapped_ = !swapped_;
  }
  ++steps_;
}

void Fluid::keep_density(bool on) {
  if (!on)
    density_.clear();
  else if (density_.empty())
    density_.assign(lat_.padded_size(), 1.0);  // rewritten by every sweep before it is read
}

void Fluid::step_in_place(bool even) {
  double* f = pop_.cur_base();
  // Operators with a row-fused form run inside the sweep, row by row behind it (RowFusedBoundary::
  // apply_rows): the same arithmetic on the same values as after the sweep, with the rows in cache.
  const bool fuse = row_fusion_ && !fused_.empty();
  if (fuse)
    for (RowFusedBoundary* b : fused_) b->begin_rows(lat_);
  const CollideStream::RowHook rows = [&](int j0, int j1) {
    for (RowFusedBoundary* b : fused_) b->apply_rows(lat_, f, even, j0, j1);
  };
  sweep_->run_in_place(lat_, f, !even, gx_, gy_, fuse ? &rows : nullptr, density_out());
  for (std::size_t n = 0; n < boundaries_.size(); ++n) {
    Boundary& b = *boundaries_[n];
    if (fuse && fused_of_[n])
      fused_of_[n]->finish_rows(lat_, f, even);
    else if (even)
      b.fill_ghosts(lat_, f, gx_, gy_);
    else
      b.apply(lat_, f, gx_, gy_);
  }
}

void Fluid::unswap() {
  if (!swapped_) return;
  pop_.ensure_two();
  // Gather the natural layout of every node into the second array (a push sweep reads no halo).
  for (int k = 0; k < D2Q9::Q; ++k)
    for (int j = 0; j < lat_.ny(); ++j)
      for (int i = 0; i < lat_.nx(); ++i) {
        const std::size_t p = lat_.index(i, j);
        pop_.next(k)[p] = pop_.cur_base()[slot(k, p)];
      }
  pop_.swap();
  swapped_ = false;
}

namespace {
constexpr std::uint64_t kFluidStateTag = 0x4c42444546535432ull;  // "LBDEFST2"
template <class T>
void put(std::ostream& o, const T& v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
template <class T>
T get(std::istream& i) {
  T v{};
  if (!i.read(reinterpret_cast<char*>(&v), sizeof v)) throw std::runtime_error("fluid state: truncated stream");
  return v;
}
}  // namespace

void Fluid::save_state(std::ostream& out) const {
  const std::uint64_t count = std::uint64_t(D2Q9::Q) * lat_.padded_size();
  put(out, kFluidStateTag);
  put(out, std::int64_t(lat_.nx()));
  put(out, std::int64_t(lat_.ny()));
  put(out, std::int64_t(steps_));
  put(out, std::int64_t(in_place_ ? (swapped_ ? 2 : 1) : 0));  // storage and AA layout
  out.write(reinterpret_cast<const char*>(pop_.cur_base()), std::streamsize(count * sizeof(double)));
  if (!in_place_)  // the in-place scheme has one array
    out.write(reinterpret_cast<const char*>(pop_.next_base()), std::streamsize(count * sizeof(double)));
}

void Fluid::load_state(std::istream& in) {
  if (get<std::uint64_t>(in) != kFluidStateTag) throw std::runtime_error("fluid state: not a fluid state block");
  const auto nx = get<std::int64_t>(in), ny = get<std::int64_t>(in);
  if (nx != lat_.nx() || ny != lat_.ny())
    throw std::runtime_error("fluid state: lattice " + std::to_string(nx) + " x " + std::to_string(ny) +
                             " does not match the scene's " + std::to_string(lat_.nx()) + " x " + std::to_string(lat_.ny()));
  const auto steps = get<std::int64_t>(in);
  const auto layout = get<std::int64_t>(in);
  if (layout < 0 || layout > 2) throw std::runtime_error("fluid state: unknown storage layout");
  if ((layout != 0) != in_place_)
    throw std::runtime_error(std::string("fluid state: saved with ") + (layout ? "in-place" : "two-lattice") +
                             " storage, this fluid uses " + (in_place_ ? "in-place" : "two-lattice") + " storage");
  const std::uint64_t count = std::uint64_t(D2Q9::Q) * lat_.padded_size();
  for (double* buf : {pop_.cur_base(), in_place_ ? nullptr : pop_.next_base()})
    if (buf && !in.read(reinterpret_cast<char*>(buf), std::streamsize(count * sizeof(double))))
      throw std::runtime_error("fluid state: truncated stream");
  steps_ = steps;
  swapped_ = layout == 2;
}

void Fluid::populations(int i, int j, double f[D2Q9::Q]) const {
  const std::size_t p = lat_.index(i, j);
  for (int k = 0; k < D2Q9::Q; ++k) f[k] = pop_.cur_base()[slot(k, p)];
}

Moments Fluid::node(int i, int j) const {
  double f[D2Q9::Q];
  populations(i, j, f);
  double rho = 0;
  for (double v : f) rho += v;
  return moments(f, rho * gx_, rho * gy_);
}

void Fluid::row_moments(int j, Moments* out) const {
  const std::size_t p0 = lat_.index(0, j);
  const double* f[D2Q9::Q];
  for (int k = 0; k < D2Q9::Q; ++k) f[k] = pop_.cur_base() + slot(k, p0);  // a row in either layout
  for (int i = 0; i < lat_.nx(); ++i) {
    double fi[D2Q9::Q];
    for (int k = 0; k < D2Q9::Q; ++k) fi[k] = f[k][i];
    double rho = 0;
    for (double v : fi) rho += v;
    out[i] = moments(fi, rho * gx_, rho * gy_);  // as node(i, j)
  }
}

long long Fluid::first_unbounded(double u_limit, const std::int32_t* skip) const {
  const int nx = lat_.nx(), ny = lat_.ny();
  const double u2 = u_limit * u_limit;
  for (int j = 0; j < ny; ++j) {
    const std::size_t p0 = lat_.index(0, j);
    const double* f[D2Q9::Q];
    for (int k = 0; k < D2Q9::Q; ++k) f[k] = pop_.cur_base() + slot(k, p0);  // a row in either layout
    const std::int32_t* sk = skip ? skip + std::size_t(nx) * j : nullptr;
    int bad = 0;
    for (int i = 0; i < nx; ++i) {
      double rho = 0, jx = 0, jy = 0;
      for (int k = 0; k < D2Q9::Q; ++k) {  // moments, paper eq. 4
        rho += f[k][i];
        jx += D2Q9::ex[k] * f[k][i];
        jy += D2Q9::ey[k] * f[k][i];
      }
      jx += 0.5 * rho * gx_;  // Guo et al. (2002): u = (sum f e + F/2) / rho, F = rho g
      jy += 0.5 * rho * gy_;
      // NaN fails both comparisons, so a non-finite state counts as unbounded.
      const bool ok = rho > 0.0 && jx * jx + jy * jy < u2 * rho * rho;
      bad |= int(!ok && !(sk && sk[i] >= 0));
    }
    if (!bad) continue;
    for (int i = 0; i < nx; ++i) {  // the rare case: locate the node
      if (sk && sk[i] >= 0) continue;
      const Moments m = node(i, j);
      if (!(m.rho > 0.0 && m.ux * m.ux + m.uy * m.uy < u2)) return (long long)j * nx + i;
    }
  }
  return -1;
}

void Fluid::fields(MacroFields& out) const {
  const int nx = lat_.nx(), ny = lat_.ny();
  out.rho.resize(lat_.cells());
  out.ux.resize(lat_.cells());
  out.uy.resize(lat_.cells());
#pragma omp parallel if (lat_.cells() >= 16384)
  {
    std::vector<Moments> row(static_cast<std::size_t>(nx));
#pragma omp for schedule(static)
    for (int j = 0; j < ny; ++j) {
      row_moments(j, row.data());
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = std::size_t(i) + std::size_t(nx) * j;
        out.rho[c] = row[std::size_t(i)].rho;
        out.ux[c] = row[std::size_t(i)].ux;
        out.uy[c] = row[std::size_t(i)].uy;
      }
    }
  }
}

void Fluid::totals(double& mass, double& jx, double& jy) const {
  mass = jx = jy = 0.0;
  std::vector<Moments> row(static_cast<std::size_t>(lat_.nx()));
  for (int j = 0; j < lat_.ny(); ++j) {
    row_moments(j, row.data());
    for (const Moments& m : row) {
      mass += m.rho;
      jx += m.rho * m.ux;
      jy += m.rho * m.uy;
    }
  }
}

}  // namespace lbde::lb
