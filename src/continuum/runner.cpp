// The steady-state ladder of a continuum run (runner.hpp), as named stages:
//   warm_up                CVODE on the full system for problem.newton_warmup() (or numerics.warmup)
//   newton_ladder          exact Newton -> Newton with a frozen Jacobian -> first-order
//                          continuation -> pseudo-transient continuation, each from the best
//                          state the previous rungs left
//   accept_steady          steady IS, and t_steady from the recorded (and extended) IS(t)
//   integrate_to_steady    the time path, and the fallback when no rung converges
#include "continuum/runner.hpp"
#include "continuum/steady_solve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "continuum/bound_repair.hpp"
#include "continuum/run_record.hpp"
#include "core/error.hpp"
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
// IS(t) must stay within the band for this fraction of a warm-up length (the tumbler: half a
// revolution, about one circulation through layer and bed) after it enters it before t_steady is
// accepted: stopping at the first sample inside (the end of a chunk) took a steep crossing into
// the band for settling (density ratio 10 on 10 tubes; validation/tumbler/NOTES.md, session 9).
constexpr double kSettleHold = 0.5;
// Settling chunks (one warm-up length each) before the approach of IS(t) may end the integration
// early: from then on, a chunk-mean distance to the steady IS that shrinks too slowly to reach the
// band within the budget stops it (t_steady is then reported as a lower bound).
constexpr int kSettleChunksBeforeCap = 2;
// ... "too slowly": the geometric projection lies beyond this many times the budget. Not 1: the
// approach accelerates near the band (nonlinear; size ratios 0.4-0.9 projected 40-62 s at 25 s
// and entered the band at ~30 s, session 9), so a projection only rules out a stalled approach.
constexpr double kSettleHopeless = 2.0;
// Step budget of the pseudo-transient continuation.
constexpr long kPseudoSteps = 5000;
// From a prolonged or neighbouring root, Newton that has not converged in this many iterations
// is cycling on the limiters' kinks (measured: 8-25 when it converges), so the next rung starts.
constexpr long kGuessIters = 40;
// From a guess, Newton-Krylov is tried first: GMRES with J v by differences of G, preconditioned
// by the KLU LU of the Jacobian refreshed every kKrylovSetupEvery iterations (as good as exact
// Newton per iteration, one factorisation per solve; measured 0.170 -> 0.088 s CPU at 56 tubes,
// 1.29 -> 0.57 s at 112, validation/tumbler/NOTES.md). Where it fails (high Peclet numbers: limiter
// kinks) the direct rungs follow unchanged. Above kKrylovLarge unknowns every 20: at 224 tubes
// (50 624) the solve takes 11 iterations and a second LU was ~20 % of the run; on the default grid
// every 20 made Newton-Krylov fail more often at high Peclet numbers (density ratio 20: 0.21 ->
// 0.36 s CPU), so small systems keep 10 (validation/tumbler/NOTES.md, session 7).
// Where the problem has a first-order variant (the tumbler), its Jacobian's LU preconditions
// instead, refreshed at every iteration: on the first-order pattern (5 neighbours, not 9) the LU
// has ~4.6x less fill and costs 20-25x less, and the fresh preconditioner takes fewer iterations
// than the stale second-order one (224 tubes: 13 -> 6 Newton, 79 -> 31 GMRES iterations, total
// 8.4 -> 2.5 s CPU; validation/tumbler/NOTES.md, session 8).
constexpr long kKrylovSetupEvery = 10, kKrylovSetupEveryLarge = 20;
constexpr std::size_t kKrylovLarge = 20000;

// On the Newton path (no steady test), IS(t) is sampled at most this many times per warm-up length
// (the tumbler: per revolution, 0.1 s at 12 RPM) instead of after every step: the box sampler was
// ~17 % of the t_steady integration, and t_steady is wanted to a few per cent (0.5 % of 20 s here).
constexpr double kSamplesPerWarmup = 50.0;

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

// Mean |IS - IS_steady| over the samples in (t0, t1].
double mean_distance(const std::vector<double>& t, const std::vector<double>& IS, double IS_steady, double t0, double t1) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > t0 && t[k] <= t1) sum += std::abs(IS[k] - IS_steady), ++n;
  return n > 0 ? sum / n : NAN;
}

IntegratorOptions integrator_options(const ContinuumProblem& problem, const NumericsOptions& opt) {
  IntegratorOptions io;
  io.rtol = opt.rtol;
  io.atol = opt.atol;
  io.max_steps = opt.max_steps;
  io.max_step = problem.max_step();
  return io;
}

