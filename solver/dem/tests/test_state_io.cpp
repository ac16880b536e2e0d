// Exact state I/O: run(n); save; load into a fresh engine; run(m) is bitwise identical to
// run(n + m), with 1 and 2 threads; a truncated or corrupted state throws std::runtime_error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dem/engine.hpp"
#include "test_helpers.hpp"

using namespace lbde::dem;
using lbde::dem::test_util::bitwise_equal;
using lbde::dem::test_util::add_hex_packing;
using lbde::dem::test_util::basic_material;

namespace {

std::string state_bytes(const Engine& e) {
  std::ostringstream o(std::ios::binary);
  e.save_state(o);
  return o.str();
}

void load_bytes(Engine& e, const std::string& s) {
  std::istringstream i(s, std::ios::binary);
  e.load_state(i);
}

// Everything observable, as raw bits (the state bytes compare the rest).
std::vector<double> observables(const Engine& e) {
  std::vector<double> s;
  for (auto span : {e.x(), e.y(), e.theta(), e.vx(), e.vy(), e.omega(), e.force_x(), e.force_y(), e.torque()})
    s.insert(s.end(), span.begin(), span.end());
  const Energies en = e.energies();
  s.insert(s.end(), {en.kinetic(), en.elastic(), en.dissipated_viscous, en.dissipated_friction,
                     en.dissipated_local_damping, en.released_bond_breakage, en.work_gravity, en.work_external,
                     en.work_boundaries, en.reference, en.balance_residual, double(en.n_contacts), double(en.n_bonds),
                     double(en.bonds_broken_tensile), double(en.bonds_broken_shear), double(en.step), en.time});
  for (const ContactInfo& c : e.contacts()) s.insert(s.end(), {double(c.i), double(c.j), c.overlap, c.fn, c.fs});
  for (const BondBreakEvent& b : e.bond_breaks()) s.insert(s.end(), {double(b.step), b.time, double(b.i), double(b.j)});
  for (std::size_t w = 0; w < e.wall_count(); ++w) s.insert(s.end(), {e.wall_force_x(w), e.wall_force_y(w), e.wall(w).py});
  s.push_back(double(e.stats().neighbour_rebuilds));
  return s;
}

MaterialParams bonded_material() {
  MaterialParams m = basic_material(1e8, 0.4, 25.0, -20.0, 20.0);  // weak bonds: many break under the load
  m.restitution = 0.5;
  m.local_damping = 0.1;
  return m;
}

// Bonded packing loaded by a descending top wall and gravity, with an imposed disk, an external
// load, agitation: bonds break, contacts start and end, the neighbour list is rebuilt.
struct BondedScene {
  static constexpr int kNx = 100, kNy = 100;  // 1e4 disks: the passes run in parallel with 2 threads
  static Engine make(int threads) {
    EngineOptions o;
    o.num_threads = threads;
    Engine e(bonded_material(), o);
    add_hex_packing(e, kNx, kNy, 0.005, 2650.0, -0.05, 0.08, 5);
    e.bond_touching(0.0);
    e.add_wall(Wall::bottom(-0.01));
    e.add_wall(Wall::left(-0.01));
    e.add_wall(Wall::right(1.01));
    Wall top = Wall::top(0.01 * std::sqrt(3.0) / 2.0 * (kNy - 1) + 0.0056);  // just above the top row (r <= 0.0054)
    top.vy = -1.0;  // the load: compresses the packing
    e.add_wall(top);
    e.set_gravity(0.0, -9.81);
    for (std::size_t i = 0; i < e.size(); i += 7) e.set_velocity(i, 0.1, -0.3);
    e.set_imposed_velocity(5, 0.0, 0.5, 1.0);
    e.set_external_force(42, 2.0, 3.0, 1e-3);  // N, N m (weight of a disk ~ 2 N)
    return e;
  }
  static double dt(const Engine& e) { return 0.5 * e.critical_time_step().dt_allowed; }
};

// Elastic-dashpot gas in a box: collisions start and end every step, frequent rebuilds.
struct GasScene {
  static Engine make(int threads) {
    MaterialParams m = basic_material(1e8, 0.4, 15.0);  // overlaps ~6 % of r at 1 m/s
    m.restitution = 0.8;
    EngineOptions o;
    o.num_threads = threads;
    Engine e(m, o);
    std::mt19937 gen(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0), rr(0.8, 1.2);
    const int n = 30;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        e.add_disk({0.03 * i, 0.03 * j, 0.01 * rr(gen), 2650.0, u(gen), u(gen), 10.0 * u(gen), 0.0, Motion::free});
    e.add_wall(Wall::bottom(-0.02));
    e.add_wall(Wall::top(0.03 * n));
    e.add_wall(Wall::left(-0.02));
    e.add_wall(Wall::right(0.03 * n));
    return e;
  }
  static double dt(const Engine& e) { return 0.5 * e.critical_time_step().dt_allowed; }
};

// run(n); save; load into a fresh engine with `threads_b`; run(m)  vs  run(n + m) with `threads_a`.
template <class Scene>
void expect_exact_restart(long n, long m, int threads_a, int threads_b, bool expect_breaks_after) {
  Engine a = Scene::make(threads_a);
  const double dt = Scene::dt(a);
  a.run(n, dt);
  const std::string saved = state_bytes(a);
  const auto breaks_at_save = a.bond_breaks().size();
  const auto rebuilds_at_save = a.stats().neighbour_rebuilds;
  const std::vector<double> at_save = observables(a);
  a.run(m, dt);

  EngineOptions o;
  o.num_threads = threads_b;
  Engine b(a.material(), o);  // fresh: no disks, no walls
  load_bytes(b, saved);
  EXPECT_EQ(b.step_count(), n);
  EXPECT_TRUE(bitwise_equal(observables(b), at_save)) << "outputs right after the load differ";
  b.run(m, dt);

  EXPECT_TRUE(bitwise_equal(observables(a), observables(b)));
  EXPECT_EQ(state_bytes(a), state_bytes(b)) << "the complete states differ";
  EXPECT_GT(a.stats().neighbour_rebuilds, rebuilds_at_save) << "no rebuild after the restart: scene too quiet";
  if (expect_breaks_after) {
    EXPECT_GT(breaks_at_save, 0u) << "no bond broke before the save";
    EXPECT_GT(a.bond_breaks().size(), breaks_at_save) << "no bond broke after the restart";
  }
}

}  // namespace

