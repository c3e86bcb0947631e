// Two steady solves of one problem from one start (exact Newton against Newton-Krylov, say):
// both solves' statistics and the max-norm distance between their roots.
#pragma once
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "continuum/problem.hpp"
#include "time/kinsol_steady.hpp"

namespace segflow::test {

struct SteadyPair {
  SteadyStats a, b;
  double root_distance = 0.0;
};

inline SteadyPair solve_steady_pair(ContinuumProblem& P, FvSystem& G, std::vector<double> start,
                                    const SteadyOptions& options_a, const SteadyOptions& options_b) {
  const auto& w = P.system().mass_weights();
  std::vector<double> a = start, b = std::move(start);
  SteadyPair r;
  r.a = solve_steady(G, w, P.initial_mass(), P.conserved_row(), P.relaxation_rate(), a, options_a);
  r.b = solve_steady(G, w, P.initial_mass(), P.conserved_row(), P.relaxation_rate(), b, options_b);
  for (std::size_t i = 0; i < a.size(); ++i) r.root_distance = std::max(r.root_distance, std::abs(a[i] - b[i]));
  return r;
}

}  // namespace segflow::test
