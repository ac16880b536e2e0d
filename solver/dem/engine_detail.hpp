#pragma once
// Helpers shared by the engine's source files (engine.cpp, engine_divergence.cpp, engine_output.cpp).
#include <cmath>
#include <string>

#include "dem/format.hpp"

namespace lbde::dem::engine_detail {

// The same centre distance as the force pass (sqrt of the squared distance, not hypot), so
// that a stress-free bond starts at exactly zero force.
inline double centre_distance(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

inline std::string fmt(double v) { return format_g6(v); }  // 6 significant digits

}  // namespace lbde::dem::engine_detail
