#include "continuum/problem.hpp"

#include <algorithm>
#include <cmath>

namespace segflow {

std::pair<double, double> ContinuumProblem::bounds(const double* c) {
  const std::size_t n = system().size();
  const auto [lo, hi] = std::minmax_element(c, c + n);
  return {*lo, *hi};
}

std::size_t ContinuumProblem::conserved_row() {
  const auto& w = system().mass_weights();
  return static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
}

double ContinuumProblem::mass_error(const double* c) {
  const auto& w = system().mass_weights();
  long double m = 0.0L;  // extended accumulation so the check measures the scheme, not the sum
  for (std::size_t i = 0; i < w.size(); ++i) m += static_cast<long double>(w[i]) * c[i];
  return static_cast<double>(std::abs(m - initial_mass_) / std::abs(initial_mass_));
}

}  // namespace segflow
