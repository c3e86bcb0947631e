// The segregation terms of the rheology closures (Ch. 4-7), shared by the single models
// (rheology-density, rheology-size, rheology-wet) and by the `rheology` family that sums them.
// Each term returns a signed w_s (m/s), > 0 when species 1 rises. The bulk diameter is the
// larger one: the distance between granular layers (Ch. 6), equal to d in Ch. 4/7.
#pragma once
#include <string>
#include <vector>

#include "models/mixture.hpp"
#include "models/closure.hpp"
#include "models/rheology_functions.hpp"

namespace segflow {

// Inertia numbers the rheology models were fitted on (Ch. 7: 0.1-1.4; Ch. 6: T_bar ~ 1/I
// holds for I > 0.1).
constexpr double kRheologyFitILow = 0.1;
constexpr double kRheologyFitIHigh = 1.4;
// Size ratios of the Ch. 6 shear-cell runs (src/physics.md §7: 0.35-0.75).
constexpr double kRheologyFitRatioLow = 0.35;
constexpr double kRheologyFitRatioHigh = 0.75;

// The Ch. 7 wet correction: z -> z_adj = z (1 - F_c/F_z) (Eq. 7-10) and, for density,
// beta -> beta_dry + beta_wet (Eq. 7-9). Inactive for a dry mixture.
struct WetCorrection {
  double gamma_lv = 0.0;  // N/m
  double alpha = 10.0;    // F_z = alpha pi d^2 P / 4
  bool active() const { return gamma_lv > 0.0; }
  double ratio(double d, double P) const {  // F_c / F_z
    return active() ? capillary_to_collision_ratio(gamma_lv, d, P, alpha) : 0.0;
  }
  // Appends the F_c/F_z > 0.2 warning (Ch. 7: beyond it the flow is no longer dry-like).
  void check(double d, double P, const std::string& model, std::vector<std::string>& out) const;
};

// Density term, Eq. 4-9 / 5-1 / 7-8 (dry) and 7-9 with z_adj (wet):
//   w_s = +-sqrt(g_n d) z(I) I (rho - 1) / (k beta rho^q),  rho = rho_heavy/rho_light > 1.
// Eq. 4-9 has q = 1/2 (closure.rho_power; the thesis fits one ratio, Fig. 4.5). segflow's DEM
// intruders at ratios 1.9-3.16 measure q (validation/fit/density_ratio.py); the dem-fit set
// carries that value, and k fitted at it.
class RheologyDensityTerm {
 public:
  RheologyDensityTerm(const Mixture& m, const ParamValues& rheology, double beta, double k, WetCorrection wet,
                      double beta_wet, double rho_power = 0.5);
  double w_s(const FlowState& s) const;
  void check(const FlowState& s, const std::string& model, std::vector<std::string>& out) const;
  std::string summary() const;

 private:
  Mixture m_;
  RheologyFunctions rf_;
  double beta_total_, k_, rho_power_;
  WetCorrection wet_;
  double density_factor_;  // sign (rho - 1)/(k beta rho^q)
};

// Size term, Eq. 6-5...6-9 with the r -> 1 limit of src/physics.md §8 D1 (see rheology_size.cpp):
//   w_s = +-sqrt(g_n d_l) A/(1 + A_I I) lambda^-m Z_s(I, r) sqrt(T_bar) I [P(r) - P(1)],
//   P(r) = exp(-(r / Lambda)^2), Lambda = (C phi0/phi)^(1/3) - 1 (hole size, Eq. 6-7),
//   Z_s = r^2 z(I) (z -> z_adj when wet), lambda = (phi0/phi)^(1/3) - 1, phi = phi(I), m = lambda_power.
// P(r) - P(1) is the net passage: a hole passes a small grain with P(r) and an equal one with
// P(1); only the difference segregates, so the term vanishes continuously at r = 1.
class RheologySizeTerm {
 public:
  struct Constants {
    double A = 2.6, C = 2.7, phi0 = 0.74, lambda_power = 2.0;
    double A_I = 0.0;  // free-fall saturation: A -> A / (1 + A_I I) (rheology_size.cpp; thesis 0)
    static Constants from(const ParamValues& p) {
      return {p["A"], p["C"], p["phi0"], p["lambda_power"], p.has("A_I") ? p["A_I"] : 0.0};
    }
  };
  RheologySizeTerm(const Mixture& m, const ParamValues& rheology, Constants k, WetCorrection wet);
  double w_s(const FlowState& s) const;
  // lambda^-m [P(r) - P(1)] at I (the hole-passage factor; Eq. 6-7 with the net passage).
  double passage_factor(double I) const;
  // The same for any size ratio r and packing fraction phi (for the fits).
  static double passage_factor(double r, double phi, const Constants& k);
  // 1 / (1 + A_I I): the free fall's saturation at high I (1 for the thesis' A_I = 0).
  static double saturation(double I, const Constants& k) { return 1.0 / (1.0 + k.A_I * I); }
  void check(const FlowState& s, const std::string& model, std::vector<std::string>& out) const;
  std::string summary() const;

 private:
  Mixture m_;
  RheologyFunctions rf_;
  Constants k_;
  WetCorrection wet_;
};

}  // namespace segflow