// The initial state, with the problem's history rewound to start from it at t = 0.
std::vector<double> start_state(ContinuumProblem& problem) {
  auto c0 = problem.initial_state();
  problem.restart(c0.data());
  return c0;
}

// One run: the CVODE integrator on the full system, the recorded series and the result.
class ContinuumRun {
 public:
  ContinuumRun(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar)
      : p_(problem),
        opt_(opt),
        sys_(problem.system()),
        stencil_(sys_.jacobian_pattern()),
        io_(with_projection(integrator_options(problem, opt))),
        c0_(start_state(problem)),
        cv_(sys_, c0_, 0.0, io_),
        lambda_(problem.relaxation_rate()),
        t_max_(opt.t_max > 0.0 ? opt.t_max : 200.0 / lambda_),
        horizon_(opt.t_end > 0.0 ? opt.t_end : t_max_),
        bar_(problem.name(), progress_bar) {
    observe(0.0, c0_.data(), INFINITY);
  }

  ContinuumResult run();

 private:
  IntegratorOptions with_projection(IntegratorOptions io);
  void observe(double t, const double* c, double residual);
  void integrate(double stop_at, bool steady_test, double progress_lo, double progress_hi);
  void update_progress(double t, double res, double stop_at, bool steady_test, double lo, double hi);
  void finish_from_series();
  std::vector<double> warm_state() const { return {cv_.state(), cv_.state() + sys_.size()}; }
  bool newton_from(FvSystem& steady, std::vector<double>& c, const SteadyOptions& so);
  double pseudo_transient(FvSystem& steady, std::vector<double>& c, double ftol);
  bool newton_ladder(FvSystem& steady, std::vector<double>& c, double t_warm, std::string& how);
  bool first_order_continuation(FvSystem& steady, std::vector<double>& c, SteadyOptions& so, double t_warm,
                                std::vector<double>& low_root, std::string& how);
  void accept_steady(const std::vector<double>& c, double t_warm, const std::string& how);
  bool steady_by_newton();
  void integrate_to_steady();

  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  ContinuumProblem& p_;
  const NumericsOptions& opt_;
  FvSystem& sys_;
  ContinuumResult r_;
  const SparsityPattern stencil_;
  IntegratorOptions io_;
  std::vector<double> c0_;
  CvodeIntegrator cv_;
  const double lambda_, t_max_, horizon_;
  ProgressBar bar_;
  double first_residual_ = -1.0, progress_ = 0.0;
  bool thin_series_ = false;  // the Newton path's integrations: IS(t) every sample_dt, not every step
};

// Bound projection inside CVODE (run_record.hpp).
IntegratorOptions ContinuumRun::with_projection(IntegratorOptions io) {
  io.projection = bound_projection(sys_, stencil_, r_);
  return io;
}

void ContinuumRun::observe(double t, const double* c, double residual) { record_sample(r_, p_, t, c, residual); }

// Steps CVODE to stop_at; with `steady_test`, stops early at twice the time the steady test first held.
void ContinuumRun::integrate(double stop_at, bool steady_test, double progress_lo, double progress_hi) {
  const double t_min_steady = p_.newton_warmup(), sample_dt = t_min_steady / kSamplesPerWarmup;
  thin_series_ = thin_series_ && !steady_test;
  while (cv_.time() < stop_at) {
    // One-step mode: CVODE's own max-steps limit counts per call, so the budget is enforced here.
    if (static_cast<long>(r_.t.size()) > opt_.max_steps) {
      std::ostringstream os;
      os << "CVODE took numerics.max_steps = " << opt_.max_steps << " steps and reached only t = " << cv_.time()
         << " s of " << stop_at << " s (CV_TOO_MUCH_WORK); " << cv_.stats().summary();
      throw NumericalError(os.str());
    }
    const double t = cv_.step(stop_at);
    if (thin_series_ && t < r_.t.back() + sample_dt && t < stop_at) {  // between samples: bounds and mass only
      const auto [lo, hi] = p_.bounds(cv_.state());
      r_.c_min = std::min(r_.c_min, lo);
      r_.c_max = std::max(r_.c_max, hi);
      r_.mass_error = std::max(r_.mass_error, p_.mass_error(cv_.state()));
      continue;
    }
    const auto dcdt = cv_.derivative();
    double res = 0.0;
    for (double d : dcdt) res = std::max(res, std::abs(d));
    res /= lambda_;
    observe(t, cv_.state(), res);
    if (first_residual_ < 0) first_residual_ = std::max(res, opt_.steady_tol * 10);
    // Not before the warm-up time: a sharp segregated start can have dc/dt ~ 0 at t = 0
    // (nothing flows across a step yet), which is not a steady state.
    if (steady_test && !r_.steady_reached && res < opt_.steady_tol && t >= t_min_steady) {
      r_.steady_reached = true;
      r_.t_steady = t;
      stop_at = std::min(stop_at, 2.0 * t);
    }
    update_progress(t, res, stop_at, steady_test, progress_lo, progress_hi);
  }
}

