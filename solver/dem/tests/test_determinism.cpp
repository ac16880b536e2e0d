// Bitwise reproducibility: same input and thread count, and 1 vs 2 threads.
#include <gtest/gtest.h>

#include <vector>

#include "dem/engine.hpp"
#include "test_helpers.hpp"

using namespace lbde::dem;
using lbde::dem::test_util::bitwise_equal;
using lbde::dem::test_util::add_hex_packing;
using lbde::dem::test_util::basic_material;

namespace {

std::vector<double> run_scene(int threads) {
  MaterialParams m = basic_material(1e8, 0.4, 25.0, -20.0, 20.0);  // weak bonds: many break
  m.restitution = 0.5;
  m.local_damping = 0.1;
  EngineOptions o;
  o.num_threads = threads;
  Engine e(m, o);
  add_hex_packing(e, 100, 100, 0.005, 2650.0, -0.05, 0.08, 5);  // 1e4 disks: parallel passes, many blocks
  e.bond_touching(0.0);
  e.add_wall(Wall::bottom(-0.01));
  e.add_wall(Wall::left(-0.01));
  e.add_wall(Wall::right(1.01));  // (walls close to the packing: ~400 wall rows)
  e.set_gravity(0.0, -9.81);
  for (std::size_t i = 0; i < e.size(); i += 7) e.set_velocity(i, 0.1, -0.3);  // agitation
  e.run(300, 0.5 * e.critical_time_step().dt_allowed);
  std::vector<double> s;
  for (auto span : {e.x(), e.y(), e.vx(), e.vy(), e.omega(), e.theta(), e.force_x(), e.torque()})
    s.insert(s.end(), span.begin(), span.end());
  const auto en = e.energies();
  s.insert(s.end(), {en.kinetic(), en.elastic(), en.dissipated_friction, en.dissipated_viscous,
                     en.dissipated_local_damping, en.work_gravity, double(en.n_bonds), double(en.bonds_broken_shear),
                     double(en.bonds_broken_tensile), e.wall_force_y(0)});
  EXPECT_GT(en.bonds_broken_shear + en.bonds_broken_tensile, 0);
  return s;
}

}  // namespace

TEST(Determinism, SameInputSameBits) {
  const auto a = run_scene(1), b = run_scene(1);
  EXPECT_TRUE(bitwise_equal(a, b));
}

TEST(Determinism, OneAndTwoThreadsIdentical) {
  const auto a = run_scene(1), b = run_scene(2);
  EXPECT_TRUE(bitwise_equal(a, b));
}
