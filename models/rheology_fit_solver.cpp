// Weighted nonlinear least squares for the rheology fits: Levenberg-Marquardt, the linear start
// values, and the covariance and warnings of a fit (rheology_fit_internal.hpp).
#include <cmath>

#include "core/error.hpp"
#include "models/rheology_fit_internal.hpp"

namespace segflow::rheology_fit_detail {
namespace {

std::vector<int> free_indices(const Problem& pr) {
  std::vector<int> idx;
  for (int j = 0; j < static_cast<int>(pr.free.size()); ++j)
    if (pr.free[j]) idx.push_back(j);
  return idx;
}

// Residuals r_i = (y_i - f_i)/sigma_i and their Jacobian -dr/dp over the free parameters.
double evaluate(const Problem& pr, const std::vector<int>& idx, const Eigen::VectorXd& p, Eigen::VectorXd& r,
                Eigen::MatrixXd& J) {
  const int n = static_cast<int>(pr.x.size()), m = static_cast<int>(idx.size());
  r.resize(n);
  J.resize(n, m);
  Eigen::VectorXd g(p.size());
  for (int i = 0; i < n; ++i) {
    g.setZero();
    const double f = pr.model(pr.x[i], p, g);
    const double w = pr.sigma.empty() ? 1.0 : 1.0 / pr.sigma[i];
    r[i] = (pr.y[i] - f) * w;
    for (int j = 0; j < m; ++j) J(i, j) = g[idx[j]] * w;
  }
  return r.squaredNorm();
}

}  // namespace

// Levenberg-Marquardt with Marquardt's diagonal scaling; stops when the step is below 1e-13 of
// every free parameter (a zero-residual problem converges quadratically, so exact data are
// recovered to round-off) or when no step lowers chi2.
LmResult levenberg_marquardt(const Problem& pr, Eigen::VectorXd p) {
  const std::vector<int> idx = free_indices(pr);
  Eigen::VectorXd r, rt;
  Eigen::MatrixXd J, Jt;
  double chi2 = evaluate(pr, idx, p, r, J);
  if (!std::isfinite(chi2)) throw NumericalError(pr.function + " fit: the start values give a non-finite chi2");
  double lambda = 1e-3;
  int it = 0;
  for (; it < 500; ++it) {
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false, converged = false;
    while (!accepted && lambda < 1e20) {
      Eigen::MatrixXd M = A;
      for (int j = 0; j < M.rows(); ++j) M(j, j) += lambda * std::max(A(j, j), 1e-300);
      const Eigen::VectorXd delta = M.ldlt().solve(g);
      Eigen::VectorXd pt = p;
      for (int j = 0; j < static_cast<int>(idx.size()); ++j) pt[idx[j]] += delta[j];
      const double chi2t = evaluate(pr, idx, pt, rt, Jt);
      if (std::isfinite(chi2t) && chi2t <= chi2) {
        accepted = true;
        converged = true;
        for (int j = 0; j < static_cast<int>(idx.size()); ++j)
          if (std::abs(delta[j]) > 1e-13 * (std::abs(p[idx[j]]) + 1e-13)) converged = false;
        p = pt;
        chi2 = chi2t;
        r = rt;
        J = Jt;
        lambda = std::max(lambda / 10.0, 1e-15);
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted || converged || chi2 == 0.0) break;
  }
  return {p, chi2, it + 1, J};
}

// Weighted linear least squares min sum w_i (b_i - C_i theta)^2, for start values.
Eigen::VectorXd weighted_linear(const Eigen::MatrixXd& C, const Eigen::VectorXd& b, const Eigen::VectorXd& w) {
  const Eigen::VectorXd s = w.cwiseSqrt();
  return (s.asDiagonal() * C).colPivHouseholderQr().solve(s.cwiseProduct(b));
}

// Effective variance: sigma_eff from the slope at the current estimate, refit, until p settles;
// leaves the iterated sigma and the settled start in `pr`.
namespace {
void iterate_effective_variance(Problem& pr) {
  const std::vector<double> sy = pr.sigma;
  Eigen::VectorXd p = levenberg_marquardt(pr, pr.p0).p;
  Eigen::VectorXd g(p.size());
  for (int it = 0; it < 50; ++it) {
    for (std::size_t i = 0; i < pr.x.size(); ++i) {
      const double sx = std::isfinite(pr.x_sigma[i]) ? pr.x_sigma[i] : 0.0;
      const double h = 1e-6 * pr.x[i];
      const double slope = (pr.model(pr.x[i] + h, p, g) - pr.model(pr.x[i] - h, p, g)) / (2 * h);
      pr.sigma[i] = std::hypot(sy[i], slope * sx);
    }
    const Eigen::VectorXd pn = levenberg_marquardt(pr, p).p;
    const bool settled = ((pn - p).array().abs() <= 1e-12 * (p.array().abs() + 1e-12)).all();
    p = pn;
    if (settled) break;
  }
  pr.p0 = p;
}
}  // namespace

// Runs the fit and fills the result: covariance (J^T W J)^-1, scaled by reduced chi2 unless the
// caller asked for the given errors as absolute.
FitResult solve(const Problem& given, const FitOptions& opt) {
  Problem pr = given;
  bool any_x_err = false;
  for (double e : pr.x_sigma) any_x_err = any_x_err || std::isfinite(e);
  if (opt.use_I_errors && any_x_err) {
    if (pr.sigma.empty())
      throw InputError(pr.function + " fit: errors on I need errors on the fitted quantity too (effective variance)");
    iterate_effective_variance(pr);
  }
  const std::vector<int> idx = free_indices(pr);
  const int n = static_cast<int>(pr.x.size()), m = static_cast<int>(idx.size());
  const LmResult lm = levenberg_marquardt(pr, pr.p0);
  FitResult res;
  res.function = pr.function;
  res.equation = pr.equation;
  res.n_points = n;
  res.dof = n - m;
  res.iterations = lm.iterations;
  res.weighted = !pr.sigma.empty();
  res.chi2 = lm.chi2;
  res.reduced_chi2 = res.dof > 0 ? lm.chi2 / res.dof : kNaN;
  res.I = pr.x;
  res.y = pr.y;
  res.y_err = given.sigma;
  res.I_err = pr.x_sigma;
  res.effective_variance = opt.use_I_errors && any_x_err;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(lm.J);
  qr.setThreshold(1e-12);
  if (qr.rank() < m)
    throw InputError(pr.function + " fit: the parameters are not all determined by these " + std::to_string(n) +
                     " points (rank " + std::to_string(qr.rank()) + " of " + std::to_string(m) +
                     "); add points spread in I, or fix a parameter with --set NAME=VALUE");
  const Eigen::MatrixXd cov_abs = (lm.J.transpose() * lm.J).inverse();
  res.se_scaled = !(res.weighted && opt.absolute_sigma);
  Eigen::MatrixXd cov = cov_abs;
  if (res.se_scaled) cov *= res.dof > 0 ? res.reduced_chi2 : kNaN;
  res.covariance = cov;
  for (int j = 0, k = 0; j < static_cast<int>(pr.names.size()); ++j) {
    FitParameter fp;
    fp.name = pr.names[j];
    fp.value = lm.p[j];
    fp.fitted = pr.free[j];
    if (fp.fitted) {
      fp.se = std::sqrt(cov(k, k));
      if (res.weighted) fp.se_absolute = std::sqrt(cov_abs(k, k));
      ++k;
    } else {
      fp.se = 0.0;
      fp.se_absolute = 0.0;
    }
    res.params.push_back(fp);
  }
  if (res.dof == 0)
    res.warnings.push_back(pr.function + " fit: as many points as free parameters, so the fit is exact and " +
                           (res.se_scaled ? "no standard error can be estimated" : "chi2 says nothing"));
  else if (res.weighted && res.dof >= 3 && res.reduced_chi2 > 4.0)
    res.warnings.push_back(pr.function + " fit: reduced chi2 = " + num(res.reduced_chi2) +
                           ": the scatter exceeds the stated errors (errors too small, or the law does not fit)");
  const Eigen::VectorXd p = lm.p;
  const Model model = pr.model;
  res.curve = [p, model](double I) {
    Eigen::VectorXd g(p.size());
    return model(I, p, g);
  };
  for (double x : pr.x) res.fitted.push_back(res.curve(x));
  return res;
}

}  // namespace segflow::rheology_fit_detail