TEST(StateIO, BondedPackingUnderLoadRestartsExactlyOneThread) {
  expect_exact_restart<BondedScene>(120, 120, 1, 1, true);
}

TEST(StateIO, BondedPackingUnderLoadRestartsExactlyTwoThreads) {
  expect_exact_restart<BondedScene>(120, 120, 2, 2, true);
}

TEST(StateIO, BondedPackingRestartAcrossThreadCounts) {
  expect_exact_restart<BondedScene>(120, 60, 1, 2, true);
}

TEST(StateIO, GasRestartsExactly) {
  expect_exact_restart<GasScene>(400, 400, 1, 1, false);
  expect_exact_restart<GasScene>(400, 400, 2, 2, false);
}

TEST(StateIO, RestartsAtEveryStepOfAShortRun) {
  // save and restore at each step (whatever the neighbour-list, contact and bond state)
  Engine ref = GasScene::make(1);
  const double dt = GasScene::dt(ref);
  Engine chain = GasScene::make(1);
  for (int s = 0; s < 60; ++s) {
    ref.step(dt);
    Engine next(chain.material(), chain.options());
    load_bytes(next, state_bytes(chain));
    next.step(dt);
    chain = std::move(next);
  }
  EXPECT_EQ(state_bytes(ref), state_bytes(chain));
}

TEST(StateIO, SaveBeforeTheFirstStepAndAfterEdits) {
  // states not yet evaluated (fresh build, then edits) carry their pending flags
  Engine a = BondedScene::make(1);
  const double dt = BondedScene::dt(a);
  Engine b(a.material(), a.options());
  load_bytes(b, state_bytes(a));
  a.run(30, dt);
  b.run(30, dt);
  EXPECT_EQ(state_bytes(a), state_bytes(b));
  MaterialParams m = a.material();
  m.restitution = 0.3;  // edits: material, velocity, position, external load, removal
  for (Engine* e : {&a, &b}) {
    e->set_material(m);
    e->set_velocity(100, 0.2, 0.0);
    e->set_position(200, e->x()[200] + 1e-5, e->y()[200]);
    e->set_external_force(300, 0.0, 50.0, 0.0);
    e->remove_disk(400);
  }
  Engine c(bonded_material(), a.options());  // constructed with the original material: restored from the state
  load_bytes(c, state_bytes(a));
  EXPECT_EQ(c.material().restitution, 0.3);
  a.run(30, dt);
  c.run(30, dt);
  EXPECT_TRUE(bitwise_equal(observables(a), observables(c)));
  EXPECT_EQ(state_bytes(a), state_bytes(c));
}

