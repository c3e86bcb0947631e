// Finds the steady IS of a continuum problem, or integrates it to numerics.t_end, observing
// IS(t) on the §5 boxes after every CVODE step.
//
// Grid sequencing (numerics.grid_sequencing, default on, Newton path): the problem is first
// solved on a companion grid of half its resolution, by the ladder below (warm-up, Newton, the
// time to steady state from the companion's IS(t)); the problem's own grid then starts Newton
// from the companion's root, with no time integration. The two steady IS give a Richardson
// estimate of the discretisation error (nominal order 2; bracket orders 2 to 1). With
// numerics.accuracy > 0, run_continuum_case() doubles the grid from the companion until the
// estimate is within that relative accuracy. If Newton from the companion's root fails, the
// problem's own grid runs the ladder below.
//
// Two steady paths (numerics.steady_solver):
//  - newton (default): CVODE warm-up (problem.newton_warmup()), then KINSOL on the problem's
//    steady equations with the mass constraint; accepted only if it converges inside [0, 1],
//    otherwise the time path continues from the warm-up. With numerics.t_steady = none there is
//    no time integration: Newton starts from the initial state (the warm-up only if that fails)
//    and t_steady is NaN (not computed).
//  - time: CVODE until the criterion below.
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
#include "continuum/periodic_summary.hpp"
#include "measure/intensity.hpp"
#include "time/kinsol_steady.hpp"
#include "time/solver_stats.hpp"

namespace segflow {

struct ContinuumResult {
  bool steady_reached = false;
  // s. Time path: first time the steady test held. Newton path: first time after which IS(t) of
  // the warm-up stays within 1 % of the steady IS (-1: not within by the end of the warm-up).
  double t_steady = 0.0;
  // Newton path, t_steady wanted but IS(t) not within 1 % by the end of the integration (t_steady
  // < 0): that time, a lower bound of t_steady (the warning says why it stopped). NaN otherwise.
  double t_steady_bound = NAN;
  double t_final = 0.0;   // s
  Plateau plateau;        // flat part of IS(t)
  Plateau plateau_normalized;
  double IS_steady = 0.0, IS_steady_normalized = 0.0, IS_final = 0.0;
  double mass_error = 0.0;  // worst relative mass error over all steps
  double c_min = 1.0, c_max = 0.0;  // over all steps
  long bound_repairs = 0;            // corrector solutions projected back into 0 <= c <= 1 (bound_repair.hpp)
  double max_bound_violation = 0.0;  // largest BDF overshoot repaired
  SolverStats stats;
  SteadyStats newton;  // the (last) KINSOL solve, when numerics.steady_solver = "newton"
  SolverStats pseudo;  // pseudo-transient continuation before Newton, if it was needed (steps > 0)
  double wall_s = 0.0;
  std::string path;  // how the result was obtained
  std::vector<double> t, IS, IS_normalized, residual;
  std::vector<double> c_final;
  std::vector<std::string> warnings;
  // Grid sequencing: the grids solved (coarse to fine) and the Richardson estimate of the
  // discretisation error of IS_steady (absolute; NaN without two grids).
  struct Grid {
    std::size_t resolution = 0;  // cells across (tumbler: streamtubes; shear cell: cells)
    std::size_t unknowns = 0;
    double IS = 0.0;
    long newton_iters = 0;
    std::string how;  // the rung that converged (finer grids)
  };
  std::vector<Grid> grids;
  double IS_error = NAN, IS_error_low = NAN, IS_error_high = NAN;  // order 2; bracket for orders 2 .. 1
  double observed_order = NAN;         // from three grids, when there are three
  std::size_t t_steady_resolution = 0; // grid whose time integration gave t_steady and the series
  PeriodicSummary periodic;            // time-periodic problems (the baffled drum): IS over the last period
};

// Runs `problem` on its own grid (grid sequencing through a coarser companion when enabled).
// `start` (continuation, e.g. a sweep neighbour's c_final on the same grid): the problem's own
// grid starts Newton from it instead of from the companion's root (which stays the fallback).
ContinuumResult run_continuum(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar = false,
                              const std::vector<double>& start = {});
// As run_continuum, and with numerics.accuracy > 0 picks the grid: L.problem is replaced by the
// problem on the chosen grid (so that the writers see the grid of c_final).
ContinuumResult run_continuum_case(LoadedCase& L, bool progress_bar = false, const std::vector<double>& start = {});

}  // namespace segflow
