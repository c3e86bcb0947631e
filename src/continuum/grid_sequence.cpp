// Grid sequencing and the grid picked by accuracy (runner.hpp): a half-resolution companion
// is solved first (by Newton alone when a coarser grid, ContinuumProblem::t_steady_resolution,
// integrates for t_steady; else its ladder's time integration gives t_steady), each finer grid
// starts Newton from the coarser root, and two grids give a Richardson estimate of the error.
#include <chrono>
#include <memory>
#include <cmath>
#include <algorithm>
#include <sstream>

#include "continuum/baffle_periodic.hpp"
#include "continuum/steady_solve.hpp"
#include "measure/intensity.hpp"

namespace segflow {
namespace {

// Nominal order of the steady IS in the grid spacing: measured 1.8-2.0 on the tumbler's
// default sequence (validation/tumbler/NOTES.md S3.3), 2 for the shear cell's MUSCL scheme.
constexpr double kOrder = 2.0;
constexpr std::size_t kMinCompanion = 4;  // coarsest companion resolution
constexpr int kMaxLevels = 8;             // accuracy mode: at most 2^7 x the companion

bool sequencing_applies(ContinuumProblem& p, const NumericsOptions& opt) {
  return opt.grid_sequencing && opt.t_end <= 0.0 && opt.steady_solver == "newton" && p.steady_system() != nullptr &&
         p.resolution() >= 2 * kMinCompanion && p.resolution() % 2 == 0;
}

double steady_IS(const ContinuumProblem& p, const std::vector<double>& c) {
  return intensity_of_segregation(p.steady_box_concentrations(c.data())).IS;
}

// The Richardson estimate from the last two grids (ratio 2), and the order from the last three.
void estimate_error(ContinuumResult& r) {
  const std::size_t n = r.grids.size();
  if (n < 2) return;
  const double d = std::abs(r.grids[n - 1].IS - r.grids[n - 2].IS);
  r.IS_error = d / (std::pow(2.0, kOrder) - 1.0);
  r.IS_error_low = d / 3.0;   // order 2
  r.IS_error_high = d / 1.0;  // order 1
  if (n >= 3) {
    const double d0 = std::abs(r.grids[n - 2].IS - r.grids[n - 3].IS);
    if (d > 0.0 && d0 > 0.0) r.observed_order = std::log2(d0 / d);
  }
}

// The finer problem's steady state from the coarser root: Newton from the prolonged state, or
// first from `start` when it has the finer problem's size (continuation).
bool refine(ContinuumProblem& fine, const ContinuumProblem& coarse, const std::vector<double>& c_coarse,
            const NumericsOptions& opt, std::vector<double>& c, SteadyStats& st, std::string& how,
            const std::vector<double>& start = {}) {
  if (start.size() == fine.system().size()) {
    c = start;
    if (newton_from_guess(fine, opt, c, st, how)) {
      how += ", from the given start (continuation)";
      return true;
    }
  }
  c = fine.prolong(coarse, c_coarse.data());
  if (c.size() != fine.system().size()) return false;
  if (!newton_from_guess(fine, opt, c, st, how)) return false;
  how += ", from the coarser root";
  return true;
}

// Result on `target` from its root, with the companion's series and t_steady.
void adopt_root(ContinuumResult& r, ContinuumProblem& target, const std::vector<double>& c, const SteadyStats& st) {
  const Intensity I = intensity_of_segregation(target.steady_box_concentrations(c.data()));
  r.IS_steady = r.IS_final = I.IS;
  r.IS_steady_normalized = I.normalized;
  r.newton = st;
  r.c_final = c;
  r.mass_error = target.mass_error(c.data());
  r.c_min = *std::min_element(c.begin(), c.end());
  r.c_max = *std::max_element(c.begin(), c.end());
  target.adopt_steady_state(r.t_final, c.data());
}

std::string sequence_path(const ContinuumResult& r, const std::string& companion_path, const std::string& clock_path) {
  std::ostringstream os;
  os << "grid sequencing: companion grid " << r.grids.front().resolution << " (" << companion_path;
  if (!clock_path.empty())
    os << "; t_steady and IS(t) from grid " << r.t_steady_resolution << ": " << clock_path << ")";
  else
    os << (r.t_steady_resolution > 0 ? "; gives t_steady and IS(t))" : ")");
  for (std::size_t k = 1; k < r.grids.size(); ++k)
    os << " -> grid " << r.grids[k].resolution << ": " << r.grids[k].how << " (" << r.grids[k].newton_iters << " iterations)";
  return os.str();
}

ContinuumResult::Grid grid_of(ContinuumProblem& p, double IS, long iters, const std::string& how = {}) {
  return {p.resolution(), p.system().size(), IS, iters, how};
}

// The grid that gives t_steady when it is coarser than the companion (nullptr: the companion does).
std::unique_ptr<ContinuumProblem> t_steady_problem(const ContinuumProblem& companion, const NumericsOptions& opt) {
  if (!opt.t_steady) return nullptr;
  const std::size_t n = opt.t_steady_grid > 0 ? static_cast<std::size_t>(opt.t_steady_grid) : companion.t_steady_resolution();
  if (n == 0 || n >= companion.resolution()) return nullptr;
  return companion.at_resolution(n);
}

// t_steady and the IS(t) series from the whole ladder (warm-up, Newton, settling) on `clock`;
// false when its Newton did not converge (the companion then integrates instead).
bool t_steady_from(ContinuumProblem& clock, const NumericsOptions& copt, bool progress_bar, ContinuumResult& r,
                   std::string& how, std::vector<double>* root = nullptr) {
  ContinuumResult c = run_ladder(clock, copt, progress_bar);
  if (!c.newton.converged) return false;
  r.t = std::move(c.t), r.IS = std::move(c.IS), r.IS_normalized = std::move(c.IS_normalized);
  r.residual = std::move(c.residual);
  r.t_steady = c.t_steady, r.t_steady_bound = c.t_steady_bound, r.t_final = c.t_final, r.stats = c.stats;
  r.t_steady_resolution = clock.resolution();
  for (const auto& w : c.warnings) r.warnings.push_back("grid " + std::to_string(clock.resolution()) + " (t_steady): " + w);
  how = c.path;
  if (root) *root = std::move(c.c_final);
  return true;
}

// Companion on `companion`, then Newton on each problem of `finer` in turn (coarse to fine).
// Returns false (r untouched beyond the companion) when Newton fails on a finer grid.
bool run_sequence(ContinuumProblem& companion, const std::vector<ContinuumProblem*>& finer, const NumericsOptions& opt,
                  bool progress_bar, ContinuumResult& r, const std::vector<double>& start = {}) {
  NumericsOptions copt = opt;
  copt.grid_sequencing = false;
  std::unique_ptr<ContinuumProblem> clock = t_steady_problem(companion, opt);
  std::string clock_path;
  if (clock) {
    // The coarser grid first: its ladder (warm-up, Newton, settling) gives t_steady and IS(t), and
    // its root is the companion's Newton start (closer than the initial state: at high Peclet
    // numbers Newton from the initial state fails on the companion, whose warm-up then took most
    // of the run; validation/tumbler/NOTES.md, session 9).
    ContinuumResult t_run;
    std::vector<double> clock_root;
    if (t_steady_from(*clock, copt, progress_bar, t_run, clock_path, &clock_root)) {
      std::vector<double> c = companion.prolong(*clock, clock_root.data());
      SteadyStats st;
      std::string how;
      if (c.size() == companion.system().size() && newton_from_guess(companion, opt, c, st, how)) {
        r = std::move(t_run);
        r.newton = st;
        r.c_final = c;
        r.steady_reached = true;
        r.IS_steady = steady_IS(companion, c);
        r.path = how + " from the root of grid " + std::to_string(clock->resolution());
      } else {  // the companion by its own ladder, without time (t_steady is the clock's)
        NumericsOptions nopt = copt;
        nopt.t_steady = false;
        r = run_ladder(companion, nopt, progress_bar);
        if (!r.newton.converged) return false;
        r.t = std::move(t_run.t), r.IS = std::move(t_run.IS), r.IS_normalized = std::move(t_run.IS_normalized);
        r.residual = std::move(t_run.residual);
        r.t_steady = t_run.t_steady, r.t_steady_bound = t_run.t_steady_bound, r.t_final = t_run.t_final, r.stats = t_run.stats;
        r.t_steady_resolution = t_run.t_steady_resolution;
        r.warnings.insert(r.warnings.end(), t_run.warnings.begin(), t_run.warnings.end());
      }
    } else {
      const std::string w = "grid " + std::to_string(clock->resolution()) +
                            " (t_steady) did not reach a steady state by Newton; the companion integrated instead";
      clock.reset();
      r = run_ladder(companion, copt, progress_bar);
      r.warnings.insert(r.warnings.begin(), w);
    }
  } else {
    r = run_ladder(companion, copt, progress_bar);
  }
  if (!r.newton.converged) return false;
  const std::string companion_path = r.path;
  if (!clock) r.t_steady_resolution = opt.t_steady ? companion.resolution() : 0;
  r.grids = {grid_of(companion, r.IS_steady, r.newton.iters)};
  const ContinuumProblem* coarse = &companion;
  std::vector<double> c_coarse = r.c_final, c;
  for (ContinuumProblem* fine : finer) {
    SteadyStats st;
    std::string how;
    if (!refine(*fine, *coarse, c_coarse, opt, c, st, how, fine == finer.back() ? start : std::vector<double>{})) {
      r.warnings.push_back("Newton on grid " + std::to_string(fine->resolution()) +
                           " from the coarser root did not converge (" + st.message + ")");
      return false;
    }
    r.grids.push_back(grid_of(*fine, steady_IS(*fine, c), st.iters, how));
    adopt_root(r, *fine, c, st);
    coarse = fine;
    c_coarse = c;
  }
  estimate_error(r);
  r.path = sequence_path(r, companion_path, clock_path);
  return true;
}

}  // namespace

ContinuumResult run_continuum(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar,
                              const std::vector<double>& start) {
  if (!sequencing_applies(problem, opt)) return run_ladder(problem, opt, progress_bar);
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<ContinuumProblem> companion = problem.at_resolution(problem.resolution() / 2);
  ContinuumResult r;
  if (!companion || !run_sequence(*companion, {&problem}, opt, progress_bar, r, start)) {
    std::vector<std::string> earlier = r.warnings;
    NumericsOptions own = opt;
    own.grid_sequencing = false;
    r = run_ladder(problem, own, progress_bar);
    r.warnings.insert(r.warnings.begin(), earlier.begin(), earlier.end());
    if (companion) r.warnings.push_back("grid sequencing failed; solved on the case's grid alone");
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

ContinuumResult run_continuum_case(LoadedCase& L, bool progress_bar, const std::vector<double>& start) {
  const NumericsOptions& opt = L.numerics;
  ContinuumProblem& base = *L.problem;
  if (base.period() > 0.0) return run_periodic(base, opt, progress_bar);  // the baffled drum (issue 13)
  if (!(opt.accuracy > 0.0) || !sequencing_applies(base, opt)) return run_continuum(base, opt, progress_bar, start);
  // Double from the companion of the case's grid until the estimate meets the accuracy.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<ContinuumProblem>> levels;
  levels.push_back(base.at_resolution(base.resolution() / 2));
  levels.push_back(levels.back() ? levels.back()->at_resolution(2 * levels.back()->resolution()) : nullptr);
  ContinuumResult r;
  if (!levels[0] || !levels[1] || !run_sequence(*levels[0], {levels[1].get()}, opt, progress_bar, r))
    return run_continuum(base, opt, progress_bar);
  while (!(r.IS_error <= opt.accuracy * std::abs(r.IS_steady)) && static_cast<int>(levels.size()) < kMaxLevels) {
    auto next = levels.back()->at_resolution(2 * levels.back()->resolution());
    std::vector<double> c;
    SteadyStats st;
    std::string how;
    if (!next || !refine(*next, *levels.back(), r.c_final, opt, c, st, how)) {
      r.warnings.push_back("grid " + std::to_string(2 * levels.back()->resolution()) +
                           ": Newton from the coarser root did not converge; the result is on the previous grid");
      break;
    }
    r.grids.push_back(grid_of(*next, steady_IS(*next, c), st.iters, how));
    adopt_root(r, *next, c, st);
    levels.push_back(std::move(next));
    estimate_error(r);
  }
  for (std::size_t k = 2; k < r.grids.size(); ++k)
    r.path += " -> grid " + std::to_string(r.grids[k].resolution) + ": " + r.grids[k].how + " (" +
              std::to_string(r.grids[k].newton_iters) + " iterations)";
  if (!(r.IS_error <= opt.accuracy * std::abs(r.IS_steady)))
    r.warnings.push_back("numerics.accuracy not met: the Richardson estimate is " + std::to_string(r.IS_error / r.IS_steady) +
                         " of IS on the finest grid solved");
  // The writers see the chosen grid.
  for (auto& p : levels)
    if (p && p->resolution() == r.grids.back().resolution) {
      L.problem = std::move(p);
      break;
    }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace segflow
