// lbde_rotating_reference: analytic transients of rotating circular walls (GSL), for the
// rotating_walls case. One JSON object on stdout; lengths in units of the radius a, times in
// a^2 / nu, velocities in Omega a, torques in the steady value.
//
//   lbde_rotating_reference cylinder --times t1,t2,... --radii r1,r2,...
//       a cylinder of radius a impulsively rotated at Omega in unbounded fluid at rest: Weber's
//       transform (Carslaw & Jaeger, Conduction of Heat in Solids, 2nd ed. 1959, sec. 13.6 for the
//       heat analogue; Batchelor 1967 sec. 4.3 for the steady vortex):
//         u(r, t) = a/r + (2/pi) int_0^inf exp(-s^2 t) [J1(s r) Y1(s) - Y1(s r) J1(s)] / (J1(s)^2 + Y1(s)^2) ds / s
//       torque per unit depth T(t) = 4 pi mu Omega a^2 [1 + (2/pi^2) int_0^inf exp(-s^2 t) / (s (J1(s)^2 + Y1(s)^2)) ds]
//       (from the wall stress r d(u/r)/dr at r = a and the Wronskian J2 Y1 - J1 Y2 = 2/(pi x)).
//   lbde_rotating_reference drum --times ... --radii ... [--terms N]
//       spin-up of fluid in a drum of radius a impulsively rotated at Omega:
//         u(r, t) = r + 2 sum_n J1(j_n r) / (j_n J0(j_n)) exp(-j_n^2 t),  j_n the zeros of J1
//       (the Fourier-Bessel series of -r: int_0^1 r^2 J1(j r) dr = J2(j)/j, J2(j_n) = -J0(j_n))
//       (gsl_sf_bessel_zero_J1; Batchelor 1967 sec. 4.3 for the diffusion of vorticity); torque on
//       the wall T(t)/(4 pi mu Omega a^2) = sum_n exp(-j_n^2 t) (the wall stress r d(u/r)/dr at r = 1
//       of each term is 2 exp(-j_n^2 t), since J1'(j_n) = J0(j_n) where J1(j_n) = 0).
//   lbde_rotating_reference couette --b B --times ... --radii ... [--terms N]
//       start-up of circular Couette flow, inner radius 1 rotating, outer b fixed: eigenvalues l_n,
//       the roots of J1(l) Y1(l b) - J1(l b) Y1(l) (bracketed on a grid, refined by GSL's Brent
//       solver); the steady torque 4 pi mu Omega a^2 b^2 / (b^2 - a^2). With u_s = (b^2/r - r)/(b^2 - 1)
//       and phi_n(r) = J1(l_n r) Y1(l_n) - J1(l_n) Y1(l_n r) (phi_n(1) = phi_n(b) = 0):
//         u(r, t) = u_s(r) - sum_n c_n phi_n(r) exp(-l_n^2 t),  c_n = (int_1^b r u_s phi_n) / (int_1^b r phi_n^2)
//       int r u_s phi_n = phi_n'(1) / l_n^2 = -2 / (pi l_n^2) (Green's identity and the Wronskian
//       J1 Y1' - J1' Y1 = 2 / (pi x)), int r phi_n^2 = (b^2 phi_n'(b)^2 - phi_n'(1)^2) / (2 l_n^2)
//       (Lommel's integral, Watson 1944 sec. 5.11); torques in 4 pi mu Omega a^2 from -r d(u/r)/dr / 2
//       at r = 1 (inner) and -b^2 d(u/r)/dr / 2 ... at r = b (outer): inner b^2/(b^2 - 1) - (1/pi) sum c_n e_n,
//       outer b^2/(b^2 - 1) + (b^2/2) sum c_n phi_n'(b) e_n, e_n = exp(-l_n^2 t).
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_bessel.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stod(item));
  return out;
}

struct Integrand {
  double t, r;
};

double weber_denominator(double s) {
  const double j = gsl_sf_bessel_J1(s), y = gsl_sf_bessel_Y1(s);
  return j * j + y * y;
}

