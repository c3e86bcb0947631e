// What every continuum run (steady: runner.cpp, periodic: baffle_periodic.cpp) does at each
// CVODE step: project the state back into 0 <= c <= 1, and record IS, bounds and mass error.
#pragma once
#include <functional>

#include "continuum/problem.hpp"
#include "continuum/runner.hpp"
#include "time/fv_system.hpp"

namespace segflow {

// A CVODE projection (IntegratorOptions::projection) by repair_bounds on `sys`'s mass weights;
// each repair counts in r.bound_repairs and r.max_bound_violation. `sys`, `stencil` and `r`
// must outlive the integrator that holds it.
std::function<bool(double, double*, double*)> bound_projection(const FvSystem& sys, const SparsityPattern& stencil,
                                                                ContinuumResult& r);

// Appends one sample (t, IS on the §5 boxes, IS normalized, residual) to r and updates its
// c_min, c_max and mass_error.
void record_sample(ContinuumResult& r, ContinuumProblem& p, double t, const double* c, double residual);

}  // namespace segflow
