// How the tumbler's flowing layer exchanges material with the bed (physics.md §8 D2): the
// dimensionless stream function s_b(xi) = -2 psi_b / (omega L^2) on the layer bottom, which
// fixes the flux through every bottom face, the streamlines of the streamtube grid and the
// local shear rate of the layer.
//
//  - thin-layer (Khakhar-McCarthy-Ottino): s_b = 1 - xi^2, the exchange omega x through
//    y = -delta with one shear rate gamma_dot. It matches solid-body rotation of the bed only to
//    leading order in delta0/L: the bed volume the delay line implies (Q tau per band) is
//    1/(1 - omega/gamma_dot) times the geometric bed area.
//  - mass-consistent: the layer's psi at its bottom equals the bed's solid-body
//    psi_b = (omega/2)(x^2 + (delta + h)^2 - L^2 - h^2) (zero on the drum wall), so
//    s_b = (1 - xi^2)(1 - a^2) - 2 a eta sqrt(1 - xi^2) with a = delta0/L, eta = h/L, and the
//    layer keeps its uniform-shear profile with gamma_dot_eff(x) = -2 psi_b / delta^2, i.e.
//    gamma_dot_eff / gamma_dot = s_b / (1 - xi^2). The bands' Q tau then equal their geometric
//    annular areas. For fill < 1/2 (eta > 0) the ellipse delta0 sqrt(1 - xi^2) leaves the drum
//    just before the chord ends (where s_b would turn negative); there s_b is clipped to 0
//    (no exchange, the layer ends on the wall streamline).
//  - balanced-depth: the same bottom stream function as mass-consistent (the bed's solid-body
//    psi_b at the layer bottom, zero lab-frame velocity there, uniform shear across the layer),
//    but the layer keeps its own shear rate gamma_dot (the rheology's) and the balance
//    gamma_dot delta^2 / 2 = -psi_b(delta) fixes the depth instead:
//        (1/a^2 + 1) d^2 + 2 eta d - (1 - xi^2) = 0,   d = delta/L,  a = delta0/L = sqrt(omega/gamma_dot),
//    s_b = d^2/a^2. Its positive root lies strictly inside the drum for every fill (gamma_dot
//    delta^2 > 0 is -psi_b > 0: x^2 + (delta + h)^2 < R^2), so it never leaves the drum. For
//    eta >= 0 (fill <= 1/2) it vanishes at the chord ends; for eta < 0 it would not (the bed
//    under the chord end carries an upstream flux), so the depth is capped by the thin-layer
//    ellipse a sqrt(1 - xi^2): where capped (sqrt(1 - xi^2) < -2 eta/a) the exchange is exactly
//    mass-consistent (shear rate gamma_dot s_b/(1 - xi^2) >= gamma_dot), continuous at the switch.
//    With -2 eta/a > 1 (e.g. fill 0.65) it is mass-consistent everywhere, bit for bit.
//    validation/matrix/NOTES.md (Session 9) has the derivation and its check against the DEM.
// Layer depth delta(xi) = delta0 sqrt(1 - xi^2) for thin-layer and mass-consistent; depth() for all.
#pragma once
#include <string>

namespace segflow {

class LayerExchange {
 public:
  enum Kind { ThinLayer, MassConsistent, BalancedDepth };
  // "thin-layer" | "mass-consistent" | "balanced-depth"; throws std::invalid_argument
  static Kind parse(const std::string& name);
  static const char* name(Kind k);

  LayerExchange() = default;
  // a = delta0 / L, eta = h / L (h: signed distance from the chord to the axis, > 0 above).
  LayerExchange(Kind kind, double a, double eta);

  Kind kind() const { return kind_; }
  bool thin() const { return kind_ == ThinLayer; }
  // s_b(|xi|), non-increasing on [0, 1], s_b(1) = 0.
  double s_bottom(double xi) const;
  // The |xi| in [0, 1] where s_b = s (s in [0, s_b(0)]; the innermost one where s_b is clipped).
  double xi_of(double s) const;
  // gamma_dot_eff(xi) / gamma_dot (1 for the thin layer).
  double shear_factor(double xi) const;
  // |xi| beyond which s_b is clipped to 0 (1 when it never is).
  double xi_clipped() const;
  // Layer depth delta(xi) / L: a sqrt(1 - xi^2), or the balanced depth (capped by it).
  double depth(double xi) const;
  // balanced-depth: sqrt(1 - xi^2) below which the depth is capped (0: never; > 1: everywhere).
  double w_cap() const { return w_cap_; }

 private:
  Kind kind_ = ThinLayer;
  double a_ = 0.0, eta_ = 0.0, w_cap_ = 0.0, k_ = 0.0;  // k = 1/a^2 + 1
  bool capped(double w) const { return kind_ == MassConsistent || (kind_ == BalancedDepth && w <= w_cap_); }
};

}  // namespace segflow