void ContinuumRun::update_progress(double t, double res, double stop_at, bool steady_test, double lo, double hi) {
  if (!steady_test || r_.steady_reached)
    progress_ = lo + (hi - lo) * (r_.steady_reached ? 0.5 + 0.5 * t / stop_at : t / stop_at);
  else if (res > 0)
    progress_ = std::max(progress_, lo + (hi - lo) * 0.5 * std::log(first_residual_ / res) /
                                         std::log(first_residual_ / opt_.steady_tol));
  std::ostringstream detail;
  detail << "t = " << t << " s, IS = " << r_.IS.back();
  bar_.update(progress_, detail.str());
}

void ContinuumRun::finish_from_series() {
  r_.t_final = cv_.time();
  r_.c_final.assign(cv_.state(), cv_.state() + sys_.size());
  r_.plateau = detect_plateau(r_.t, r_.IS);
  r_.plateau_normalized = detect_plateau(r_.t, r_.IS_normalized);
  r_.IS_final = r_.IS.back();
  r_.IS_steady = r_.plateau.found ? r_.plateau.mean : r_.IS_final;
  r_.IS_steady_normalized = r_.plateau_normalized.found ? r_.plateau_normalized.mean : r_.IS_normalized.back();
}

bool ContinuumRun::newton_from(FvSystem& steady, std::vector<double>& c, const SteadyOptions& so) {
  r_.newton = checked_newton(p_, steady, stencil_, c, so);
  return r_.newton.converged;
}

// Pseudo-transient continuation: CVODE on dc/dt = G(c) (the steady equations, no delay), whose
// steps grow without bound as G -> 0. Returns max|G|/lambda at the end.
double ContinuumRun::pseudo_transient(FvSystem& steady, std::vector<double>& c, double ftol) {
  IntegratorOptions po = io_;
  po.max_step = 0.0;
  CvodeIntegrator pt(steady, c, 0.0, po);
  const double tau_max = 1e6 / lambda_;
  std::vector<double> g(sys_.size());
  auto residual_of = [&](const double* x) {
    steady.rhs(0.0, x, g.data());
    double m = 0.0;
    for (double d : g) m = std::max(m, std::abs(d) / lambda_);
    return m;
  };
  double res = INFINITY;
  // A state where BDF takes huge steps but G stays above tolerance is a limiter limit cycle, not a root.
  while (pt.time() < tau_max && res > ftol && pt.stats().steps < kPseudoSteps) {
    pt.step(tau_max);
    res = residual_of(pt.state());
  }
  r_.pseudo += pt.stats();
  c.assign(pt.state(), pt.state() + sys_.size());
  return res;
}

