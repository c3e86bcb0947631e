// Physically doubtful closure output, shared by the geometries.
#pragma once
#include <cmath>
#include <sstream>
#include <string>

namespace segflow {

// Segregation faster than free fall over one large grain, V_s = |w_s| / sqrt(g_n d_large) > 1,
// has not been measured anywhere (DEM and experiments give V_s ~ 1e-3 ... 1e-1): the closure is
// then used far outside the magnitudes it was fitted to. Empty when V_s <= 1.
inline std::string free_fall_warning(double w_max, double g_n, double d_large, const std::string& closure_terms) {
  const double Vs = std::abs(w_max) / std::sqrt(g_n * d_large);
  if (!(Vs > 1.0)) return {};
  std::ostringstream os;
  os.precision(3);
  os << "the closure gives |w_s| up to " << std::abs(w_max) << " m/s, V_s = |w_s|/sqrt(g_n d_large) = " << Vs
     << " > 1: faster than free fall over one grain, which no measurement shows (V_s ~ 1e-3...1e-1); the result is a "
        "property of the closure (" << closure_terms << "), not of the mixture (see models/NOTES.md, physics doubt 1)";
  return os.str();
}

}  // namespace segflow
