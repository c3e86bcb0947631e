// The periodic state of the baffled drum (baffled_tumbler.hpp): CVODE one revolution at a time
// (time/periodic_solve.hpp) from the case's initial state until max |c(t + T) - c(t)| is below
// numerics.periodic_tol, with IS observed after every step on the §5 boxes and BDF overshoots
// projected back into [0, 1] conservatively (bound_repair.hpp), as in the steady runner.
// Reported (PeriodicSummary): IS over the last period, per phase bin, the periods it took.
#pragma once
#include "continuum/runner.hpp"

namespace segflow {

// problem.period() > 0 and problem is a BaffledTumblerProblem (std::invalid_argument otherwise).
ContinuumResult run_periodic(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar = false);

// The last period's summary from a recorded series: time averages by the trapezoid rule, phase
// bins (bin p holds phases [p, p+1)/bins of the period, phase 0 at angle0/(2 pi) of t = 0) by
// splitting the steps at the bin edges. t must cover [t_end - period, t_end]. Exposed for tests.
void summarise_last_period(const std::vector<double>& t, const std::vector<double>& IS, double period, double phase0,
                           long bins, PeriodicSummary& s);

}  // namespace segflow