// Rung 3: the monotone first-order variant has smooth fluxes and no limiter, and its root is close
// to the second-order one (at layer Pe ~ 1e3...1e4 this is what converges). Newton (or pseudo-time)
// on it from the warm-up state, then second-order Newton from its root.
bool ContinuumRun::first_order_continuation(FvSystem& steady, std::vector<double>& c, SteadyOptions& so, double t_warm,
                                            std::vector<double>& low_root, std::string& how) {
  struct Restore {
    ContinuumProblem& p;
    ~Restore() { p.set_low_order(false); }
  } restore{p_};
  r_.warnings.push_back("Newton with a refreshed Jacobian did not converge either (" + r_.newton.message +
                        "); continued from the steady state of the first-order scheme");
  c = warm_state();
  so.setup_every = 1;
  bool low_ok = newton_from(steady, c, so);
  std::ostringstream low_how;
  low_how << r_.newton.iters << " Newton iterations";
  if (!low_ok) {  // the first-order equations are smooth: pseudo-time reaches their root
    c = warm_state();
    low_ok = pseudo_transient(steady, c, so.ftol) <= so.ftol || newton_from(steady, c, so);
    low_how.str("");
    low_how << "pseudo-transient, " << r_.pseudo.steps << " steps";
  }
  p_.set_low_order(false);
  if (!low_ok) {
    r_.warnings.push_back("the first-order scheme's Newton did not converge (" + r_.newton.message + ")");
    return false;
  }
  low_root = c;
  bool ok = newton_from(steady, c, so);
  if (!ok) {
    c = low_root;
    so.setup_every = 5;
    ok = newton_from(steady, c, so);
    so.setup_every = 1;
  }
  std::ostringstream os;
  if (ok)
    os << "KINSOL Newton steady solve (" << r_.newton.iters << " iterations) from the first-order scheme's steady "
       << "state (" << low_how.str() << "), after a CVODE warm-up to t = " << t_warm << " s";
  else
    r_.warnings.push_back("Newton from the first-order steady state did not converge (" + r_.newton.message + ")");
  how = os.str();
  return ok;
}

// Rungs 1-4 from the warm-up state; c holds the root when it returns true.
bool ContinuumRun::newton_ladder(FvSystem& steady, std::vector<double>& c, double t_warm, std::string& how) {
  SteadyOptions so;
  so.ftol = 0.1 * opt_.steady_tol;  // same measure as the time path's test, max|G|/lambda
  std::vector<double> low_root;
  bool ok = newton_from(steady, c, so);  // rung 1: exact Newton
  if (!ok) {
    // Rung 2. Limiter kinks can make exact Newton cycle; a Jacobian frozen over a few iterations
    // often does not (measured on an 80 x 32 drum). Same start, no extra time integration.
    r_.warnings.push_back("exact Newton from the warm-up state did not converge (" + r_.newton.message +
                          "); retried with the Jacobian refreshed every 5 iterations");
    c = warm_state();
    so.setup_every = 5;
    ok = newton_from(steady, c, so);
  }
  std::ostringstream os;
  if (ok) {
    os << "KINSOL Newton steady solve (" << r_.newton.iters << " iterations" << ") after a CVODE warm-up to t = " << t_warm
       << " s";
    how = os.str();
    return true;
  }
  if (p_.set_low_order(true) && first_order_continuation(steady, c, so, t_warm, low_root, how)) return true;
  // Rung 4. Globalisation: pseudo-transient continuation, from the first-order root when there is
  // one (it is closer than the warm-up state); then Newton again.
  r_.warnings.push_back("Newton did not converge (" + r_.newton.message + "); used pseudo-transient continuation on the " +
                        std::string(low_root.empty() ? "steady equations from the warm-up state"
                                                     : "steady equations from the first-order steady state"));
  c = low_root.empty() ? warm_state() : low_root;
  const double res = pseudo_transient(steady, c, so.ftol);
  if (res <= so.ftol) {
    // Converged in pseudo-time: mass is conserved by BDF and bounds by the projection.
    r_.newton.converged = true;
    r_.newton.residual_norm = res;
    r_.newton.message = "converged by pseudo-transient continuation";
    os << "pseudo-transient CVODE on the steady equations (" << r_.pseudo.steps << " steps, max|G|/lambda = " << res
       << ") after a CVODE warm-up to t = " << t_warm << " s";
  } else if (newton_from(steady, c, so)) {
    os << "pseudo-transient CVODE on the steady equations (" << r_.pseudo.steps
       << " steps) + KINSOL Newton steady solve (" << r_.newton.iters << " iterations), after a CVODE warm-up to t = "
       << t_warm << " s";
  }
  how = os.str();
  return r_.newton.converged;
}

