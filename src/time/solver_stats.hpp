// Integrator statistics, always reported with a result (SUNDIALS-example habit).
#pragma once
#include <string>

namespace segflow {

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;           // by CVODE itself
  long rhs_evals_jacobian = 0;  // by the coloured finite-difference Jacobian
  long jac_evals = 0;
  long linear_setups = 0;
  long nonlinear_iters = 0;
  long nonlinear_conv_fails = 0;
  long error_test_fails = 0;
  long restarts = 0;        // CVODE re-initialisations (after a bound repair)
  long projections = 0;    // steps whose solution was projected (e.g. back into 0 <= c <= 1)
  double last_step = 0.0;  // s
  std::string method;      // e.g. "CVODE BDF + KLU, coloured FD Jacobian (5 colours)"
  std::string summary() const;  // one human-readable line
  // Adds the counts of another run (e.g. a second pseudo-transient solve); last_step and method
  // become the other run's.
  SolverStats& operator+=(const SolverStats& o) {
    steps += o.steps;
    rhs_evals += o.rhs_evals;
    rhs_evals_jacobian += o.rhs_evals_jacobian;
    jac_evals += o.jac_evals;
    linear_setups += o.linear_setups;
    nonlinear_iters += o.nonlinear_iters;
    nonlinear_conv_fails += o.nonlinear_conv_fails;
    error_test_fails += o.error_test_fails;
    restarts += o.restarts;
    projections += o.projections;
    last_step = o.last_step;
    method = o.method;
    return *this;
  }
};

}  // namespace segflow
