// Rheology functions shared by the rheology closures (Ch. 4, 6, 7). Their parameters form the
// case table [rheology], so a DEM fit can replace them without touching code.
#pragma once
#include <vector>

#include "core/params.hpp"

namespace segflow {

// Parameter declarations of the [rheology] table (units, defaults, ranges).
const std::vector<ParamSpec>& rheology_param_specs();

// The [rheology] functions of the inertia number I, built from (possibly partial) [rheology]
// values; missing entries take their defaults, out-of-range ones are rejected.
class RheologyFunctions {
 public:
  explicit RheologyFunctions(const ParamValues& given = {});

  // Bulk coordination number, a two-regime power law continuous at I_c (Ch. 4, Fig. 4.5a):
  //   z = z_c (I/I_c)^-a_low for I <= I_c,  z = z_c (I/I_c)^-a_high above.
  double z(double I) const;
  // z I, the "frustrated free fall" factor of Eq. 4-8/4-9 (finite as I -> 0, 0 at I = 0).
  double z_times_I(double I) const;
  // Tracer coordination Z_s = r^2 Z_bulk(I): contacts scale with projected area (Ch. 6).
  double z_tracer(double I, double size_ratio) const;
  // Packing fraction phi(I) = phi_max - b I (Ch. 4 inset), floored at phi_floor().
  double phi(double I) const;
  static constexpr double phi_floor() { return 0.05; }
  // Dimensionless granular temperature T_bar = T/(d gamma_dot)^2 = T0 I^-n_T (Eq. 6-3/6-4).
  double T_bar(double I) const;
  // sqrt(T_bar) I, finite as I -> 0 for n_T <= 2.
  double sqrt_T_bar_times_I(double I) const;

  double I_c() const { return I_c_; }
  double z_c() const { return z_c_; }
  double a_low() const { return a_low_; }
  double a_high() const { return a_high_; }
  double phi_max() const { return phi_max_; }
  double b() const { return b_; }
  // I at which phi(I) reaches the floor: beyond it the linear phi(I) fit has no meaning.
  double I_phi_floor() const;

 private:
  double I_c_, z_c_, a_low_, a_high_, phi_max_, b_, T0_, n_T_;
};

// Mean radial separation lambda = (phi0/phi)^(1/3) - 1 (Eq. 6-6, Bagnold).
double mean_radial_separation(double phi, double phi0);

// Granular Bond number Bo_g = F_c/W = 3 gamma_lv / (2 R^2 rho g), R = d/2 (Eq. 7-1).
double granular_bond_number(double gamma_lv, double d, double rho, double g);
// Capillary force F_c = pi d gamma_lv (N) and collision force F_z = alpha pi d^2 P / 4 (N) (Ch. 7).
double capillary_force(double gamma_lv, double d);
double collision_force(double alpha, double d, double P);
// F_c / F_z = 4 gamma_lv / (alpha d P); the wet model holds for F_c/F_z < 0.2 (Ch. 7).
double capillary_to_collision_ratio(double gamma_lv, double d, double P, double alpha);
constexpr double kMaxCapillaryToCollision = 0.2;
// Adjusted coordination z_adj = z (1 - F_c/F_z) (Eq. 7-10, lost in extraction; src/physics.md
// [resolved]). Floored at 0: when cohesion outweighs collisions no contact drives segregation.
double adjusted_coordination(double z, double Fc_over_Fz);

}  // namespace segflow
