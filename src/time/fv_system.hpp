// The physics operator of a finite-volume discretisation: dc/dt = rhs(t, c), the sparsity
// pattern of its Jacobian, and the cell volumes that define conserved mass. It knows nothing
// of SUNDIALS and of any geometry; the integrators next to it (cvode_integrator, kinsol_steady) use it.
#pragma once
#include <cstddef>
#include <vector>

namespace segflow {

// Compressed sparse column pattern (KLU's and SUNDIALS' CSC layout).
struct SparsityPattern {
  std::size_t n = 0;
  std::vector<long> col_ptr;  // size n+1
  std::vector<long> row_idx;  // sorted within each column
  std::size_t nnz() const { return row_idx.size(); }
  // Builds from per-row column lists (the stencil of each equation).
  static SparsityPattern from_row_stencils(const std::vector<std::vector<long>>& cols_of_row);
};

class FvSystem {
 public:
  virtual ~FvSystem() = default;
  virtual std::size_t size() const = 0;
  // dcdt = d c / dt. May throw; the integrator turns exceptions into solver flags.
  virtual void rhs(double t, const double* c, double* dcdt) = 0;
  virtual SparsityPattern jacobian_pattern() const = 0;
  // Weights w_i such that sum_i w_i c_i is the conserved species mass.
  virtual const std::vector<double>& mass_weights() const = 0;
  // Called after every accepted step (history for delay terms, e.g. a tumbler's bed).
  virtual void on_step_accepted(double /*t*/, const double* /*c*/) {}
};

// Column-coloured finite-difference Jacobian on a fixed pattern: one rhs evaluation per colour.
class ColouredJacobian {
 public:
  explicit ColouredJacobian(const SparsityPattern& p);
  // Fills `values` (length nnz, CSC order of the pattern) with d rhs / d c at (t, c).
  // `f0` is rhs(t, c), already known to the caller.
  void evaluate(FvSystem& sys, double t, const double* c, const double* f0, double* values);
  int colours() const { return n_colours_; }
  const SparsityPattern& pattern() const { return p_; }

 private:
  SparsityPattern p_;
  std::vector<int> colour_;  // per column
  int n_colours_ = 0;
  std::vector<double> cp_, fp_;
};

}  // namespace segflow
