// Checks shared by the closures: the sign convention (w_s > 0 when species 1 rises) and the
// validity-regime warnings (size ratio, inertia-number range, wetness).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "models/mixture.hpp"

namespace segflow {

// +1 when species 1 is the lighter one (it rises by density), -1 when heavier, 0 when equal.
inline double density_sign(const Mixture& m) {
  if (!m.differs_in_density()) return 0.0;
  return m.s1.rho < m.s2.rho ? 1.0 : -1.0;
}
// +1 when species 1 is the larger one (it rises by size), -1 when smaller, 0 when equal.
inline double size_sign(const Mixture& m) {
  if (!m.differs_in_size()) return 0.0;
  return m.s1.d_eff > m.s2.d_eff ? 1.0 : -1.0;
}

// Below r = 2/sqrt(3) - 1 a small sphere falls through the triangular gap of three touching
// large ones without any shear: percolation is spontaneous and shear closures lose meaning.
inline const double kSpontaneousPercolationRatio = 2.0 / std::sqrt(3.0) - 1.0;

// Appends a warning when the mixture's size ratio is below the spontaneous-percolation limit,
// or outside [fit_lo, fit_hi], the range the model was fitted on.
void check_size_ratio(const Mixture& m, double fit_lo, double fit_hi, const std::string& model,
                      std::vector<std::string>& out);
// Appends a warning when I lies outside [lo, hi], the range the model was fitted on.
void check_inertia_range(double I, double lo, double hi, const std::string& model,
                         std::vector<std::string>& out);
// Appends a warning when a density model meets species of different size, or vice versa.
void check_single_property(const Mixture& m, bool density_model, const std::string& model,
                           std::vector<std::string>& out);

std::string format_number(double v);

}  // namespace segflow
