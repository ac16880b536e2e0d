#pragma once
// The one converter between physical SI units (scene files, outputs) and lattice units (inside the
// solver). Lattice units: h = 1, dt = 1, rho0 = 1, so C = h/dt = 1.
#include <cmath>
#include <stdexcept>
#include <string>

namespace lbde::units {

class UnitConverter {
 public:
  // h [m]: lattice step; nu [m^2/s]: kinematic viscosity; lambda: BGK relaxation time; rho0 [kg/m^3].
  UnitConverter(double h, double nu, double lambda, double rho0)
      : h_(h), nu_(nu), lambda_(lambda), rho0_(rho0) {
    if (!(lambda > 0.5)) throw std::invalid_argument("lambda must be > 1/2 (viscosity would be <= 0)");
    if (!(h > 0) || !(nu > 0) || !(rho0 > 0)) throw std::invalid_argument("h, nu and rho0 must be > 0");
    nu_lat_ = (lambda - 0.5) / 3.0;  // nu = (lambda - 1/2) C h / 3, paper section 2.2
    dt_ = nu_lat_ * h * h / nu;      // the same relation solved for dt with C = h/dt
  }
  // The converter of the same fluid and lattice at `scale` times this one's LB step (an adaptive
  // step, h and nu fixed): nu = (lambda - 1/2) h^2 / (3 dt) (paper 2.2) kept, so lambda - 1/2 and the
  // lattice viscosity scale with the step. scale = 1 gives this converter's values bit for bit.
  UnitConverter rescaled(double scale) const {
    if (!(scale > 0) || !std::isfinite(scale)) throw std::invalid_argument("the LB step's scale must be > 0 and finite");
    UnitConverter c = *this;
    c.dt_ = dt_ * scale;
    c.nu_lat_ = nu_lat_ * scale;
    c.lambda_ = 0.5 + scale * (lambda_ - 0.5);
    return c;
  }
  double h() const { return h_; }
  double dt() const { return dt_; }
  double nu() const { return nu_; }
  double rho0() const { return rho0_; }
  double lambda() const { return lambda_; }
  double nu_lattice() const { return nu_lat_; }
  double lattice_speed() const { return h_ / dt_; }          // C = h / dt (paper eq. 1)
  double sound_speed() const { return lattice_speed() / std::sqrt(3.0); }  // c_s = C / sqrt(3)

  double length_to_lattice(double x) const { return x / h_; }
  double length_to_si(double x) const { return x * h_; }
  double time_to_si(double steps) const { return steps * dt_; }
  double time_to_lattice(double t) const { return t / dt_; }
  double velocity_to_lattice(double u) const { return u * dt_ / h_; }
  double velocity_to_si(double u) const { return u * h_ / dt_; }
  double acceleration_to_lattice(double g) const { return g * dt_ * dt_ / h_; }
  double acceleration_to_si(double g) const { return g * h_ / (dt_ * dt_); }
  double density_to_si(double rho) const { return rho * rho0_; }
  // Gauge pressure p = c_s^2 (rho - rho0)   (paper, equation of state after eq. 4)
  double pressure_to_si(double rho) const { return (rho - 1.0) * rho0_ * sound_speed() * sound_speed(); }
  double pressure_to_density(double p) const { return 1.0 + p / (rho0_ * sound_speed() * sound_speed()); }
  // 2D force per unit depth [N/m]: lattice force unit rho0 h^2 (mass per depth) * h / dt^2.
  double force_per_depth_to_si(double f) const { return f * rho0_ * h_ * h_ * h_ / (dt_ * dt_); }
  double force_per_depth_to_lattice(double f) const { return f * dt_ * dt_ / (rho0_ * h_ * h_ * h_); }
  // 2D torque per unit depth [N m / m].
  double torque_per_depth_to_si(double t) const { return force_per_depth_to_si(t) * h_; }
  // 2D mass per unit depth [kg/m] of a lattice mass.
  double mass_per_depth_to_si(double m) const { return m * rho0_ * h_ * h_; }

 private:
  double h_, nu_, lambda_, rho0_, nu_lat_, dt_;
};

}  // namespace lbde::units
