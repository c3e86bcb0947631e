// The pieces of the steady-state ladder (runner.cpp) that grid sequencing (grid_sequence.cpp)
// reuses on each grid.
#pragma once
#include <string>
#include <vector>

#include "continuum/runner.hpp"

namespace segflow {

// The whole ladder on the problem's own grid: warm-up, Newton rungs, t_steady; or the time path.
ContinuumResult run_ladder(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar);
// KINSOL on `steady` from c, accepted only with a root in [0, 1] (then bound-repaired, conservatively).
SteadyStats checked_newton(ContinuumProblem& p, FvSystem& steady, const SparsityPattern& stencil, std::vector<double>& c,
                           const SteadyOptions& so);
// Newton-Krylov (GMRES preconditioned by the first-order scheme's LU, or a stale second-order
// LU), then the first-order continuation (its root by Newton from the guess, then exact and
// frozen Newton from that root), then exact and frozen Newton from the guess, with no time
// integration; c holds the root on success.
// stats: the last solve, with the iterations of all attempts; how: the rung that converged.
bool newton_from_guess(ContinuumProblem& p, const NumericsOptions& opt, std::vector<double>& c, SteadyStats& stats,
                       std::string& how);

}  // namespace segflow
