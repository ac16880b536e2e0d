// The adaptive LB step (run.max_mach, run.step_changes): the converter at another step, a node
// carried across a change (lb/time_rescale.hpp), the step control's decisions, and a model whose
// step changes: moments, mass, the fixed-step path untouched, and a checkpoint across a change.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "lb/equilibrium.hpp"
#include "lb/time_rescale.hpp"
#include "scene/scene.hpp"
#include "sim/model.hpp"
#include "sim/step_control.hpp"
#include "units/unit_converter.hpp"

namespace {

using namespace lbde;
using lb::D2Q9;

TEST(AdaptiveStep, ConverterRescaledKeepsViscosity) {
  const units::UnitConverter uc(5e-5, 1e-6, 1.1, 1000.0);
  const auto same = uc.rescaled(1.0);
  EXPECT_EQ(same.dt(), uc.dt());
  EXPECT_EQ(same.lambda(), uc.lambda());
  EXPECT_EQ(same.nu_lattice(), uc.nu_lattice());
  const auto half = uc.rescaled(0.5);
  EXPECT_DOUBLE_EQ(half.dt(), 0.5 * uc.dt());
  EXPECT_DOUBLE_EQ(half.lambda() - 0.5, 0.5 * (uc.lambda() - 0.5));
  // nu = (lambda - 1/2) h^2 / (3 dt) (paper 2.2) at both steps
  EXPECT_NEAR((half.lambda() - 0.5) * half.h() * half.h() / (3.0 * half.dt()), uc.nu(), 1e-18);
  // the physical pressure of a lattice density: rho - 1 scales with s^2
  EXPECT_NEAR(half.pressure_to_si(1.0 + 0.25 * 1e-3), uc.pressure_to_si(1.0 + 1e-3), 1e-12 * uc.pressure_to_si(1.0 + 1e-3));  // (1 + x) - 1 round-off
}

// A node with an equilibrium part and non-equilibrium parts of both parities, under a body force
// (any populations do: the rescale splits them about f^eq of their own moments).
void sample_node(double f[D2Q9::Q], double gx, double gy) {
  const double rho = 1.002, ux = 0.03, uy = -0.01;
  const double neq[D2Q9::Q] = {-3e-5, 1e-4, -2e-4, 0.7e-4, -1.5e-4, 3e-5, -4e-5, 2e-5, -5e-5};
  for (int k = 0; k < D2Q9::Q; ++k) f[k] = lb::equilibrium(k, rho, ux - 0.5 * gx, uy - 0.5 * gy) + neq[k];
}

void moments(const double f[D2Q9::Q], double gx, double gy, double& rho, double& ux, double& uy) {
  double jx = 0, jy = 0;
  rho = 0;
  for (int k = 0; k < D2Q9::Q; ++k) rho += f[k], jx += f[k] * D2Q9::ex[k], jy += f[k] * D2Q9::ey[k];
  ux = (jx + 0.5 * rho * gx) / rho, uy = (jy + 0.5 * rho * gy) / rho;
}

TEST(AdaptiveStep, NodeMomentsFollowTheScaling) {
  const double gx = 2e-6, gy = -1e-6, s = 0.4, rho_ref = 1.0005;
  double f[D2Q9::Q];
  sample_node(f, gx, gy);
  double rho, ux, uy;
  moments(f, gx, gy, rho, ux, uy);
  lb::TimeRescale t{s, 0.7 * s, 1.3 * s * s, rho_ref, gx, gy, s * s * gx, s * s * gy};
  t.apply(f);
  double rho2, ux2, uy2;
  moments(f, s * s * gx, s * s * gy, rho2, ux2, uy2);
  EXPECT_NEAR(rho2 - rho_ref, s * s * (rho - rho_ref), 1e-15);
  EXPECT_NEAR(ux2, s * ux, 1e-15);  // the Guo velocity (j + F/2) / rho, exactly s u
  EXPECT_NEAR(uy2, s * uy, 1e-15);
}

TEST(AdaptiveStep, NodeRoundTripRestoresThePopulations) {
  const double gx = 2e-6, gy = -1e-6, s = 0.25, ce = 0.6, co = 1.7;
  double f[D2Q9::Q], f0[D2Q9::Q];
  sample_node(f, gx, gy);
  for (int k = 0; k < D2Q9::Q; ++k) f0[k] = f[k];
  lb::TimeRescale there{s, ce * s, co * s * s, 1.0, gx, gy, s * s * gx, s * s * gy};
  lb::TimeRescale back{1 / s, 1 / (ce * s), 1 / (co * s * s), 1.0, s * s * gx, s * s * gy, gx, gy};
  there.apply(f);
  back.apply(f);
  for (int k = 0; k < D2Q9::Q; ++k) EXPECT_NEAR(f[k], f0[k], 2e-15) << "population " << k;
}

scene::RunSpec bounded(double bound) {
  scene::RunSpec r;
  r.max_mach = bound;
  r.mach_every = 1;
  return r;
}

TEST(AdaptiveStep, ControlLowersAboveTheBoundAndWaitsBeforeRaising) {
  sim::StepControl c(bounded(0.1), 20, 1e-4);
  EXPECT_EQ(c.n(), 20);
  EXPECT_EQ(c.after_look(0.09), 20);  // below 0.95 B: kept (and n is already n_max)
  // 0.2 > 0.95 B: to floor(20 x 0.085 / 0.2) = 8, where M becomes 0.08
  const long long n = c.after_look(0.2);
  EXPECT_EQ(n, 8);
  c.changed(n);
  // Slow flow right after a lowering: no raise within kLockLooks looks.
  for (int k = 0; k < sim::StepControl::kLockLooks; ++k) EXPECT_EQ(c.after_look(0.02), 8);
  // Then up to floor(8 x 0.08 / 0.02) = 32, capped at 20.
  EXPECT_EQ(c.after_look(0.02), 20);
  // Just above 0.95 B lowers by at least one.
  c.changed(20);
  EXPECT_EQ(c.after_look(0.0951), 17);  // floor(20 x 0.085 / 0.0951) = 17
  EXPECT_EQ(c.changes(), 2);
  EXPECT_EQ(c.n_min_seen(), 8);
}

TEST(AdaptiveStep, ControlWarnsOnceAtTheSmallestStep) {
  sim::StepControl c(bounded(0.1), 4, 1e-4);
  c.changed(c.after_look(1.0));
  EXPECT_EQ(c.n(), 1);
  EXPECT_EQ(c.after_look(0.5), 1);
  EXPECT_TRUE(c.warn_now(0.5));
  EXPECT_FALSE(c.warn_now(0.5));
  EXPECT_EQ(c.looks_over_bound(), 2);
}

TEST(AdaptiveStep, ScheduleGivesTheStepOfEachTime) {
  scene::RunSpec r;
  r.step_changes = {{1.0, 2}, {2.0, 5}};
  sim::StepControl c(r, 5, 0.1);
  EXPECT_FALSE(c.bounded());
  EXPECT_EQ(c.scheduled(0.0), 5);
  EXPECT_EQ(c.scheduled(0.96), 2);  // within half a unit of the change
  EXPECT_EQ(c.scheduled(1.5), 2);
  EXPECT_EQ(c.scheduled(2.5), 5);
}

// A periodic box with a decaying shear wave (TRT), the step changed by a schedule.
std::string shear_scene(const std::string& run) {
  return R"(
[domain]
lx = 1.6e-3
ly = 1.6e-3
h = 1.0e-4
[fluid]
nu = 1.0e-6
pressure = 0.001
velocity_wave = [2.0e-4, 1.0e-4]
[collision]
model = "trt"
lambda = 0.9
magic = 0.16
[force]
acceleration = [1.0e-3, 0.0]
[boundary.left]
type = "periodic"
[boundary.right]
type = "periodic"
[boundary.bottom]
type = "periodic"
[boundary.top]
type = "periodic"
[run]
)" + run + "\n";
}

