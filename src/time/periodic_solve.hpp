// The periodic state of a time-periodic FvSystem (rhs(t + T, c) = rhs(t, c)): CVODE one period
// at a time until the state returns to itself, max_i |c_i(t + T) - c_i(t)| < tol. The change per
// period is recorded, so the approach (about geometric, the slowest Floquet multiplier) can be
// read off it. Knows no geometry; the caller observes every accepted step.
#pragma once
#include <functional>
#include <vector>

#include "time/cvode_integrator.hpp"
#include "time/solver_stats.hpp"

namespace segflow {

struct PeriodicOptions {
  double period = 0.0;     // s, > 0
  double tol = 1e-4;       // on max |c(t + T) - c(t)|
  long min_periods = 2;    // at least this many periods, converged or not
  long max_periods = 200;  // give up after this many
  IntegratorOptions io;
};

struct PeriodicStats {
  bool converged = false;
  long periods = 0;                // periods integrated
  std::vector<double> change;      // per period: max |c(nT) - c((n-1)T)|
  SolverStats cvode;
};

// Integrates from c (at t = 0) period by period; c holds the state at the end. `observe(t, c)`
// is called after every accepted step, `period_done(n, c)` at the end of period n (1, 2, ...).
// Throws NumericalError (core/error.hpp) when CVODE fails or takes io.max_steps in one period.
PeriodicStats integrate_to_periodic(FvSystem& sys, std::vector<double>& c, const PeriodicOptions& opt,
                                    const std::function<void(double, const double*)>& observe,
                                    const std::function<void(long, const double*)>& period_done = {});

}  // namespace segflow