// The root c is the steady state. t_steady: keep integrating the full system (up to kSettleBudget
// warm-ups) until IS(t) is within 1 % of the steady IS.
void ContinuumRun::accept_steady(const std::vector<double>& c, double t_warm, const std::string& how) {
  const Intensity I = intensity_of_segregation(p_.steady_box_concentrations(c.data()));
  r_.IS_steady = r_.IS_final = I.IS;
  r_.IS_steady_normalized = I.normalized;
  r_.steady_reached = true;
  r_.t_steady = opt_.t_steady ? settling_time(r_.t, r_.IS, I.IS) : NAN;
  const double band = kSettleFraction * std::abs(I.IS);
  double d_prev = NAN, projected = NAN;
  bool hopeless = false, touched = false;  // touched: IS(t) was in the band at some chunk's end
  const double hold = kSettleHold * t_warm;
  auto confirmed = [&] { return r_.t_steady >= 0.0 && cv_.time() >= r_.t_steady + hold * (1 - 1e-12); };
  for (int chunk = 1; opt_.t_steady && !confirmed() && chunk < kSettleBudget && cv_.time() < horizon_; ++chunk) {
    const double t0 = cv_.time();
    integrate(std::min(horizon_, r_.t_steady >= 0.0 ? r_.t_steady + hold : t0 + t_warm), false, 0.9, 0.9);
    r_.t_steady = settling_time(r_.t, r_.IS, I.IS);
    touched = touched || r_.t_steady >= 0.0;
    // Still outside the band: project the approach of the chunk-mean distance |IS - IS_steady|
    // geometrically; stop when it does not approach or would need more than the budget left.
    // Only whole chunks are compared (a shorter one after IS left the band again is mostly ripple).
    const bool whole = cv_.time() - t0 >= t_warm * (1 - 1e-9);
    const double d = whole ? mean_distance(r_.t, r_.IS, I.IS, t0, cv_.time()) : NAN;
    if (r_.t_steady < 0.0 && chunk >= kSettleChunksBeforeCap && d_prev > 0.0 && d > band) {
      const double q = d / d_prev;
      projected = q < 1.0 ? cv_.time() + t_warm * std::log(d / band) / std::log(1.0 / q) : INFINITY;
      if (projected > kSettleHopeless * t_warm * kSettleBudget) hopeless = true;
    }
    d_prev = d;
    if (hopeless) break;
  }
  if (opt_.t_steady && r_.t_steady < 0.0) {
    r_.t_steady_bound = cv_.time();
    std::ostringstream w;
    w << "IS(t) was not within 1 % of the steady IS by t = " << cv_.time()
      << " s of time integration: t_steady > " << cv_.time() << " s (a lower bound; ";
    if (std::isfinite(projected) && projected > cv_.time())
      w << "the approach of the last revolutions projects about " << projected << " s";
    else if (hopeless)
      w << "IS(t) was not approaching the steady IS over the last revolution";
    else if (touched)
      w << "IS(t) entered the band but left it again within " << hold << " s: a ripple about as large as the band";
    else
      w << "the integration budget was spent";
    w << "); the steady IS is exact";
    r_.warnings.push_back(w.str());
  }
  r_.t_final = cv_.time();
  r_.c_final = c;
  r_.mass_error = std::max(r_.mass_error, p_.mass_error(c.data()));
  r_.c_min = std::min(r_.c_min, *std::min_element(c.begin(), c.end()));
  r_.c_max = std::max(r_.c_max, *std::max_element(c.begin(), c.end()));
  p_.adopt_steady_state(r_.t_final, c.data());
  r_.path = how;
}

// The Newton path: warm-up, ladder, acceptance. false: no steady solve (time path follows).
bool ContinuumRun::steady_by_newton() {
  FvSystem* steady = p_.steady_system();
  if (!steady) {
    r_.warnings.push_back("no Newton steady solve: " + p_.steady_unavailable() + "; used time integration");
    return false;
  }
  std::vector<double> c = c0_;
  std::string how;
  if (!opt_.t_steady) {  // no time wanted: Newton from the initial state first, the warm-up only if it fails
    SteadyStats st;
    if (newton_from_guess(p_, opt_, c, st, how)) {
      r_.newton = st;
      accept_steady(c, 0.0, how + " from the initial state (no time integration on this grid)");
      return true;
    }
    r_.warnings.push_back("Newton from the initial state did not converge (" + st.message + "); warmed up by CVODE");
  }
  const double t_warm = std::min(horizon_, opt_.warmup > 0.0 ? opt_.warmup : p_.newton_warmup());
  thin_series_ = true;
  integrate(t_warm, false, 0.0, 0.9);  // warm-up
  c = warm_state();
  if (newton_ladder(*steady, c, t_warm, how)) {
    accept_steady(c, t_warm, how);
    return true;
  }
  r_.warnings.push_back("the steady solve did not converge (" + r_.newton.message + "); continued by time integration");
  return false;
}