double mass(const sim::Model& m) {
  double mm, jx, jy;
  m.fluid()->totals(mm, jx, jy);
  return mm;
}

TEST(AdaptiveStep, ModelChangeKeepsMassAndPhysicalVelocity) {
  // a schedule whose only change lies beyond the run: the step is adaptive, set by hand below
  const auto sc = scene::load_scene_text(shear_scene("steps = 40\ndt_divisions = 4\nstep_changes = [{time = 100.0, n = 4}]"), "shear.toml");
  sim::Model m(sc, 1);
  for (int k = 0; k < 20; ++k) m.step();
  const double m0 = mass(m);
  const auto u0 = m.fluid()->node(3, 5);
  const double dt0 = m.dt(), t0 = m.time();
  m.set_lb_step(1);
  EXPECT_DOUBLE_EQ(m.dt(), 0.25 * dt0);
  EXPECT_EQ(m.time(), t0);
  EXPECT_NEAR(mass(m), m0, 1e-12 * m0);  // periodic box: deviations scale about the mean density
  const auto u1 = m.fluid()->node(3, 5);
  EXPECT_NEAR(u1.ux, 0.25 * u0.ux, 1e-15);
  EXPECT_NEAR(u1.uy, 0.25 * u0.uy, 1e-15);
  EXPECT_NEAR(m.units()->lambda() - 0.5, 0.25 * 0.4, 1e-15);
}

TEST(AdaptiveStep, FixedStepSceneHasNoControl) {
  const auto sc = scene::load_scene_text(shear_scene("steps = 4"), "shear.toml");
  sim::Model m(sc, 1);
  EXPECT_EQ(m.step_control(), nullptr);
  EXPECT_THROW(m.set_lb_step(1), std::logic_error);
}

std::string bytes_of(const sim::Model& m) {
  std::ostringstream o(std::ios::binary);
  m.save_state(o);
  return o.str();
}

TEST(AdaptiveStep, CheckpointAcrossAChangeResumesBitwise) {
  const std::string run = "steps = 60\ndt_divisions = 4\nstep_changes = [{time = 0.01, n = 2}, {time = 0.03, n = 3}]";
  const auto sc = scene::load_scene_text(shear_scene(run), "shear.toml");
  sim::Model a(sc, 1);
  for (int k = 0; k < 15; ++k) a.step();  // past the first change
  ASSERT_EQ(a.step_control()->n(), 2);
  std::istringstream in(bytes_of(a), std::ios::binary);
  sim::Model b(sc, 1);
  b.load_state(in);
  EXPECT_EQ(b.dt(), a.dt());
  EXPECT_EQ(b.time(), a.time());
  for (int k = 0; k < 30; ++k) a.step(), b.step();  // across the second change
  EXPECT_EQ(a.step_control()->n(), 3);
  EXPECT_EQ(bytes_of(a), bytes_of(b));
}

}  // namespace
