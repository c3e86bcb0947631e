// Dynamic angle from the layer's mu(I) balance: see layer_angle.hpp.
#include "continuum/layer_angle.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace segflow {

LayerAngle layer_state_at(const LayerAngleInputs& in, double theta) {
  LayerAngle s;
  s.theta = theta;
  s.shear_rate = in.M * std::sqrt(in.g * std::sin(theta - in.theta_s) / (in.d * std::cos(in.theta_s)));
  s.delta0 = in.L * std::sqrt(in.omega / s.shear_rate);
  s.I_mid = s.shear_rate * in.d / std::sqrt(in.packing * in.g * std::cos(theta) * 0.5 * s.delta0);
  return s;
}

LayerAngle solve_layer_angle(const LayerAngleInputs& in) {
  if (!(in.omega > 0 && in.L > 0 && in.d > 0 && in.g > 0 && in.packing > 0 && in.M > 0 && in.mu_slope >= 0))
    throw std::domain_error("layer angle: omega, L, d, g, packing and M must be > 0 and mu_slope >= 0");
  // Just above theta_s, I -> 0 and f = tan theta_s - mu_0. With mu_0 below tan theta_s (the matrix)
  // f then falls while I grows as sin(theta - theta_s)^(5/4) and rises again once tan theta wins:
  // the first sign change is the root, and above some omega f stays positive (no steady layer:
  // omega = const gamma_dot^5 / I^4 along the balance has a maximum). Scan in 0.01 deg, then bisect.
  const auto f = [&](double th) { return std::tan(th) - in.mu_0 - in.mu_slope * layer_state_at(in, th).I_mid; };
  const double step = 0.01 * M_PI / 180.0, top = 89.0 * M_PI / 180.0;
  double lo = in.theta_s + 1e-9, hi = lo + step;
  const bool start_positive = f(lo) > 0;
  while ((f(hi) > 0) == start_positive) {
    lo = hi;
    hi += step;
    if (hi > top)
      throw std::domain_error("the layer balance tan theta = mu_0 + mu_slope I_mid has no root between the static angle and "
                              "89 deg at this rotation rate (above the largest omega the balance allows)");
  }
  for (int k = 0; k < 200 && hi - lo > 1e-13; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) > 0) == start_positive ? lo : hi) = mid;
  }
  return layer_state_at(in, 0.5 * (lo + hi));
}

}  // namespace segflow
