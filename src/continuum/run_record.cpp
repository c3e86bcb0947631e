#include "continuum/run_record.hpp"

#include <algorithm>
#include <vector>

#include "continuum/bound_repair.hpp"
#include "measure/intensity.hpp"

namespace segflow {

// BDF can overshoot [0, 1] by up to the local error tolerance, and CVODE's WRMS error norm lets a
// single cell take ~sqrt(N) times rtol. Projecting inside CVODE (rather than repairing and
// restarting) keeps the order and step size of the method.
std::function<bool(double, double*, double*)> bound_projection(const FvSystem& sys, const SparsityPattern& stencil,
                                                                ContinuumResult& r) {
  return [&sys, &stencil, &r, work = std::vector<double>(sys.size())](double, double* y, double* corr) mutable {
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
}

void record_sample(ContinuumResult& r, ContinuumProblem& p, double t, const double* c, double residual) {
  const Intensity I = intensity_of_segregation(p.box_concentrations(t, c));
  r.t.push_back(t);
  r.IS.push_back(I.IS);
  r.IS_normalized.push_back(I.normalized);
  r.residual.push_back(residual);
  const auto [lo, hi] = p.bounds(c);
  r.c_min = std::min(r.c_min, lo);
  r.c_max = std::max(r.c_max, hi);
  r.mass_error = std::max(r.mass_error, p.mass_error(c));
}

}  // namespace segflow
