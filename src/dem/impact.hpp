// Impact scene: one sphere on a rigid (or elastic) plane, or two identical spheres meeting in
// their centre-of-mass frame, with the measurements the contact-law verification needs, and
// the closed-form predictions they are checked against.
#pragma once
#include <string>
#include <vector>

#include "core/params.hpp"
#include "dem/contact_law.hpp"

namespace segflow::dem {

struct ImpactSetup {
  Material material;              // particle material
  bool wall_target = true;        // false: two identical spheres
  bool rigid_wall = true;         // wall E = inf; else the wall has the particle's material
  double diameter = 0.01;         // m
  double velocity = 1.0;          // relative approach speed V_i, m/s
  double angle_deg = 0.0;         // impact angle from the normal, deg
  double dt = 0.0;                // s; 0 = the engine's recommended step
  std::string normal_law = "thornton";
  std::string tangential_law = "walton_braun";
  ParamValues normal_params, tangential_params;  // the laws' parameters (e.g. hertz_damped restitution)
};

struct ImpactResult {
  double restitution_normal = 0;      // -v_n'/v_n of the relative centre velocity (initial normal)
  double restitution_tangential = 0;  // v_t'/v_t of the relative centre velocity
  double spin_out = 0;                // rad/s of sphere 1, > 0 in the rolling sense of v_t
  double contact_time = 0;            // s, while the normal force is non-zero (interpolated)
  double max_overlap = 0;             // m (parabolic refinement around the discrete maximum)
  double peak_force = 0;              // N (same refinement)
  double yield_velocity = 0;          // analytic V_y, m/s
  double dt = 0;                      // s
  long steps = 0;
  double E_star = 0, R_star = 0, m_star = 0;  // effective contact properties used
  std::vector<double> t, overlap, force;      // time series over the contact (s, m, N)
  std::vector<std::string> warnings;          // from the engine (e.g. an unsafe time step)
};

ImpactResult run_impact(const ImpactSetup& s);

// Hertz impact of effective mass m*, radius R*, modulus E* at approach speed v (Johnson 1985 §11.4):
//   alpha_max = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5},  F_max = 4/3 E* sqrt(R*) alpha_max^{3/2},
//   t_c = 2 (alpha_max / v) * I,  I = integral_0^1 dx / sqrt(1 - x^{5/2}) = 1.47161...
struct HertzPrediction {
  double max_overlap, peak_force, contact_time;
};
HertzPrediction hertz_prediction(double E_star, double R_star, double m_star, double v);

// Thornton (1997): V_y = sqrt(pi^5 p_y^5 R*^3 / (30 E*^4 m*))  (from 1/2 m* V_y^2 = 2/5 F_y alpha_y)
double thornton_yield_velocity(double E_star, double p_y, double R_star, double m_star);
// e(V_y/V_i) = (6 sqrt3/5)^{1/2} [1 - u^2/6]^{1/2} [u / (u + 2 sqrt(6/5 - u^2/5))]^{1/4}, u = V_y/V_i <= 1
double thornton_restitution(double u);

}  // namespace segflow::dem
