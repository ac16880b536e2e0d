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
//         u(r, t) = r - 2 sum_n J1(j_n r) / (j_n J0(j_n)) exp(-j_n^2 t),  j_n the zeros of J1
//       (gsl_sf_bessel_zero_J1); torque T(t)/(4 pi mu Omega a^2) = sum_n exp(-j_n^2 t) (the wall
//       stress of each term: -2 J1'(j_n) + 2 J1(j_n) = ... in the same units; see the case).
//   lbde_rotating_reference couette --b B --times ... [--terms N]
//       start-up of circular Couette flow, inner radius 1 rotating, outer b fixed: eigenvalues l_n,
//       the roots of J1(l) Y1(l b) - J1(l b) Y1(l) (bracketed on a grid, refined by GSL's Brent
//       solver); the steady torque 4 pi mu Omega a^2 b^2 / (b^2 - a^2).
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
      double s = r;  // rigid rotation, minus the decaying modes
      for (double j : zeros) s -= 2.0 * gsl_sf_bessel_J1(j * r) / (j * gsl_sf_bessel_J0(j)) * std::exp(-j * j * t);
      u.push_back(s);
    }
    rows.push_back({{"t", t}, {"u", u}});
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

nlohmann::json couette(double b, int terms) {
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
  return {{"problem", "couette"}, {"b", b}, {"roots", roots}, {"steady_torque_over_4pi_mu_Omega_a2", b * b / (b * b - 1)}};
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
    else if (cmd == "couette") out = couette(kv.count("b") ? std::stod(kv["b"]) : 2.0, terms);
    else throw std::invalid_argument("unknown problem " + cmd);
    std::cout << out.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "lbde_rotating_reference: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
