// Regime checks of the tumbler: see tumbler_regime.hpp.
#include "continuum/tumbler_regime.hpp"

#include <algorithm>
#include <cmath>

#include "continuum/regime_checks.hpp"

namespace segflow {

TumblerRegime check_tumbler_regime(const StreamtubeGrid& grid, double gravity) {
  TumblerRegime r;
  const DrumSection& sec = grid.section();
  const double omega = grid.omega(), delta0 = grid.delta0();
  const double depth = sec.R - sec.h;  // deepest point of the fill below the surface
  auto& w = r.warnings;
  r.froude = omega * omega * sec.R / gravity;
  const double Fr = r.froude;
  if (Fr > 1e-2)
    w.push_back("Froude number omega^2 R/g = " + fmt_sig(Fr) +
                " is above ~1e-2: the drum leaves the rolling regime towards cascading; the free surface bends "
                "(S-shape) and the flat thin-layer model with Eq. 3-3 becomes approximate");
  if (Fr < 1e-4)
    w.push_back("Froude number omega^2 R/g = " + fmt_sig(Fr) +
                " is below ~1e-4: the flow may be slumping (intermittent avalanches) rather than a steady "
                "rolling layer; the continuous thin-layer model does not describe avalanches");
  if (delta0 / sec.L > 0.3)
    w.push_back("delta0/L = sqrt(omega/gamma_dot) = " + fmt_sig(delta0 / sec.L) +
                " is not small: the thin-layer model (KMO) assumes delta0 << L");
  if (delta0 > 0.5 * depth)
    w.push_back("the flowing layer (delta0 = " + fmt_sig(delta0) + " m) is more than half the fill depth (" + fmt_sig(depth) +
                " m): the bed is thin and the thin-layer model is stretched");
  // For f < 1/2 the elliptic layer bottom can dip below the drum wall near the chord ends.
  double out = 0.0;
  for (int m = 0; m <= 2000; ++m) {
    const double xi = m / 2000.0, x = xi * sec.L;
    const double wall = std::sqrt(std::max(0.0, sec.R * sec.R - x * x)) - sec.h;
    if (grid.delta(xi) > wall * (1 + 1e-12) && xi < 1.0) out = std::max(out, 1.0 - xi);
  }
  if (out > 0.0)
    w.push_back("the layer bottom delta(x) lies outside the drum wall over the last " + fmt_sig(100 * out, 2) +
                " % of each half chord (low fill): there the model layer is not inside the drum; those cells "
                "still conserve mass but are not in the IS boxes");
  return r;
}

}  // namespace segflow
