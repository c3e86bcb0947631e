// Reading a continuum case: choose geometry, closure and diffusion model from the raw input,
// build the schema they imply, validate everything, and construct the problem.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "models/mixture.hpp"
#include "continuum/problem.hpp"
#include "core/case.hpp"
#include "models/closure.hpp"
#include "models/diffusion.hpp"
#include "models/parameter_set.hpp"

namespace segflow {

Schema continuum_schema(const std::string& geometry, const std::string& closure, const std::string& diffusion);

struct NumericsOptions {
  double rtol = 1e-6, atol = 1e-10;
  double t_end = 0.0;       // s; > 0: integrate to t_end instead of stopping at steady state
  double t_max = 0.0;       // s; steady search gives up here
  double steady_tol = 1e-6; // max|dc/dt| / lambda below which the state counts as steady
  long max_steps = 500000;
  std::string steady_solver = "newton";  // "newton" (KINSOL after a CVODE warm-up) or "time"
  double warmup = 0.0;                   // s; 0: the problem's newton_warmup()
  bool grid_sequencing = true;           // Newton path: solve a half-resolution companion first
  double accuracy = 0.0;                 // relative IS tolerance that picks the grid (0: the case's grid)
  bool t_steady = true;                  // Newton path: time-integrate for t_steady (false: Newton from the initial state, no time)
  long t_steady_grid = 0;                // grid of the t_steady integration (0: the problem's choice; see problem.hpp)
  bool newton_krylov = true;             // Newton from a guess: Newton-Krylov with a stale-LU preconditioner first
  bool first_order_preconditioner = true;  // ... that LU from the first-order scheme's Jacobian, where there is one
};

struct LoadedCase {
  Case resolved;
  Mixture mixture;
  ClosureContext closure_context;
  std::shared_ptr<const Closure> closure;
  std::shared_ptr<const DiffusionModel> diffusion;
  std::string geometry, closure_name, diffusion_name;
  ParameterSetChoice parameter_set;  // closure.parameter_set and which values came from it
  NumericsOptions numerics;
  std::vector<std::string> warnings;
  std::unique_ptr<ContinuumProblem> problem;
};

// Throws InputError (file:line:col, key, expectation) on any bad input; creates no files.
// Returned by pointer: the closure context points into the mixture, which must not move.
std::unique_ptr<LoadedCase> load_continuum_case(RawCase raw, const std::vector<Override>& overrides);

}  // namespace segflow
