// The one wrapper around CVODE (BDF, Newton, KLU). It owns every SUNDIALS object through RAII
// handles and never lets a C++ exception cross into C: callbacks save the exception, return a
// flag, and the wrapper rethrows after CVODE returns (the Cantera habit).
#pragma once
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "time/fv_system.hpp"
#include "time/solver_stats.hpp"

namespace segflow {

struct IntegratorOptions {
  double rtol = 1e-6;
  double atol = 1e-10;
  double max_step = 0.0;  // s; 0 = unlimited
  long max_steps = 500000;
  // CVODE inequality constraint c >= 0. Off by default: CVODE enforces it by rescaling the Newton
  // correction, which breaks conservation (measured: mass error 3e-10 instead of 4e-16).
  bool nonnegative = false;
  // Projection after every converged corrector (CVodeSetProjFn): may change y in place and must
  // then write the change into corr. CVODE folds corr into its history, so a projected step keeps
  // the method's order and step size instead of restarting. Returns true if it changed y.
  std::function<bool(double t, double* y, double* corr)> projection;
};

class CvodeIntegrator {
 public:
  CvodeIntegrator(FvSystem& sys, const std::vector<double>& c0, double t0, const IntegratorOptions& opt);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // Takes one internal step, never beyond t_stop. Returns the time reached.
  double step(double t_stop);
  // Integrates to exactly t_out.
  double advance_to(double t_out);
  const double* state() const;
  // Replaces the state at the current time and restarts CVODE there (order 1, history dropped).
  void reset_state(const double* c);
  // dc/dt at the current time from CVODE's interpolant (no extra rhs evaluation).
  std::vector<double> derivative() const;
  double time() const { return t_; }
  SolverStats stats() const;
  long restarts() const { return restarts_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
  long restarts_ = 0;
  SolverStats before_restarts_;  // CVodeReInit zeroes CVODE's counters; totals carry on here
};

}  // namespace segflow
