#pragma once
// Assembles the lattice-unit fluid model from a physical scene, through the one unit converter.
#include <memory>
#include <string>
#include <vector>

#include "lb/fluid.hpp"
#include "scene/scene.hpp"
#include "units/unit_converter.hpp"

namespace lbde::sim {

// Derived lattice parameters, reported by `lbde info` and in summary.json.
struct LatticeParams {
  int nx = 0, ny = 0;
  double h = 0, dt = 0, C = 0, cs = 0, tau = 0, nu_lattice = 0;
  double u_ref = 0;        // m/s, the largest velocity the scene imposes or implies (estimate)
  std::string u_ref_from;  // which input gave u_ref
  double mach = 0;         // u_ref / C  (paper: M = v_max / C)
  double reynolds = 0;     // u_ref * reynolds_length / nu
  double reynolds_length = 0;        // m: the largest disk's diameter if the scene has disks, else ly
  std::string reynolds_length_from;  // which input gave it
  double tau_minus = 0;    // TRT only
};

units::UnitConverter make_converter(const scene::Scene& sc);
LatticeParams lattice_params(const scene::Scene& sc, const units::UnitConverter& uc);
std::unique_ptr<lb::Fluid> make_fluid(const scene::Scene& sc, const units::UnitConverter& uc);

}  // namespace lbde::sim
