// Integrates a continuum problem with CVODE, observes IS(t) on the §5 boxes after every step,
// and stops at steady state (criterion below) or at numerics.t_end.
//
// Steady-state criterion: the state is steady when max_i |dc_i/dt| / lambda < steady_tol, where
// lambda is the problem's slowest relaxation rate (shear cell: pi^2 D/H^2 + w^2/(4D + wH)).
// For an exponential approach c - c_inf ~ exp(-lambda t), |dc/dt|/lambda is the remaining
// distance to steady state, so steady_tol is an absolute tolerance on c. The run then continues
// to twice that time so the flat part of IS(t) can be detected and averaged (§5).
#pragma once
#include <string>
#include <vector>

#include "continuum/continuum_case.hpp"
#include "continuum/intensity.hpp"
#include "time/solver_stats.hpp"

namespace segflow {

struct ContinuumResult {
  bool steady_reached = false;
  double t_steady = 0.0;  // s, first time the criterion held (NaN-free: 0 when never)
  double t_final = 0.0;   // s
  Plateau plateau;        // flat part of IS(t)
  Plateau plateau_normalized;
  double IS_steady = 0.0, IS_steady_normalized = 0.0, IS_final = 0.0;
  double mass_error = 0.0;  // worst relative mass error over all steps
  double c_min = 1.0, c_max = 0.0;  // over all steps
  long bound_repairs = 0;            // corrector solutions projected back into 0 <= c <= 1 (bound_repair.hpp)
  double max_bound_violation = 0.0;  // largest BDF overshoot repaired
  SolverStats stats;
  double wall_s = 0.0;
  std::string path;  // how the result was obtained
  std::vector<double> t, IS, IS_normalized, residual;
  std::vector<double> c_final;
  std::vector<std::string> warnings;
};

ContinuumResult run_continuum(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar = false);

}  // namespace segflow
