// Shared by the rheology_fit_*.cpp files (not part of the models' interface): the weighted
// nonlinear least-squares solver and the selection of the measured points a fit uses.
#pragma once
#include <Eigen/Dense>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "models/rheology_fit.hpp"

namespace segflow::rheology_fit_detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDefaultG = 9.81;  // m/s^2, when a CSV gives no g_n

inline std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Weighted nonlinear least squares (rheology_fit_solver.cpp).

// f(x; p) and its gradient with respect to every entry of the full parameter vector p.
using Model = std::function<double(double x, const Eigen::VectorXd& p, Eigen::VectorXd& grad)>;

struct Problem {
  std::string function, equation;
  std::vector<std::string> names;
  Eigen::VectorXd p0;      // full parameter vector: start values of free, values of fixed ones
  std::vector<bool> free;  // per parameter
  std::vector<double> x, y, sigma;  // sigma empty: unweighted
  std::vector<double> x_sigma;      // errors on x (NaN: none), for the effective variance
  Model model;
};

struct LmResult {
  Eigen::VectorXd p;
  double chi2 = 0.0;
  int iterations = 0;
  Eigen::MatrixXd J;  // weighted Jacobian at p
};

// Levenberg-Marquardt with Marquardt's diagonal scaling; stops when the step is below 1e-13 of
// every free parameter (a zero-residual problem converges quadratically, so exact data are
// recovered to round-off) or when no step lowers chi2.
LmResult levenberg_marquardt(const Problem& pr, Eigen::VectorXd p);

// Weighted linear least squares min sum w_i (b_i - C_i theta)^2, for start values.
Eigen::VectorXd weighted_linear(const Eigen::MatrixXd& C, const Eigen::VectorXd& b, const Eigen::VectorXd& w);

// Runs the fit and fills the result: covariance (J^T W J)^-1, scaled by reduced chi2 unless the
// caller asked for the given errors as absolute.
FitResult solve(const Problem& given, const FitOptions& opt);

// ---------------------------------------------------------------------------------------------
// Data selection (rheology_fit_select.cpp).

// The [rheology] values: the defaults with the fixed ones (--set) over them.
ParamValues rheology_values(const ParamValues& fixed);

struct Column {
  std::vector<double> I, y, sigma, I_err;
  std::vector<const RheologyPoint*> from;
};

// The points that measured `y` (and I), with their errors: all or none must carry one.
Column select(const RheologyData& data, const char* fn, const char* yname, double RheologyPoint::*y,
              double RheologyPoint::*err, bool positive);

// At least as many points as free parameters, and at least one free parameter.
void require_points(const Column& c, const Problem& pr);

inline bool is_fixed(const FitOptions& opt, const char* name) { return opt.fixed.has(name); }

}  // namespace segflow::rheology_fit_detail