// exp(-s^2 t) / (s (J1^2 + Y1^2)): the torque integrand.
double torque_integrand(double s, void* p) {
  const auto* q = static_cast<Integrand*>(p);
  if (s <= 0) return 0.0;
  return std::exp(-s * s * q->t) / (s * weber_denominator(s));
}

// exp(-s^2 t) [J1(s r) Y1(s) - Y1(s r) J1(s)] / (s (J1^2 + Y1^2)): the velocity integrand.
double velocity_integrand(double s, void* p) {
  const auto* q = static_cast<Integrand*>(p);
  if (s <= 0) return 0.0;
  const double num = gsl_sf_bessel_J1(s * q->r) * gsl_sf_bessel_Y1(s) - gsl_sf_bessel_Y1(s * q->r) * gsl_sf_bessel_J1(s);
  return std::exp(-s * s * q->t) * num / (s * weber_denominator(s));
}

double integrate(double (*f)(double, void*), Integrand q, double& abserr) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(20000);
  gsl_function F{f, &q};
  double result = 0;
  // Semi-infinite range; the integrand decays as exp(-s^2 t).
  const int rc = gsl_integration_qagiu(&F, 0.0, 1e-13, 1e-11, 20000, w, &result, &abserr);
  gsl_integration_workspace_free(w);
  if (rc) throw std::runtime_error(std::string("GSL integration: ") + gsl_strerror(rc));
  return result;
}

nlohmann::json cylinder(const std::vector<double>& times, const std::vector<double>& radii) {
  nlohmann::json rows = nlohmann::json::array();
  for (double t : times) {
    double e1 = 0, e2 = 0;
    const double torque = 1.0 + 2.0 / (M_PI * M_PI) * integrate(torque_integrand, {t, 1.0}, e1);
    nlohmann::json u = nlohmann::json::array();
    for (double r : radii) u.push_back(1.0 / r + 2.0 / M_PI * integrate(velocity_integrand, {t, r}, e2));
    rows.push_back({{"t", t}, {"torque", torque}, {"torque_abserr", 2.0 / (M_PI * M_PI) * e1}, {"u", u}});
  }
  return {{"problem", "cylinder"}, {"radii", radii}, {"rows", rows}};
}

nlohmann::json drum(const std::vector<double>& times, const std::vector<double>& radii, int terms) {
  std::vector<double> zeros;
  for (int n = 1; n <= terms; ++n) zeros.push_back(gsl_sf_bessel_zero_J1(n));  // j_n > 0
  nlohmann::json rows = nlohmann::json::array();
  for (double t : times) {
    nlohmann::json u = nlohmann::json::array();
    for (double r : radii) {
      double s = r;  // rigid rotation, plus the decaying modes (J0(j_n) < 0 for odd n: they slow it)
      for (double j : zeros) s += 2.0 * gsl_sf_bessel_J1(j * r) / (j * gsl_sf_bessel_J0(j)) * std::exp(-j * j * t);
      u.push_back(s);
    }
    double torque = 0;  // sum_n exp(-j_n^2 t)
    for (double j : zeros) torque += std::exp(-j * j * t);
    rows.push_back({{"t", t}, {"u", u}, {"torque", torque}});
  }
  return {{"problem", "drum"}, {"radii", radii}, {"zeros", zeros}, {"rows", rows}};
}

struct CouetteArgs {
  double b;
};
double couette_char(double l, void* p) {  // J1(l) Y1(l b) - J1(l b) Y1(l)
  const double b = static_cast<CouetteArgs*>(p)->b;
  return gsl_sf_bessel_J1(l) * gsl_sf_bessel_Y1(l * b) - gsl_sf_bessel_J1(l * b) * gsl_sf_bessel_Y1(l);
}

// d/dx of J1 and Y1: Z1'(x) = Z0(x) - Z1(x) / x (Abramowitz & Stegun 9.1.27).
double dJ1(double x) { return gsl_sf_bessel_J0(x) - gsl_sf_bessel_J1(x) / x; }
double dY1(double x) { return gsl_sf_bessel_Y0(x) - gsl_sf_bessel_Y1(x) / x; }

