// Physically doubtful closure output, shared by the geometries.
#pragma once
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace segflow {

// A number for a message: `prec` significant digits.
inline std::string fmt_sig(double v, int prec = 3) {
  std::ostringstream os;
  os.precision(prec);
  os << v;
  return os.str();
}

inline double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Segregation faster than free fall over one large grain, V_s = |w_s| / sqrt(g_n d_large) > 1,
// has not been measured anywhere (DEM and experiments give V_s ~ 1e-3 ... 1e-1): the closure is
// then used far outside the magnitudes it was fitted to. w_faces: the closure's w_s on the faces;
// terms: Closure::terms(), quoted in the message. Empty when V_s <= 1.
inline std::string free_fall_warning(const std::vector<double>& w_faces, double g_n, double d_large,
                                     const std::vector<std::string>& terms) {
  const double w_max = max_abs(w_faces);
  std::string closure_terms;
  for (const auto& t : terms) closure_terms += (closure_terms.empty() ? "" : "; ") + t;
  const double Vs = w_max / std::sqrt(g_n * d_large);
  if (!(Vs > 1.0)) return {};
  std::ostringstream os;
  os.precision(3);
  os << "the closure gives |w_s| up to " << w_max << " m/s, V_s = |w_s|/sqrt(g_n d_large) = " << Vs
     << " > 1: faster than free fall over one grain, which no measurement shows (V_s ~ 1e-3...1e-1); the result is a "
        "property of the closure (" << closure_terms << "), not of the mixture (see models/NOTES.md, physics doubt 1)";
  if (closure_terms.find("Eq. 6-9") != std::string::npos)
    os << "; Eq. 6-9 with the thesis' A = 2.6 overshoots segflow's DEM size intruders by orders of magnitude: the "
          "default parameter set, dem-fit, fits the size term to them at r = 0.5-1 (models/parameter_sets/dem-fit.toml); "
          "use closure.parameter_set = \"dem-fit\" and drop any explicit closure.A";
  return os.str();
}

}  // namespace segflow
