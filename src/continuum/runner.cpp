#include "continuum/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

#include "continuum/bound_repair.hpp"
#include "io/progress.hpp"
#include "time/cvode_integrator.hpp"
#include "time/kinsol_steady.hpp"

namespace segflow {

namespace {

// Newton is accepted only if its root is a physical state: within [0, 1] up to the accuracy of
// the solve (the exact discrete root is bounded; an approximate one is off by ~ the scaled residual).
constexpr double kNewtonBoundFactor = 10.0;
// IS counts as settled when within this fraction of its steady value.
constexpr double kSettleFraction = 0.01;
// How many warm-up lengths of time integration may be spent to find when IS settles.
constexpr int kSettleBudget = 10;
// Step budget of the pseudo-transient continuation.
constexpr long kPseudoSteps = 5000;

// First time after which IS(t) stays within kSettleFraction of IS_steady (over the recorded series);
// negative if the last sample is still outside.
double settling_time(const std::vector<double>& t, const std::vector<double>& IS, double IS_steady) {
  const double band = kSettleFraction * std::abs(IS_steady);
  double t_in = -1.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (std::abs(IS[k] - IS_steady) <= band) {
      if (t_in < 0.0) t_in = t[k];
    } else {
      t_in = -1.0;
    }
  }
  return t_in;
}

}  // namespace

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
  const double t_max = opt.t_max > 0.0 ? opt.t_max : 200.0 / lambda;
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

  // Steps CVODE to stop_at; with `steady_test`, stops early at twice the time the steady test first held.
  double first_residual = -1.0, progress = 0.0;
  const double t_min_steady = problem.newton_warmup();
  auto integrate = [&](double stop_at, bool steady_test, double progress_lo, double progress_hi) {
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
      // Not before the warm-up time: a sharp segregated start can have dc/dt ~ 0 at t = 0
      // (nothing flows across a step yet), which is not a steady state.
      if (steady_test && !r.steady_reached && res < opt.steady_tol && t >= t_min_steady) {
        r.steady_reached = true;
        r.t_steady = t;
        stop_at = std::min(stop_at, 2.0 * t);
      }
      if (!steady_test || r.steady_reached)
        progress = progress_lo + (progress_hi - progress_lo) * (r.steady_reached ? 0.5 + 0.5 * t / stop_at : t / stop_at);
      else if (res > 0)
        progress = std::max(progress, progress_lo + (progress_hi - progress_lo) * 0.5 * std::log(first_residual / res) /
                                                        std::log(first_residual / opt.steady_tol));
      std::ostringstream detail;
      detail << "t = " << t << " s, IS = " << r.IS.back();
      bar.update(progress, detail.str());
    }
  };

  auto finish_from_series = [&] {
    r.t_final = cv.time();
    r.c_final.assign(cv.state(), cv.state() + sys.size());
    r.plateau = detect_plateau(r.t, r.IS);
    r.plateau_normalized = detect_plateau(r.t, r.IS_normalized);
    r.IS_final = r.IS.back();
    r.IS_steady = r.plateau.found ? r.plateau.mean : r.IS_final;
    r.IS_steady_normalized = r.plateau_normalized.found ? r.plateau_normalized.mean : r.IS_normalized.back();
  };

  bool done = false;
  if (to_t_end) {
    integrate(opt.t_end, false, 0.0, 1.0);
    finish_from_series();
    r.path = "CVODE time integration to t_end";
    done = true;
  } else if (opt.steady_solver == "newton") {
    FvSystem* steady = problem.steady_system();
    if (!steady) {
      r.warnings.push_back("no Newton steady solve: " + problem.steady_unavailable() + "; used time integration");
    } else {
      const double t_warm = std::min(horizon, opt.warmup > 0.0 ? opt.warmup : problem.newton_warmup());
      integrate(t_warm, false, 0.0, 0.9);
      SteadyOptions so;
      so.ftol = 0.1 * opt.steady_tol;  // same measure as the time path's test, max|G|/lambda
      auto newton_from = [&](std::vector<double>& c) {
        r.newton = solve_steady(*steady, sys.mass_weights(), problem.initial_mass(), problem.conserved_row(), lambda, c, so);
        if (!r.newton.converged) return false;
        const auto [lo, hi] = problem.bounds(c.data());
        const double tol = std::max(1e-12, kNewtonBoundFactor * so.ftol);
        if (lo < -tol || hi > 1.0 + tol) {
          r.newton.converged = false;
          std::ostringstream os;
          os << "root outside 0 <= c <= 1 (c in [" << lo << ", " << hi << "])";
          r.newton.message = os.str();
          return false;
        }
        repair_bounds(c, sys.mass_weights(), stencil);  // below the solve's accuracy; conservative
        return true;
      };
      // Pseudo-transient continuation: CVODE on dc/dt = G(c) (the steady equations, no delay),
      // whose steps grow without bound as G -> 0. Returns max|G|/lambda at the end.
      auto pseudo_transient = [&](std::vector<double>& c) {
        IntegratorOptions po = io;
        po.max_step = 0.0;
        CvodeIntegrator pt(*steady, c, 0.0, po);
        const double tau_max = 1e6 / lambda;
        std::vector<double> g(sys.size());
        auto residual_of = [&](const double* x) {
          steady->rhs(0.0, x, g.data());
          double m = 0.0;
          for (double d : g) m = std::max(m, std::abs(d) / lambda);
          return m;
        };
        double res = INFINITY;
        // A state where BDF takes huge steps but G stays above tolerance is a limiter limit cycle, not a root.
        while (pt.time() < tau_max && res > so.ftol && pt.stats().steps < kPseudoSteps) {
          pt.step(tau_max);
          res = residual_of(pt.state());
        }
        r.pseudo += pt.stats();
        c.assign(pt.state(), pt.state() + sys.size());
        return res;
      };
      std::vector<double> c(cv.state(), cv.state() + sys.size()), low_root;
      std::ostringstream how;
      bool ok = newton_from(c);
      if (!ok) {
        // Limiter kinks can make exact Newton cycle; a Jacobian frozen over a few iterations often
        // does not (measured on an 80 x 32 drum). Same start, no extra time integration.
        r.warnings.push_back("exact Newton from the warm-up state did not converge (" + r.newton.message +
                             "); retried with the Jacobian refreshed every 5 iterations");
        c.assign(cv.state(), cv.state() + sys.size());
        so.setup_every = 5;
        ok = newton_from(c);
      }
      if (ok) {
        how << "KINSOL Newton steady solve (" << r.newton.iters << " iterations"
            << ") after a CVODE warm-up to t = " << t_warm << " s";
      } else if (problem.set_low_order(true)) {
        // Continuation: the monotone first-order variant has smooth fluxes and no limiter, and its
        // root is close to the second-order one (at layer Pe ~ 1e3...1e4 this is what converges).
        struct Restore {
          ContinuumProblem& p;
          ~Restore() { p.set_low_order(false); }
        } restore{problem};
        r.warnings.push_back("Newton with a refreshed Jacobian did not converge either (" + r.newton.message +
                             "); continued from the steady state of the first-order scheme");
        c.assign(cv.state(), cv.state() + sys.size());
        so.setup_every = 1;
        bool low_ok = newton_from(c);
        std::ostringstream low_how;
        low_how << r.newton.iters << " Newton iterations";
        if (!low_ok) {  // the first-order equations are smooth: pseudo-time reaches their root
          c.assign(cv.state(), cv.state() + sys.size());
          low_ok = pseudo_transient(c) <= so.ftol || newton_from(c);
          low_how.str("");
          low_how << "pseudo-transient, " << r.pseudo.steps << " steps";
        }
        problem.set_low_order(false);
        if (low_ok) {
          low_root = c;
          ok = newton_from(c);
          if (!ok) {
            c = low_root;
            so.setup_every = 5;
            ok = newton_from(c);
            so.setup_every = 1;
          }
          if (ok)
            how << "KINSOL Newton steady solve (" << r.newton.iters << " iterations) from the first-order scheme's steady "
                << "state (" << low_how.str() << "), after a CVODE warm-up to t = " << t_warm << " s";
          else
            r.warnings.push_back("Newton from the first-order steady state did not converge (" + r.newton.message + ")");
        } else {
          r.warnings.push_back("the first-order scheme's Newton did not converge (" + r.newton.message + ")");
        }
      }
      if (!ok) {
        // Globalisation: pseudo-transient continuation, i.e. CVODE on dc/dt = G(c) (the steady
        // equations, no delay), whose steps grow without bound as G -> 0; then Newton again.
        r.warnings.push_back("Newton did not converge (" + r.newton.message + "); used pseudo-transient continuation on the " +
                             std::string(low_root.empty() ? "steady equations from the warm-up state"
                                                          : "steady equations from the first-order steady state"));
        // From the first-order root when there is one: it is closer than the warm-up state.
        if (low_root.empty()) c.assign(cv.state(), cv.state() + sys.size());
        else c = low_root;
        const double res = pseudo_transient(c);
        if (res <= so.ftol) {
          // Converged in pseudo-time: mass is conserved by BDF and bounds by the projection.
          r.newton.converged = true;
          r.newton.residual_norm = res;
          r.newton.message = "converged by pseudo-transient continuation";
          how << "pseudo-transient CVODE on the steady equations (" << r.pseudo.steps
              << " steps, max|G|/lambda = " << res << ") after a CVODE warm-up to t = " << t_warm << " s";
        } else if (newton_from(c)) {
          how << "pseudo-transient CVODE on the steady equations (" << r.pseudo.steps
              << " steps) + KINSOL Newton steady solve (" << r.newton.iters << " iterations), after a CVODE warm-up to t = "
              << t_warm << " s";
        }
      }
      if (r.newton.converged) {
        const Intensity I = intensity_of_segregation(problem.steady_box_concentrations(c.data()));
        r.IS_steady = r.IS_final = I.IS;
        r.IS_steady_normalized = I.normalized;
        r.steady_reached = true;
        // Time to steady state: keep integrating (up to kSettleBudget warm-ups) until IS(t) is within 1 %.
        r.t_steady = settling_time(r.t, r.IS, I.IS);
        for (int chunk = 1; r.t_steady < 0.0 && chunk < kSettleBudget && cv.time() < horizon; ++chunk) {
          integrate(std::min(horizon, cv.time() + t_warm), false, 0.9, 0.9);
          r.t_steady = settling_time(r.t, r.IS, I.IS);
        }
        if (r.t_steady < 0.0) {
          std::ostringstream w;
          w << "IS(t) was not within 1 % of the steady IS by t = " << cv.time()
            << " s of time integration; the steady IS is exact, the time to reach it is unknown";
          r.warnings.push_back(w.str());
        }
        r.t_final = cv.time();
        r.c_final = c;
        r.mass_error = std::max(r.mass_error, problem.mass_error(c.data()));
        r.c_min = std::min(r.c_min, *std::min_element(c.begin(), c.end()));
        r.c_max = std::max(r.c_max, *std::max_element(c.begin(), c.end()));
        problem.adopt_steady_state(r.t_final, c.data());
        r.path = how.str();
        done = true;
      } else {
        r.warnings.push_back("the steady solve did not converge (" + r.newton.message +
                             "); continued by time integration");
      }
    }
  }
  if (!done) {
    integrate(horizon, true, 0.0, 1.0);
    finish_from_series();
    r.path = r.newton.attempted ? "CVODE time integration to steady state (after a failed Newton solve)"
                                : "CVODE time integration to steady state";
    if (!r.steady_reached) {
      std::ostringstream w;
      w << "steady state not reached by t_max = " << t_max << " s (residual " << r.residual.back()
        << " > steady_tol " << opt.steady_tol << "); IS_steady is the mean of the flattest tail found";
      r.warnings.push_back(w.str());
    }
  }
  bar.finish();
  r.stats = cv.stats();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace segflow
