#pragma once
// The commands of lbde_operator; each prints one JSON object (lattice units).
#include <nlohmann/json.hpp>

#include "fluid_spec.hpp"

namespace lbde::verification {

// The full one-step operator of an N x N periodic lattice against the Fourier symbol.
nlohmann::json cmd_periodic(const Args& a);
// Dispersion of the shear and sound modes against k, from the solver's collision.
nlohmann::json cmd_dispersion(const Args& a);
// A shear wave started on the solver's eigenvector, stepped by lb::Fluid, against z^n.
nlohmann::json cmd_shearwave(const Args& a);
// max_k |z| at one (lambda, Lambda, u0), or the boundary u_max along the given directions.
nlohmann::json cmd_growth(const Args& a);
nlohmann::json cmd_boundary(const Args& a);
// The solver run from a seeded uniform flow: measured growth per step against the symbol.
nlohmann::json cmd_march(const Args& a);
// Exact discrete steady state by Newton with sparse LU, against the time-marched solver.
nlohmann::json cmd_steady(const Args& a);

}  // namespace lbde::verification