nlohmann::json couette(double b, int terms, const std::vector<double>& times, const std::vector<double>& radii) {
  CouetteArgs ca{b};
  gsl_function F{couette_char, &ca};
  std::vector<double> roots;
  const double dl = M_PI / (b - 1) / 20;  // roots are about pi / (b - 1) apart
  double lo = dl, flo = couette_char(lo, &ca);
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  while (int(roots.size()) < terms) {
    const double hi = lo + dl, fhi = couette_char(hi, &ca);
    if ((flo < 0) != (fhi < 0)) {
      gsl_root_fsolver_set(s, &F, lo, hi);
      double x = 0.5 * (lo + hi);
      for (int it = 0; it < 200; ++it) {
        gsl_root_fsolver_iterate(s);
        x = gsl_root_fsolver_root(s);
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0, 1e-15) == GSL_SUCCESS) break;
      }
      roots.push_back(x);
    }
    lo = hi;
    flo = fhi;
  }
  gsl_root_fsolver_free(s);
  // c_n and phi_n'(b) (header comment)
  std::vector<double> c, dphi_b;
  for (double l : roots) {
    const double d1 = -2.0 / M_PI;  // phi_n'(1), from the Wronskian
    const double db = l * (dJ1(l * b) * gsl_sf_bessel_Y1(l) - gsl_sf_bessel_J1(l) * dY1(l * b));
    const double norm = (b * b * db * db - d1 * d1) / (2.0 * l * l);
    c.push_back(d1 / (l * l) / norm);
    dphi_b.push_back(db);
  }
  const double steady = b * b / (b * b - 1);
  nlohmann::json rows = nlohmann::json::array();
  for (double t : times) {
    double inner = steady, outer = steady;
    nlohmann::json u = nlohmann::json::array();
    for (std::size_t n = 0; n < roots.size(); ++n) {
      const double e = std::exp(-roots[n] * roots[n] * t);
      inner -= c[n] * e / M_PI;
      outer += 0.5 * b * b * c[n] * dphi_b[n] * e;
    }
    for (double r : radii) {
      double v = (b * b / r - r) / (b * b - 1);
      for (std::size_t n = 0; n < roots.size(); ++n) {
        const double l = roots[n];
        const double phi = gsl_sf_bessel_J1(l * r) * gsl_sf_bessel_Y1(l) - gsl_sf_bessel_J1(l) * gsl_sf_bessel_Y1(l * r);
        v -= c[n] * phi * std::exp(-l * l * t);
      }
      u.push_back(v);
    }
    rows.push_back({{"t", t}, {"u", u}, {"torque_inner", inner}, {"torque_outer", outer}});
  }
  return {{"problem", "couette"}, {"b", b}, {"roots", roots}, {"radii", radii}, {"rows", rows},
          {"steady_torque_over_4pi_mu_Omega_a2", steady}};
}

}  // namespace

int main(int argc, char** argv) {
  gsl_set_error_handler_off();
  if (argc < 2) {
    std::cerr << "lbde_rotating_reference: first argument must be cylinder, drum or couette\n";
    return 2;
  }
  std::map<std::string, std::string> kv;
  for (int i = 2; i + 1 < argc; i += 2) kv[std::string(argv[i]).substr(2)] = argv[i + 1];
  try {
    const std::string cmd = argv[1];
    const auto times = parse_list(kv.count("times") ? kv["times"] : "0.1,1");
    const auto radii = parse_list(kv.count("radii") ? kv["radii"] : "1.5,2");
    const int terms = kv.count("terms") ? std::stoi(kv["terms"]) : 200;
    nlohmann::json out;
    if (cmd == "cylinder") out = cylinder(times, radii);
    else if (cmd == "drum") out = drum(times, radii, terms);
    else if (cmd == "couette") out = couette(kv.count("b") ? std::stod(kv["b"]) : 2.0, terms, times, radii);
    else throw std::invalid_argument("unknown problem " + cmd);
    std::cout << out.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "lbde_rotating_reference: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
