// Critical forcing frequency framework (Ch. 3, src/physics.md §4): a baffled tumbler mixes when the
// forcing frequency f exceeds the inverse segregation time f_crit, so steady IS should fall
// monotonically with f/f_crit, and models are ranked by Spearman's |r_s| between the two.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "models/mixture.hpp"
#include "models/closure.hpp"

namespace segflow {

// f = sqrt(omega gamma_dot) / (2 pi) (Hz), the inverse residence time in the layer (Eq. 3-2).
double forcing_frequency(double omega, double shear_rate);
// f_crit = v_s / d (Hz), the inverse segregation time t_s = d / v_s (Eq. 3-1).
double critical_frequency(double v_s, double d);

struct FrequencyRatio {
  double f = 0.0;       // Hz
  double f_crit = 0.0;  // Hz
  double ratio = 0.0;   // f / f_crit = d sqrt(omega gamma_dot) / (2 pi v_s)  (Eq. 3-4)
};
// General Eq. 3-4 for any closure: v_s = |w_s(state)|, d = d_small (Eq. 3-15; = d for equal
// sizes). ratio is +inf when the closure predicts no segregation.
FrequencyRatio frequency_ratio(const Closure& closure, const Mixture& m, const FlowState& s, double omega);

// Closed forms as printed (Ch. 3 sense: rho_bar = rho_l/rho_h < 1, d_bar = d_s/d_l < 1).
// Eq. 3-7:  zeta_d sqrt(omega/gamma_dot) / (1 - rho_bar)
double frequency_ratio_buoyancy(double zeta_d, double omega, double shear_rate, double rho_bar);
// Eq. 3-12: c (1 + rho_bar)/(1 - rho_bar) sqrt(omega/gamma_dot) tan(theta),  c = 3B/(4 pi)
double frequency_ratio_drag(double c_fit, double omega, double shear_rate, double rho_bar, double tan_theta);
// Eq. 3-16: zeta_s sqrt(omega/gamma_dot) / (1 - d_bar)
double frequency_ratio_size_linear(double zeta_s, double omega, double shear_rate, double d_bar);
// Eq. 3-19: sqrt(omega/gamma_dot) / (4 pi 0.26 (1 - phi_1) ln(1/d_bar)), phi_1 the large fraction
double frequency_ratio_size_log(double omega, double shear_rate, double d_bar, double phi_large);

// Thesis fitted constants of the closed forms (Ch. 3.4).
constexpr double kZetaDensity = 3.0;  // zeta_d, Eq. 3-7
constexpr double kDragFit = 7.5;      // c = 3B/(4 pi), Eq. 3-12
constexpr double kZetaSize = 1.0;     // zeta_s, Eq. 3-16

// The closed form of the named model with the thesis constants, for the mixture and state
// (phi_1 = c when species 1 is the large one); nullopt for a model without one.
std::optional<double> closed_form_frequency_ratio(const std::string& model, const Mixture& m, const FlowState& s,
                                                  double omega);

// Ranks 1..n, ties given their average rank.
std::vector<double> average_ranks(const std::vector<double>& x);
// Spearman's rank correlation: Pearson's correlation of the average ranks (correct with ties).
// Throws InputError for unequal sizes, fewer than 2 points, or a constant series.
double spearman_rank_correlation(const std::vector<double>& x, const std::vector<double>& y);

// Ch. 3 ranking: each model's f/f_crit over the same conditions as the steady IS values; the
// model whose |r_s| is closest to 1 explains the data best. Sorted best first.
struct ModelRank {
  std::string model;
  double abs_r_s = 0.0;
};
std::vector<ModelRank> rank_models(const std::vector<double>& steady_IS,
                                   const std::map<std::string, std::vector<double>>& f_ratio_by_model);

}  // namespace segflow
