#include "continuum/runner.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

#include "continuum/bound_repair.hpp"
#include "io/progress.hpp"
#include "time/cvode_integrator.hpp"

namespace segflow {

ContinuumResult run_continuum(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar) {
  const auto start = std::chrono::steady_clock::now();
  ContinuumResult r;
  FvSystem& sys = problem.system();
  IntegratorOptions io;
  io.rtol = opt.rtol;
  io.atol = opt.atol;
  io.max_steps = opt.max_steps;
  io.max_step = problem.max_step();
  // Bound projection: BDF can overshoot [0, 1] by up to the local error tolerance, and CVODE's
  // WRMS error norm lets a single cell take ~sqrt(N) times rtol. Projecting inside CVODE (rather
  // than repairing and restarting) keeps the order and step size of the method.
  const SparsityPattern stencil = sys.jacobian_pattern();
  std::vector<double> work(sys.size());
  io.projection = [&](double, double* y, double* corr) {
    work.assign(y, y + sys.size());
    const RepairReport rep = repair_bounds(work, sys.mass_weights(), stencil);
    if (rep.cells == 0) return false;
    for (std::size_t i = 0; i < work.size(); ++i) {
      corr[i] = work[i] - y[i];
      y[i] = work[i];
    }
    ++r.bound_repairs;
    r.max_bound_violation = std::max(r.max_bound_violation, rep.max_violation);
    return true;
  };
  const auto c0 = problem.initial_state();
  CvodeIntegrator cv(sys, c0, 0.0, io);
  const double lambda = problem.relaxation_rate();
  const bool to_t_end = opt.t_end > 0.0;
  const double t_max = opt.t_max > 0.0 ? opt.t_max : 1e4 / lambda;
  const double horizon = to_t_end ? opt.t_end : t_max;
  ProgressBar bar(problem.name(), progress_bar);

  auto observe = [&](double t, const double* c, double residual) {
    const Intensity I = intensity_of_segregation(problem.box_concentrations(t, c));
    r.t.push_back(t);
    r.IS.push_back(I.IS);
    r.IS_normalized.push_back(I.normalized);
    r.residual.push_back(residual);
    const auto [lo, hi] = problem.bounds(c);
    r.c_min = std::min(r.c_min, lo);
    r.c_max = std::max(r.c_max, hi);
    r.mass_error = std::max(r.mass_error, problem.mass_error(c));
  };
  observe(0.0, c0.data(), INFINITY);

  double stop_at = horizon, first_residual = -1.0, progress = 0.0;
  while (cv.time() < stop_at) {
    // One-step mode: CVODE's own max-steps limit counts per call, so the budget is enforced here.
    if (static_cast<long>(r.t.size()) > opt.max_steps) {
      std::ostringstream os;
      os << "CVODE took numerics.max_steps = " << opt.max_steps << " steps and reached only t = " << cv.time()
         << " s of " << stop_at << " s (CV_TOO_MUCH_WORK); " << cv.stats().summary();
      throw NumericalError(os.str());
    }
    const double t = cv.step(stop_at);
    const auto dcdt = cv.derivative();
    double res = 0.0;
    for (double d : dcdt) res = std::max(res, std::abs(d));
    res /= lambda;
    observe(t, cv.state(), res);
    if (first_residual < 0) first_residual = std::max(res, opt.steady_tol * 10);
    if (!r.steady_reached && res < opt.steady_tol) {
      r.steady_reached = true;
      r.t_steady = t;
      if (!to_t_end) stop_at = std::min(horizon, 2.0 * t);
    }
    if (to_t_end || r.steady_reached)
      progress = to_t_end ? t / opt.t_end : 0.5 + 0.5 * t / stop_at;
    else if (res > 0)
      progress = std::max(progress, 0.5 * std::log(first_residual / res) / std::log(first_residual / opt.steady_tol));
    std::ostringstream detail;
    detail << "t = " << t << " s, IS = " << r.IS.back();
    bar.update(progress, detail.str());
  }
  bar.finish();
  r.t_final = cv.time();
  r.c_final.assign(cv.state(), cv.state() + sys.size());
  r.stats = cv.stats();
  r.plateau = detect_plateau(r.t, r.IS);
  r.plateau_normalized = detect_plateau(r.t, r.IS_normalized);
  r.IS_final = r.IS.back();
  r.IS_steady = r.plateau.found ? r.plateau.mean : r.IS_final;
  r.IS_steady_normalized = r.plateau_normalized.found ? r.plateau_normalized.mean : r.IS_normalized.back();
  if (to_t_end) {
    r.path = "CVODE time integration to t_end";
  } else {
    r.path = "CVODE time integration to steady state";
    if (!r.steady_reached) {
      std::ostringstream w;
      w << "steady state not reached by t_max = " << t_max << " s (residual " << r.residual.back()
        << " > steady_tol " << opt.steady_tol << "); IS_steady is the mean of the flattest tail found";
      r.warnings.push_back(w.str());
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace segflow
