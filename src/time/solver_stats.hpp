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
};

}  // namespace segflow