TEST(StateIO, RoundTripIsIdentity) {
  Engine a = GasScene::make(1);
  a.run(50, GasScene::dt(a));
  const std::string s = state_bytes(a);
  Engine b(a.material(), a.options());
  load_bytes(b, s);
  EXPECT_EQ(state_bytes(b), s);
  EXPECT_EQ(std::memcmp(s.data(), "LBDEDEMS", 8), 0) << "magic header";
}

namespace {
Engine small_engine() {
  MaterialParams m = basic_material(1e6, 0.4, 20.0, -1.0, 1.0);
  m.restitution = 0.7;
  Engine e(m);
  add_hex_packing(e, 5, 4, 0.01, 2650.0, -0.01, 0.03, 3);
  e.bond_touching(0.0);
  e.add_wall(Wall::bottom(-0.011));
  e.set_gravity(0.0, -9.81);
  e.run(20, 0.5 * e.critical_time_step().dt_allowed);
  return e;
}

// Loading `bytes` must throw std::runtime_error with a "load_state" message and leave `e` as it was.
void expect_refused(Engine& e, const std::string& bytes, const std::string& what) {
  const std::string before = state_bytes(e);
  try {
    load_bytes(e, bytes);
    ADD_FAILURE() << what << ": no exception";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("dem: load_state: "), std::string::npos) << what << ": " << ex.what();
  } catch (...) {
    ADD_FAILURE() << what << ": not a std::runtime_error";
  }
  EXPECT_EQ(state_bytes(e), before) << what << ": the engine changed";
}
}  // namespace

TEST(StateIO, TruncatedStreamThrowsAtEveryLength) {
  const std::string s = state_bytes(small_engine());
  Engine target = small_engine();
  target.step(1e-6);  // differs from the saved one: a partial load would show
  for (std::size_t len = 0; len < s.size(); ++len) expect_refused(target, s.substr(0, len), "length " + std::to_string(len));
}

TEST(StateIO, CorruptedByteThrowsAtEveryPosition) {
  const std::string s = state_bytes(small_engine());
  Engine target = small_engine();
  for (std::size_t pos = 0; pos < s.size(); ++pos) {
    std::string c = s;
    c[pos] = static_cast<char>(c[pos] ^ 0x5a);
    expect_refused(target, c, "byte " + std::to_string(pos));
  }
}

TEST(StateIO, MessagesNameTheProblem) {
  Engine e = small_engine();
  const std::string s = state_bytes(e);
  auto message = [&](const std::string& bytes, Engine& target) {
    try {
      load_bytes(target, bytes);
    } catch (const std::runtime_error& ex) {
      return std::string(ex.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(s.substr(0, s.size() / 2), e).find("truncated"), std::string::npos);
  std::string bad = s;
  bad[0] = 'X';
  EXPECT_NE(message(bad, e).find("magic"), std::string::npos);
  bad = s;
  bad[8] = static_cast<char>(bad[8] + 1);  // version
  EXPECT_NE(message(bad, e).find("version"), std::string::npos);
  bad = s;
  bad[s.size() - 13] = static_cast<char>(bad[s.size() - 13] ^ 1);  // last payload byte (then "ENDS" and the checksum)
  EXPECT_NE(message(bad, e).find("checksum"), std::string::npos);
  EngineOptions other = e.options();
  other.thickness = 2.0;
  Engine different(e.material(), other);
  EXPECT_NE(message(s, different).find("thickness"), std::string::npos);
  EXPECT_NE(message("", e).find("truncated"), std::string::npos);
}

TEST(StateIO, ParticleArrayListIsComplete) {
  Particles p;
  int n = 0;
  Particles::for_each_array(p, [&](const char*, auto&) { ++n; });
  EXPECT_EQ(n, Particles::kArrays);
}