void ContinuumRun::integrate_to_steady() {
  integrate(horizon_, true, 0.0, 1.0);
  finish_from_series();
  r_.path = r_.newton.attempted ? "CVODE time integration to steady state (after a failed Newton solve)"
                                : "CVODE time integration to steady state";
  if (!r_.steady_reached) {
    std::ostringstream w;
    w << "steady state not reached by t_max = " << t_max_ << " s (residual " << r_.residual.back() << " > steady_tol "
      << opt_.steady_tol << "); IS_steady is the mean of the flattest tail found";
    r_.warnings.push_back(w.str());
  }
}

ContinuumResult ContinuumRun::run() {
  if (opt_.t_end > 0.0) {
    integrate(opt_.t_end, false, 0.0, 1.0);
    finish_from_series();
    r_.path = "CVODE time integration to t_end";
  } else if (opt_.steady_solver != "newton" || !steady_by_newton()) {
    integrate_to_steady();
  }
  bar_.finish();
  r_.stats = cv_.stats();
  r_.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return std::move(r_);
}

}  // namespace

SteadyStats checked_newton(ContinuumProblem& p, FvSystem& steady, const SparsityPattern& stencil, std::vector<double>& c,
                           const SteadyOptions& so) {
  const auto& w = p.system().mass_weights();
  SteadyStats st = solve_steady(steady, w, p.initial_mass(), p.conserved_row(), p.relaxation_rate(), c, so);
  if (!st.converged) return st;
  const auto [lo, hi] = p.bounds(c.data());
  const double tol = std::max(1e-12, kNewtonBoundFactor * so.ftol);
  if (lo < -tol || hi > 1.0 + tol) {
    st.converged = false;
    std::ostringstream os;
    os << "root outside 0 <= c <= 1 (c in [" << lo << ", " << hi << "])";
    st.message = os.str();
    return st;
  }
  repair_bounds(c, w, stencil);  // below the solve's accuracy; conservative
  return st;
}

bool newton_from_guess(ContinuumProblem& p, const NumericsOptions& opt, std::vector<double>& c, SteadyStats& stats,
                       std::string& how) {
  FvSystem* steady = p.steady_system();
  if (!steady) return false;
  const SparsityPattern stencil = p.system().jacobian_pattern();
  SteadyOptions so;
  so.ftol = 0.1 * opt.steady_tol;
  const std::vector<double> guess = c;
  long iters = 0;
  FvSystem* first_order = opt.first_order_preconditioner ? p.steady_preconditioner() : nullptr;
  auto attempt = [&](long setup_every, long max_iters = kGuessIters, bool krylov = false) {
    so.krylov = krylov;
    so.setup_every = !krylov ? setup_every : c.size() >= kKrylovLarge ? kKrylovSetupEveryLarge : kKrylovSetupEvery;
    so.preconditioner = krylov ? first_order : nullptr;
    if (so.preconditioner) so.setup_every = 1;  // its LU is cheap: fresh at every iteration
    so.max_iters = max_iters;
    stats = checked_newton(p, *steady, stencil, c, so);
    iters += stats.iters;
    stats.iters = iters;
    return stats.converged;
  };
  how = first_order ? "KINSOL Newton-Krylov (first-order preconditioner)" : "KINSOL Newton-Krylov";
  if (opt.newton_krylov && attempt(1, kGuessIters, true)) return true;
  // Where Newton-Krylov fails (high Peclet numbers: the limiters' kinks), the smooth first-order
  // variant from the same guess, then the scheme from its root (the ladder's continuation, without
  // the time integration), before exact and frozen Newton from the guess: at size ratio 0.3 these
  // two each ran their 40 iterations without converging before the continuation did (28 tubes:
  // 143 -> 71 iterations; validation/tumbler/NOTES.md, session 9).
  if (p.set_low_order(true)) {
    c = guess;
    const bool low = attempt(1, SteadyOptions{}.max_iters);
    p.set_low_order(false);
    if (low) {
      const std::vector<double> low_root = c;
      how = "KINSOL Newton from the first-order scheme's steady state (itself by Newton from the same start)";
      if (attempt(1)) return true;
      c = low_root;
      if (attempt(5)) return true;
    }
  }
  c = guess;
  how = "KINSOL exact Newton";
  if (attempt(1)) return true;
  c = guess;  // limiter kinks: a Jacobian frozen over a few iterations often does not cycle
  how = "KINSOL Newton with the Jacobian refreshed every 5 iterations";
  return attempt(5);
}

ContinuumResult run_ladder(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar) {
  ContinuumRun run(problem, opt, progress_bar);
  return run.run();
}

}  // namespace segflow
