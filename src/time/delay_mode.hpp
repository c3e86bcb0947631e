// The slowest decaying mode e^{-sigma t} of a system linearised at a steady state, for systems
// whose linearisation depends on sigma: a delay system dc/dt = A c(t) + sum_k B_k c(t - tau_k)
// has modes where (A + sum_k B_k e^{sigma tau_k} + sigma I) v = 0, a nonlinear eigenproblem.
// Without delays M(sigma) = A and this is the eigenvalue -sigma of A nearest the start.
//
// Method: for a fixed sigma, the eigenvalue mu of M(sigma) + sigma I nearest 0 by shift-invert
// (inverse) iteration on one sparse LU (Eigen SparseLU); the outer iteration is the secant
// method on mu(sigma) = 0. Only real modes are found: a complex pair nearest the shift makes the
// inner iteration fail its residual test, and found = false says so.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "time/fv_system.hpp"

namespace segflow {

struct DecayMode {
  bool found = false;
  double sigma = 0.0;      // 1/s: the mode decays as e^{-sigma t}
  double residual = 0.0;   // |(M + sigma I) v| / (sigma |v|) of the returned mode
  int jacobians = 0;       // M(sigma) evaluations (each one coloured FD Jacobian + one LU)
  int solves = 0;          // LU solves of the inner iterations
  std::vector<double> mode;  // v, unit 2-norm
  std::string message;
};

// system_at(sigma) returns the system whose rhs Jacobian at c is M(sigma) (it may be the same
// object, reconfigured). sigma0 > 0: the start, which selects the branch that is followed.
DecayMode slowest_decay(const std::function<FvSystem&(double)>& system_at, const std::vector<double>& c, double sigma0);

}  // namespace segflow
