// Face fluxes shared by every geometry (src/physics.md §1): a Godunov flux for the Burgers-like
// segregation flux w c (1-c) on limited MUSCL states, and central diffusion.
#pragma once
#include <algorithm>
#include <cmath>

namespace segflow {

inline double clip01(double c) { return std::min(1.0, std::max(0.0, c)); }

// van Leer limited slope: second order on smooth data, no new extrema.
inline double limited_slope(double back, double fwd) {
  const double p = back * fwd;
  return p > 0.0 ? 2.0 * p / (back + fwd) : 0.0;
}

// Exact Godunov flux for f(c) = w c (1-c) with w frozen at the face, for either sign of w.
// cL is the state on the low-y side, cR on the high-y side; the flux is positive in +y.
inline double godunov_segregation_flux(double cL, double cR, double w) {
  cL = clip01(cL);
  cR = clip01(cR);
  const double fL = w * cL * (1.0 - cL), fR = w * cR * (1.0 - cR);
  const bool spans_half = (cL - 0.5) * (cR - 0.5) <= 0.0;
  if (w >= 0.0) {  // concave: max at c = 1/2
    if (cL <= cR) return std::min(fL, fR);
    return spans_half ? 0.25 * w : std::max(fL, fR);
  }
  // convex: min at c = 1/2
  if (cL <= cR) return spans_half ? 0.25 * w : std::min(fL, fR);
  return std::max(fL, fR);
}

}  // namespace segflow
