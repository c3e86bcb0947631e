// Complex modes e^{lambda t} of a linear delay system whose delays act on single columns:
//   dc/dt = J0 c(t) + sum_j D(:, j) c_j(t - tau_j)        (D(:, j) = 0 where tau_j is unused)
// A mode solves the nonlinear eigenproblem T(lambda) v = 0 with
//   T(lambda) = J0 + D diag(e^{-lambda tau}) - lambda I.
// delay_mode.hpp finds real modes only; the slowest decay of a recirculating system (the
// tumbler's bed feeding its layer) is a complex pair: the ripple of IS(t) at the circulation
// period. Method: for fixed lambda, the eigenvalue mu of T(lambda) nearest 0 by complex
// inverse iteration on one sparse LU (Eigen SparseLU); the outer iteration is the secant method
// on mu(lambda) = 0 in the complex plane.
#pragma once
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "time/fv_system.hpp"

namespace segflow {

struct DelaySystem {
  SparsityPattern pattern;      // of J0 and D (CSC)
  std::vector<double> J0, D;    // values in the pattern's order
  std::vector<double> tau;      // per column, s (0 where the column carries no delay)
};

struct ComplexMode {
  bool found = false;
  std::complex<double> lambda;  // 1/s: the mode is e^{lambda t}; decay rate -Re, angular frequency Im
  double residual = 0.0;        // |T(lambda) v| / |lambda| for the unit vector v
  int factorisations = 0, solves = 0;
  std::vector<std::complex<double>> mode;  // v, unit 2-norm
  std::string message;
};

// The mode reached from lambda0 (which selects the branch).
ComplexMode delay_mode_near(const DelaySystem& sys, std::complex<double> lambda0);

// The delay system linearised at c from `system_at(sigma)` (delay_mode.hpp's convention: a delay
// tau enters with the gain e^{sigma tau}): sigma = -inf gives J0 (gain 0), sigma = 0 gives J0 + D
// (gain 1). delay_columns lists (column, tau). One coloured FD Jacobian per gain.
DelaySystem linear_delay_system(const std::function<FvSystem&(double)>& system_at, const std::vector<double>& c,
                                const std::vector<std::pair<std::size_t, double>>& delay_columns);

}  // namespace segflow
