// Steady state by Newton's method: the one wrapper around KINSOL (line search, KLU, coloured
// finite-difference Jacobian). Like cvode_integrator.hpp it owns every SUNDIALS object through
// RAII handles and never lets a C++ exception cross into C.
//
// A conservative system has a singular steady Jacobian: sum_i w_i G_i(c) = 0 for every c, so one
// row is implied by the others and the steady states form a one-parameter family labelled by the
// mass. That row (`conserved_row`) is replaced by the conservation law sum_i w_i c_i = mass,
// which makes the root unique and the Jacobian regular. Rows are scaled by `rate` (1/s) so the
// KINSOL stopping test max_i |G_i| / rate < ftol reads like the time integrator's steady test.
#pragma once
#include <string>
#include <vector>

#include "time/fv_system.hpp"

namespace segflow {

struct SteadyOptions {
  double ftol = 1e-10;       // max_i |G_i| / rate at convergence
  double step_tol = 1e-14;   // smallest scaled Newton step before KINSOL gives up
  long max_iters = 200;
  long setup_every = 1;      // Jacobian + factorisation every this many iterations (1: exact Newton)
  // Newton-Krylov: GMRES on J dx = -G (J v by a difference of G), right-preconditioned by the KLU
  // factorisation of the coloured Jacobian, which is refreshed only every setup_every iterations.
  bool krylov = false;
  int krylov_dim = 30;       // GMRES subspace (no restarts)
  // Newton-Krylov: the system whose coloured Jacobian's LU is the preconditioner (nullptr: the
  // residual itself). Same size and mass weights as the residual; its pattern may be sparser (a
  // first-order variant of a second-order scheme: far less fill, so a much cheaper LU and solves).
  FvSystem* preconditioner = nullptr;
};

struct SteadyStats {
  bool attempted = false;
  bool converged = false;
  long iters = 0, residual_evals = 0, residual_evals_jacobian = 0, jac_evals = 0, backtracks = 0;
  long krylov_iters = 0;       // GMRES iterations (Newton-Krylov)
  double residual_norm = 0.0;  // final max_i |G_i| / rate (mass row: relative mass error)
  std::string message;         // KINSOL's verdict
  std::string summary() const;
};

// Solves G(c) = 0, with G = `residual.rhs(0, c, .)`, from the initial guess in `c` (overwritten
// with the root when it converges). `residual.jacobian_pattern()` must not include the
// conservation row; the wrapper adds it. Never throws on non-convergence: see stats.converged.
SteadyStats solve_steady(FvSystem& residual, const std::vector<double>& weights, double mass, std::size_t conserved_row,
                         double rate, std::vector<double>& c, const SteadyOptions& opt = {});

}  // namespace segflow
