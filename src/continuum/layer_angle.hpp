// The flowing layer's dynamic angle from the layer's momentum balance, so that the shear rate
// rises with RPM (issue 12 §2, validation/matrix/NOTES.md "Kinematics across RPM").
// Why: Eq. 3-3 ties gamma_dot to theta - theta_s. With one theta for every RPM it gives one
// gamma_dot, so delta0 = L sqrt(omega/gamma_dot) grows as sqrt(omega); segflow's DEM drum keeps
// delta0 nearly constant and its gamma_dot rises with omega (7.8 / 10.7 / 14.7 1/s at 7 / 10 / 17
// RPM), because its surface steepens. A steady uniform layer needs shear stress / pressure =
// tan theta at every depth; with a local linear mu(I) at mid-depth this closes the kinematics:
//   tan theta = mu_0 + b I_mid,  I_mid = gamma_dot d / sqrt(phi g cos theta delta0 / 2)
//   gamma_dot = M sqrt(g sin(theta - theta_s) / (d cos theta_s))   (Eq. 3-3)
//   delta0 = L sqrt(omega / gamma_dot)                             (layer flux balance)
// (the pressure at mid-depth phi rho g cos theta delta0/2; rho cancels from I). Three equations
// for theta, gamma_dot and delta0: theta is predicted for every RPM, fill and mixture diameter.
#pragma once

namespace segflow {

struct LayerAngleInputs {
  double omega = 0.0;     // rad/s
  double L = 0.0;         // m, half chord of the free surface
  double d = 0.0;         // m, the diameter Eq. 3-3 and I use (the mixture's mean)
  double g = 9.81;        // m/s^2
  double packing = 0.55;  // solid fraction of the layer
  double theta_s = 0.0;   // rad, static angle of Eq. 3-3
  double M = 1.36;        // Eq. 3-3 constant
  double mu_0 = 0.0;      // mu(I) = mu_0 + mu_slope I near the layer's I
  double mu_slope = 0.0;
};

struct LayerAngle {
  double theta = 0.0;       // rad
  double shear_rate = 0.0;  // 1/s, Eq. 3-3 at theta
  double delta0 = 0.0;      // m
  double I_mid = 0.0;       // inertia number at mid-depth
};

// The state at a given theta (gamma_dot by Eq. 3-3, delta0 by the flux balance, I at mid-depth).
LayerAngle layer_state_at(const LayerAngleInputs& in, double theta);

// The balance's root on the branch that starts at theta_s (the first theta above theta_s where
// tan theta = mu_0 + b I_mid), to 1e-13 rad. Throws std::domain_error when no root lies below
// 89 deg: with mu_0 < tan theta_s the balance has a largest omega (the matrix drum: ~20 RPM,
// Fr ~ 0.013, near the end of the rolling regime).
LayerAngle solve_layer_angle(const LayerAngleInputs& in);

}  // namespace segflow
