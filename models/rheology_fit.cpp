#include "models/rheology_fit.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/case.hpp"
#include "models/closure.hpp"
#include "models/rheology_functions.hpp"
#include "models/rheology_terms.hpp"

namespace segflow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDefaultG = 9.81;  // m/s^2, when a CSV gives no g_n

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Weighted nonlinear least squares.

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

struct LmResult {
  Eigen::VectorXd p;
  double chi2 = 0.0;
  int iterations = 0;
  Eigen::MatrixXd J;  // weighted Jacobian at p
};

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

// Runs the fit and fills the result: covariance (J^T W J)^-1, scaled by reduced chi2 unless the
// caller asked for the given errors as absolute.
FitResult solve(const Problem& given, const FitOptions& opt) {
  Problem pr = given;
  bool any_x_err = false;
  for (double e : pr.x_sigma) any_x_err = any_x_err || std::isfinite(e);
  if (opt.use_I_errors && any_x_err) {
    if (pr.sigma.empty())
      throw InputError(pr.function + " fit: errors on I need errors on the fitted quantity too (effective variance)");
    // Fixed point: sigma_eff from the slope at the current estimate, refit, until p settles.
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

// ---------------------------------------------------------------------------------------------
// Data selection.

ParamValues rheology_values(const ParamValues& fixed) {
  ParamValues given;
  for (const auto& [name, v] : fixed.all())
    for (const auto& s : rheology_param_specs())
      if (s.name == name) given.set(name, v.value, v.where);
  return resolve_params(rheology_param_specs(), given, "rheology");
}

struct Column {
  std::vector<double> I, y, sigma, I_err;
  std::vector<const RheologyPoint*> from;
};

// The points that measured `y` (and I), with their errors: all or none must carry one.
Column select(const RheologyData& data, const char* fn, const char* yname, double RheologyPoint::*y,
              double RheologyPoint::*err, bool positive) {
  Column c;
  const RheologyPoint* with_err = nullptr;
  const RheologyPoint* without_err = nullptr;
  for (const auto& p : data.points) {
    if (!std::isfinite(p.*y) || !std::isfinite(p.I)) continue;
    if (!(p.I > 0)) throw InputError(p.source + ": I = " + num(p.I) + ": the inertia number must be > 0");
    if (positive && !(p.*y > 0))
      throw InputError(p.source + ": " + yname + " = " + num(p.*y) + ": the " + fn + " fit needs " + yname + " > 0");
    const double e = p.*err;
    if (std::isfinite(e)) {
      if (!(e > 0)) throw InputError(p.source + ": " + yname + "_err = " + num(e) + ": an error must be > 0");
      with_err = &p;
    } else {
      without_err = &p;
    }
    c.I.push_back(p.I);
    c.y.push_back(p.*y);
    c.sigma.push_back(e);
    c.I_err.push_back(p.I_err);
    c.from.push_back(&p);
  }
  if (with_err && without_err)
    throw InputError(without_err->source + ": " + yname + "_err is missing, but other points of the " + fn +
                     " fit (e.g. " + with_err->source + ") carry one: give all or none");
  if (!with_err) c.sigma.clear();
  return c;
}

void require_points(const Column& c, const Problem& pr) {
  std::string names;
  int m = 0;
  for (std::size_t j = 0; j < pr.names.size(); ++j)
    if (pr.free[j]) {
      names += (m++ ? ", " : "") + pr.names[j];
    }
  if (m == 0) throw InputError(pr.function + " fit: every parameter is fixed (--set); nothing to fit");
  if (static_cast<int>(c.I.size()) < m)
    throw InputError(pr.function + " fit: " + std::to_string(c.I.size()) + " point(s) for " + std::to_string(m) +
                     " free parameters (" + names + "); need at least " + std::to_string(m));
}

bool is_fixed(const FitOptions& opt, const char* name) { return opt.fixed.has(name); }

// ---------------------------------------------------------------------------------------------
// z(I): parameters (I_c, z_c, a_low, a_high).

double z_model(double x, const Eigen::VectorXd& p, Eigen::VectorXd& g) {
  const double Ic = p[0], zc = p[1];
  const bool low = x <= Ic;
  const double a = low ? p[2] : p[3];
  const double L = std::log(x / Ic);
  const double f = zc * std::exp(-a * L);
  g[0] = f * a / Ic;
  g[1] = f / zc;
  g[2] = low ? -L * f : 0.0;
  g[3] = low ? 0.0 : -L * f;
  return f;
}

// Log-space start at a fixed I_c: ln z = ln z_c - a L, linear in (ln z_c, a_low, a_high).
Eigen::VectorXd z_start(const Problem& pr) {
  const int n = static_cast<int>(pr.x.size());
  const double Ic = pr.p0[0];
  Eigen::VectorXd theta(3);
  theta << std::log(pr.p0[1]), pr.p0[2], pr.p0[3];
  const bool fr[3] = {pr.free[1], pr.free[2], pr.free[3]};
  std::vector<int> cols;
  for (int j = 0; j < 3; ++j)
    if (fr[j]) cols.push_back(j);
  Eigen::MatrixXd C(n, cols.size());
  Eigen::VectorXd b(n), w(n);
  for (int i = 0; i < n; ++i) {
    const double L = std::log(pr.x[i] / Ic);
    const bool low = pr.x[i] <= Ic;
    const double row[3] = {1.0, low ? -L : 0.0, low ? 0.0 : -L};
    b[i] = std::log(pr.y[i]);
    for (int j = 0; j < 3; ++j)
      if (!fr[j]) b[i] -= row[j] * theta[j];
    for (std::size_t k = 0; k < cols.size(); ++k) C(i, k) = row[cols[k]];
    w[i] = pr.sigma.empty() ? 1.0 : std::pow(pr.y[i] / pr.sigma[i], 2);  // sigma_lnz = sigma_z / z
  }
  const Eigen::VectorXd t = weighted_linear(C, b, w);
  for (std::size_t k = 0; k < cols.size(); ++k) theta[cols[k]] = t[k];
  Eigen::VectorXd p = pr.p0;
  p[1] = std::exp(theta[0]);
  p[2] = theta[1];
  p[3] = theta[2];
  return p;
}

void check_z_branches(const Problem& pr, double Ic) {
  int below = 0, above = 0;  // a point at I_c itself says nothing about either exponent
  for (double x : pr.x) {
    if (x < Ic) ++below;
    if (x > Ic) ++above;
  }
  if (pr.free[2] && below == 0)
    throw InputError("z fit: no point below I_c = " + num(Ic) +
                     ", so a_low is not determined; add points or fix it (--set a_low=VALUE)");
  if (pr.free[3] && above == 0)
    throw InputError("z fit: no point above I_c = " + num(Ic) +
                     ", so a_high is not determined; add points or fix it (--set a_high=VALUE)");
}

}  // namespace

const FitParameter& FitResult::param(const std::string& name) const {
  for (const auto& p : params)
    if (p.name == name) return p;
  throw std::logic_error("fit " + function + " has no parameter " + name);
}

FitResult fit_coordination(const RheologyData& data, const FitOptions& opt) {
  const ParamValues rh = rheology_values(opt.fixed);
  if (opt.fit_I_c && is_fixed(opt, "I_c")) throw InputError("z fit: I_c is both fixed (--set I_c) and fitted");
  const Column c = select(data, "z", "z", &RheologyPoint::z, &RheologyPoint::z_err, true);
  Problem pr;
  pr.function = "z";
  pr.equation = "z = z_c (I/I_c)^-a, a = a_low for I <= I_c, a_high above";
  pr.names = {"I_c", "z_c", "a_low", "a_high"};
  pr.p0.resize(4);
  pr.p0 << rh["I_c"], rh["z_c"], rh["a_low"], rh["a_high"];
  pr.free = {opt.fit_I_c, !is_fixed(opt, "z_c"), !is_fixed(opt, "a_low"), !is_fixed(opt, "a_high")};
  pr.x = c.I;
  pr.y = c.y;
  pr.sigma = c.sigma;
  pr.x_sigma = c.I_err;
  pr.model = z_model;
  require_points(c, pr);
  if (!opt.fit_I_c) {
    check_z_branches(pr, pr.p0[0]);
    pr.p0 = z_start(pr);
    return solve(pr, opt);
  }
  // Free break: chi2 is smooth in I_c only between neighbouring data I (the points' branches
  // change when I_c crosses one). Minimise the profile chi2 (the other parameters refitted at
  // fixed I_c) by golden section inside every gap that leaves >= 2 points on each side, then
  // refine all four together from the best.
  std::vector<double> xs = c.I;
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  const int nu = static_cast<int>(xs.size());
  if (nu < 4)
    throw InputError("z fit with a free I_c needs at least 2 distinct I on each side of the break (4 in all); have " +
                     std::to_string(nu));
  Problem inner = pr;
  inner.free[0] = false;
  auto profile = [&](double lnIc) {
    inner.p0[0] = std::exp(lnIc);
    inner.p0 = z_start(inner);
    return levenberg_marquardt(inner, inner.p0).chi2;
  };
  double best = INFINITY, best_ln = 0.0;
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 1; k <= nu - 3; ++k) {
    double a = std::log(xs[k]), b = std::log(xs[k + 1]);
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    double f1 = profile(x1), f2 = profile(x2);
    for (int it = 0; it < 60 && b - a > 1e-12; ++it) {
      if (f1 <= f2) {
        b = x2, x2 = x1, f2 = f1, x1 = b - gr * (b - a), f1 = profile(x1);
      } else {
        a = x1, x1 = x2, f1 = f2, x2 = a + gr * (b - a), f2 = profile(x2);
      }
    }
    const double xm = f1 <= f2 ? x1 : x2, fm = std::min(f1, f2);
    if (fm < best) best = fm, best_ln = xm;
  }
  inner.p0[0] = std::exp(best_ln);
  pr.p0 = z_start(inner);
  return solve(pr, opt);
}

FitResult fit_packing(const RheologyData& data, const FitOptions& opt) {
  const ParamValues rh = rheology_values(opt.fixed);
  const Column c = select(data, "phi", "phi", &RheologyPoint::phi, &RheologyPoint::phi_err, false);
  Problem pr;
  pr.function = "phi";
  pr.equation = "phi = phi_max - b I";
  pr.names = {"phi_max", "b"};
  pr.p0.resize(2);
  pr.p0 << rh["phi_max"], rh["b"];
  pr.free = {!is_fixed(opt, "phi_max"), !is_fixed(opt, "b")};
  pr.x = c.I;
  pr.y = c.y;
  pr.sigma = c.sigma;
  pr.x_sigma = c.I_err;
  pr.model = [](double x, const Eigen::VectorXd& p, Eigen::VectorXd& g) {
    g[0] = 1.0;
    g[1] = -x;
    return p[0] - p[1] * x;
  };
  require_points(c, pr);
  // Linear in (phi_max, b): one Gauss-Newton step from anywhere is exact; LM takes it.
  return solve(pr, opt);
}

FitResult fit_temperature(const RheologyData& data, const FitOptions& opt) {
  const ParamValues rh = rheology_values(opt.fixed);
  const Column c = select(data, "T", "T_bar", &RheologyPoint::T_bar, &RheologyPoint::T_bar_err, true);
  Problem pr;
  pr.function = "T";
  pr.equation = "T_bar = T0 I^-n_T";
  pr.names = {"T0", "n_T"};
  pr.p0.resize(2);
  pr.p0 << rh["T0"], rh["n_T"];
  pr.free = {!is_fixed(opt, "T0"), !is_fixed(opt, "n_T")};
  pr.x = c.I;
  pr.y = c.y;
  pr.sigma = c.sigma;
  pr.x_sigma = c.I_err;
  pr.model = [](double x, const Eigen::VectorXd& p, Eigen::VectorXd& g) {
    const double f = p[0] * std::pow(x, -p[1]);
    g[0] = f / p[0];
    g[1] = -std::log(x) * f;
    return f;
  };
  require_points(c, pr);
  // Log-space start: ln T_bar = ln T0 - n_T ln I.
  const int n = static_cast<int>(c.I.size());
  std::vector<int> cols;
  for (int j = 0; j < 2; ++j)
    if (pr.free[j]) cols.push_back(j);
  Eigen::MatrixXd C(n, cols.size());
  Eigen::VectorXd b(n), w(n);
  for (int i = 0; i < n; ++i) {
    const double row[2] = {1.0, -std::log(c.I[i])};
    const double theta_fixed[2] = {std::log(pr.p0[0]), pr.p0[1]};
    b[i] = std::log(c.y[i]);
    for (int j = 0; j < 2; ++j)
      if (!pr.free[j]) b[i] -= row[j] * theta_fixed[j];
    for (std::size_t k = 0; k < cols.size(); ++k) C(i, k) = row[cols[k]];
    w[i] = c.sigma.empty() ? 1.0 : std::pow(c.y[i] / c.sigma[i], 2);
  }
  const Eigen::VectorXd t = weighted_linear(C, b, w);
  for (std::size_t k = 0; k < cols.size(); ++k) pr.p0[cols[k]] = cols[k] == 0 ? std::exp(t[k]) : t[k];
  return solve(pr, opt);
}

FitResult fit_density_prefactor(const RheologyData& data, const ParamValues& rheology, const FitOptions& opt,
                                const FitResult* z_fit) {
  const RheologyFunctions rf(rheology);
  double beta = 1.0;
  if (opt.fixed.has("beta")) beta = opt.fixed["beta"];
  if (!(beta > 0)) throw InputError("k fit: beta must be > 0 (got " + num(beta) + ")");
  if (opt.fixed.has("k")) throw InputError("k fit: k is fixed (--set k); nothing to fit");
  // Fit in the rescaled velocity of Fig. 4.5(b), V = |w_s| beta sqrt(rho) / (sqrt(g_n d) (rho - 1)),
  // whose model z(I) I / k is a function of I alone; errors are rescaled with the values.
  RheologyData scaled;
  for (const auto& p : data.points) {
    if (!std::isfinite(p.w_s) || !std::isfinite(p.I)) continue;
    if (!std::isfinite(p.d) || !(p.d > 0))
      throw InputError(p.source + ": w_s is given but the bulk diameter d (m) is missing or not > 0");
    if (!std::isfinite(p.rho_ratio) || !(p.rho_ratio > 0))
      throw InputError(p.source + ": w_s is given but rho_ratio (rho_heavy/rho_light) is missing or not > 0");
    const double rho = std::max(p.rho_ratio, 1.0 / p.rho_ratio);
    if (rho == 1.0) throw InputError(p.source + ": rho_ratio = 1: no density contrast, so w_s says nothing about k");
    const double g = std::isfinite(p.g_n) ? p.g_n : kDefaultG;
    if (!(g > 0)) throw InputError(p.source + ": g_n = " + num(g) + " must be > 0");
    const double s = beta * std::sqrt(rho) / (std::sqrt(g * p.d) * (rho - 1.0));
    RheologyPoint q = p;
    q.w_s = std::abs(p.w_s) * s;
    q.w_s_err = p.w_s_err * s;
    scaled.points.push_back(q);
  }
  const Column c = select(scaled, "k", "w_s", &RheologyPoint::w_s, &RheologyPoint::w_s_err, true);
  Problem pr;
  pr.function = "k";
  pr.equation = "|w_s| = sqrt(g_n d) z(I) I (rho - 1) / (k beta sqrt(rho)), z(I) fixed";
  pr.names = {"k", "beta"};
  pr.p0.resize(2);
  pr.p0 << 6.0, beta;
  pr.free = {true, false};
  pr.x = c.I;
  pr.y = c.y;
  pr.sigma = c.sigma;
  pr.x_sigma = c.I_err;
  pr.model = [rf](double x, const Eigen::VectorXd& p, Eigen::VectorXd& g) {
    const double f = rf.z_times_I(x) / (p[0] * p[1]);
    g[0] = -f / p[0];
    g[1] = -f / p[1];
    return f;
  };
  require_points(c, pr);
  // Linear in 1/k: the weighted least-squares slope through the origin starts LM at the optimum.
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < c.I.size(); ++i) {
    const double X = rf.z_times_I(c.I[i]) / beta;
    const double w = c.sigma.empty() ? 1.0 : 1.0 / (c.sigma[i] * c.sigma[i]);
    sxy += w * X * c.y[i];
    sxx += w * X * X;
  }
  if (!(sxy > 0)) throw InputError("k fit: the segregation velocities do not determine a positive k");
  pr.p0[0] = sxx / sxy;
  FitResult res = solve(pr, opt);
  if (z_fit) {
    // The least-squares k in closed form (the model is linear in 1/k), for perturbed z(I).
    auto k_for = [&](const ParamValues& rh) {
      const RheologyFunctions f(rh);
      double a = 0, b = 0;
      for (std::size_t i = 0; i < c.I.size(); ++i) {
        const double X = f.z_times_I(c.I[i]) / beta;
        const double w = c.sigma.empty() ? 1.0 : 1.0 / (c.sigma[i] * c.sigma[i]);
        a += w * X * c.y[i];
        b += w * X * X;
      }
      return b / a;
    };
    std::vector<const FitParameter*> zp;
    for (const auto& q : z_fit->params)
      if (q.fitted) zp.push_back(&q);
    Eigen::VectorXd grad(zp.size());
    for (std::size_t j = 0; j < zp.size(); ++j) {
      const double h = std::isfinite(zp[j]->se) && zp[j]->se > 0 ? 1e-3 * zp[j]->se : 1e-6 * std::abs(zp[j]->value);
      ParamValues up = rheology, dn = rheology;
      up.set(zp[j]->name, zp[j]->value + h);
      dn.set(zp[j]->name, zp[j]->value - h);
      grad[j] = (k_for(up) - k_for(dn)) / (2 * h);
    }
    const double var_z = grad.dot(z_fit->covariance * grad);
    FitParameter& k = res.params[0];
    k.se = std::sqrt(k.se * k.se + var_z);
    if (std::isfinite(k.se_absolute)) k.se_absolute = std::sqrt(k.se_absolute * k.se_absolute + var_z);
    res.covariance(0, 0) = k.se * k.se;
    res.equation += "; SE includes the z fit's uncertainty";
  }
  res.equation += " (z_c = " + num(rf.z_c()) + ", a_low = " + num(rf.a_low()) + ", a_high = " + num(rf.a_high()) +
                  ", I_c = " + num(rf.I_c()) + "; y is the rescaled velocity |w_s| beta sqrt(rho)/(sqrt(g_n d)(rho-1)))";
  return res;
}

FitResult fit_size_term(const RheologyData& data, const ParamValues& rheology, const FitOptions& opt,
                        const ParamValues& size_fixed) {
  const RheologyFunctions rf(rheology);
  auto fixed_or = [&](const char* n, double dflt) {
    return opt.fixed.has(n) ? opt.fixed[n] : size_fixed.has(n) ? size_fixed[n] : dflt;
  };
  const double phi0 = fixed_or("phi0", 0.74), m = fixed_or("lambda_power", 0.0);
  struct Pt {
    double I, r, s;  // s = sqrt(g d)
  };
  std::vector<Pt> pts;
  Problem pr;
  for (const auto& p : data.points) {
    if (!std::isfinite(p.w_size) || !std::isfinite(p.I)) continue;
    if (!std::isfinite(p.size_ratio) || !(p.size_ratio > 0) || p.size_ratio > 1)
      throw InputError(p.source + ": size intruders need a size ratio d_intruder/d_bulk in (0, 1], got " +
                       num(p.size_ratio));
    if (!std::isfinite(p.d) || !(p.d > 0)) throw InputError(p.source + ": the bulk diameter d (m) is missing");
    if (!std::isfinite(p.w_size_err) || !(p.w_size_err > 0))
      throw InputError(p.source + ": the size-intruder velocity needs a standard error > 0");
    const double g = std::isfinite(p.g_n) ? p.g_n : kDefaultG;
    pts.push_back({p.I, p.size_ratio, std::sqrt(g * p.d)});
    pr.x.push_back(static_cast<double>(pts.size() - 1));  // x is the point's index
    pr.y.push_back(p.w_size);
    pr.sigma.push_back(p.w_size_err);
    pr.x_sigma.push_back(kNaN);
  }
  pr.function = "size";
  pr.equation = "w_size = sqrt(g_n d) A lambda^-m r^2 z(I) I sqrt(T_bar(I)) [exp(-(r/L)^2) - exp(-(1/L)^2)], "
                "L = (C phi0/phi(I))^(1/3) - 1, lambda = (phi0/phi(I))^(1/3) - 1";
  pr.names = {"A", "C", "phi0", "lambda_power"};
  pr.p0.resize(4);
  pr.p0 << 1.0, fixed_or("C", 2.7), phi0, m;
  pr.free = {!opt.fixed.has("A"), !opt.fixed.has("C"), false, false};
  if (opt.fixed.has("A")) pr.p0[0] = opt.fixed["A"];
  auto shape = [rf, pts](int i, const Eigen::VectorXd& p) {  // w_size / A
    const Pt& q = pts[i];
    const RheologySizeTerm::Constants k{1.0, p[1], p[2], p[3]};
    return q.s * q.r * q.r * rf.z_times_I(q.I) * std::sqrt(rf.T_bar(q.I)) *
           RheologySizeTerm::passage_factor(q.r, rf.phi(q.I), k);
  };
  pr.model = [shape](double x, const Eigen::VectorXd& p, Eigen::VectorXd& g) {
    const int i = static_cast<int>(x);
    const double base = shape(i, p);
    g[0] = base;
    Eigen::VectorXd q = p;
    const double h = 1e-6 * std::max(1.0, std::abs(p[1]));
    q[1] = p[1] + h;
    const double up = shape(i, q);
    q[1] = p[1] - h;
    g[1] = p[0] * (up - shape(i, q)) / (2 * h);
    return p[0] * base;
  };
  Column c;
  c.I = pr.x;
  require_points(c, pr);
  // Linear in A: the weighted slope through the origin at the start C starts LM at the optimum.
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double X = shape(static_cast<int>(i), pr.p0), w = 1.0 / (pr.sigma[i] * pr.sigma[i]);
    sxy += w * X * pr.y[i];
    sxx += w * X * X;
  }
  if (pr.free[0]) {
    if (!(sxy > 0)) throw InputError("size fit: the size intruders do not sink on the whole: no positive A");
    pr.p0[0] = sxy / sxx;
  }
  FitResult res = solve(pr, opt);
  res.I.clear();
  double I_mean = 0;
  for (const auto& q : pts) {
    res.I.push_back(q.I);
    res.r.push_back(q.r);
    I_mean += q.I / pts.size();
  }
  res.I_err.assign(pts.size(), kNaN);
  res.plot_I = I_mean;
  const Eigen::VectorXd p = Eigen::Vector4d(res.value("A"), res.value("C"), phi0, m);
  const double s_mean = pts.front().s;
  res.curve = [rf, p, I_mean, s_mean](double r) {
    const RheologySizeTerm::Constants k{p[0], p[1], p[2], p[3]};
    return s_mean * k.A * r * r * rf.z_times_I(I_mean) * std::sqrt(rf.T_bar(I_mean)) *
           RheologySizeTerm::passage_factor(r, rf.phi(I_mean), k);
  };
  res.equation += " (z, phi, T_bar from [rheology]: z_c = " + num(rf.z_c()) + ", phi_max = " + num(rf.phi_max()) +
                  "; SEs exclude their uncertainty)";
  return res;
}

// ---------------------------------------------------------------------------------------------
// CSV input.

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(trim(cur));
  return out;
}

const std::map<std::string, double RheologyPoint::*>& csv_columns() {
  static const std::map<std::string, double RheologyPoint::*> m = {
      {"I", &RheologyPoint::I},          {"I_err", &RheologyPoint::I_err},
      {"phi", &RheologyPoint::phi},      {"phi_err", &RheologyPoint::phi_err},
      {"z", &RheologyPoint::z},          {"z_err", &RheologyPoint::z_err},
      {"T_bar", &RheologyPoint::T_bar},  {"T_bar_err", &RheologyPoint::T_bar_err},
      {"w_s", &RheologyPoint::w_s},      {"w_s_err", &RheologyPoint::w_s_err},
      {"d", &RheologyPoint::d},          {"rho_ratio", &RheologyPoint::rho_ratio},
      {"g_n", &RheologyPoint::g_n},      {"w_size", &RheologyPoint::w_size},
      {"w_size_err", &RheologyPoint::w_size_err}, {"size_ratio", &RheologyPoint::size_ratio}};
  return m;
}

}  // namespace

RheologyData read_rheology_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open the CSV file");
  RheologyData data;
  std::string line;
  int lineno = 0;
  std::vector<double RheologyPoint::*> target;  // per column; nullptr = ignored
  std::vector<std::string> header;
  int source_col = -1;
  bool have_header = false;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> cells = split_csv(t);
    const std::string where = path + ":" + std::to_string(lineno);
    if (!have_header) {
      have_header = true;
      header = cells;
      std::vector<std::string> ignored;
      for (const auto& h : cells) {
        if (h.empty()) throw InputError(where + ": empty column name in the header");
        if (std::count(cells.begin(), cells.end(), h) > 1)
          throw InputError(where + ": column '" + h + "' appears twice in the header");
        auto it = csv_columns().find(h);
        target.push_back(it == csv_columns().end() ? nullptr : it->second);
        if (h == "source") source_col = static_cast<int>(target.size()) - 1;  // text: where the point came from
        else if (it == csv_columns().end()) ignored.push_back(h);
      }
      if (std::find(cells.begin(), cells.end(), "I") == cells.end())
        throw InputError(where + ": the header has no column 'I' (expected a header row naming the columns, e.g. "
                                 "I,phi,phi_err,z,z_err,T_bar,T_bar_err,w_s,w_s_err,d,rho_ratio)");
      for (const auto& h : cells)
        if (h.size() > 4 && h.substr(h.size() - 4) == "_err" && csv_columns().count(h) &&
            std::find(cells.begin(), cells.end(), h.substr(0, h.size() - 4)) == cells.end())
          throw InputError(where + ": column '" + h + "' without its value column '" + h.substr(0, h.size() - 4) + "'");
      if (!ignored.empty()) {
        std::string s;
        for (const auto& h : ignored) s += (s.empty() ? "" : ", ") + h;
        data.warnings.push_back(path + ": ignored columns: " + s);
      }
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " fields, expected " +
                       std::to_string(header.size()) + " (one per header column)");
    RheologyPoint p;
    p.source = where;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (static_cast<int>(k) == source_col) p.source = where + " (" + cells[k] + ")";
      if (!target[k]) continue;
      const std::string& s = cells[k];
      if (s.empty() || s == "nan" || s == "NaN") continue;
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || !std::isfinite(v))
        throw InputError(where + ": column '" + header[k] + "': '" + s + "' is not a finite number");
      p.*target[k] = v;
    }
    if (!std::isfinite(p.I)) throw InputError(where + ": column 'I' is empty: every row needs an inertia number");
    data.points.push_back(p);
  }
  if (!have_header) throw InputError(path + ": empty file (expected a header row naming the columns, then data rows)");
  if (data.points.empty()) throw InputError(path + ": a header but no data rows");
  return data;
}

// ---------------------------------------------------------------------------------------------
// HDF5 input (segflow dem, scene shear_cell).

namespace {

// Silences the HDF5 error stack for the reader's lifetime: every failure becomes an InputError.
struct QuietHdf5 {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

struct Hdf5Reader {
  std::string path;
  hid_t file = -1;
  explicit Hdf5Reader(const std::string& p) : path(p) {
    if (!std::filesystem::exists(p)) throw InputError(p + ": no such file");
    if (H5Fis_hdf5(p.c_str()) <= 0) throw InputError(p + ": not an HDF5 file (expected a `segflow dem` output)");
    file = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) throw InputError(p + ": cannot open the HDF5 file");
  }
  ~Hdf5Reader() {
    if (file >= 0) H5Fclose(file);
  }
  bool exists(const std::string& obj) const {
    // Every level must exist before H5Lexists may be asked about the next.
    std::string cur;
    std::stringstream ss(obj);
    std::string part;
    while (std::getline(ss, part, '/')) {
      if (part.empty()) continue;
      cur += "/" + part;
      if (H5Lexists(file, cur.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
  }
  void require(const std::string& obj, const std::string& what) const {
    if (!exists(obj)) throw InputError(path + ": dataset " + obj + " is missing (expected " + what + ")");
  }
  double attr(const std::string& obj, const std::string& name) const {
    if (H5Aexists_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
      throw InputError(path + ": " + obj + " has no attribute '" + name + "' (expected a number)");
    const hid_t a = H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    double v = kNaN;
    const herr_t e = H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
    if (e < 0) throw InputError(path + ": attribute '" + name + "' of " + obj + " is not a number");
    return v;
  }
  std::string string_attr(const std::string& obj, const std::string& name) const {
    if (H5Aexists_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
      throw InputError(path + ": " + obj + " has no attribute '" + name + "' (expected a string)");
    const hid_t a = H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    const hid_t type = H5Aget_type(a);
    std::string out;
    bool ok = H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type);
    if (ok) {
      out.resize(H5Tget_size(type));
      ok = H5Aread(a, type, out.data()) >= 0;
      out.resize(std::strlen(out.c_str()));
    }
    H5Tclose(type);
    H5Aclose(a);
    if (!ok) throw InputError(path + ": attribute '" + name + "' of " + obj + " is not a fixed-length string");
    return out;
  }
};

double case_real(const RawCase& raw, const std::string& key, const std::string& file, bool required,
                 double fallback = kNaN) {
  auto it = raw.entries().find(key);
  if (it == raw.entries().end()) {
    if (required) throw InputError(file + ": the stored case (attribute 'case' of /) has no key " + key);
    return fallback;
  }
  if (const double* d = std::get_if<double>(&it->second.value)) return *d;
  if (const long* l = std::get_if<long>(&it->second.value)) return static_cast<double>(*l);
  throw InputError(file + ": stored case key " + key + " is not a number");
}

// Size intruders of the bulk's density: the fixed-window slope (unbiased when diffusion dominates;
// validation/fit/size_intruder_check.md §2), else the in-core-track one. Under modified gravity
// they feel their weight, so even r = 1 sinks: such runs measure weight, not size, and stay out.
void read_size_velocity(const Hdf5Reader& h, const RawCase& raw, const std::string& path, double d_ratio,
                        RheologyPoint& p, std::vector<std::string>& warnings) {
  auto g = raw.entries().find("shear.gravity");
  const bool full = g != raw.entries().end() && std::holds_alternative<std::string>(g->second.value) &&
                    std::get<std::string>(g->second.value) == "full";
  if (!full) {
    warnings.push_back(path + ": size intruders under modified gravity feel their weight (r = 1 sinks too): the run "
                              "stays out of the size fit; use shear.gravity = \"full\"");
    return;
  }
  for (const char* obj : {"/shear_cell/intruders/window_slopes", "/shear_cell/intruders/slopes"}) {
    if (!h.exists(obj)) continue;
    const double ws = h.attr(obj, "mean"), se = h.attr(obj, "se");
    if (!std::isfinite(ws) || !std::isfinite(se) || !(se > 0)) continue;
    p.w_size = -ws;  // > 0 when the small ones sink
    p.w_size_err = se;
    p.size_ratio = d_ratio;
    return;
  }
  warnings.push_back(path + ": no size-intruder velocity with an error: the point stays out of the size fit");
}

}  // namespace

RheologyData read_shear_cell_hdf5(const std::vector<std::string>& paths, const DemReadOptions& opt) {
  const QuietHdf5 quiet;
  RheologyData data;
  for (const auto& path : paths) {
    const Hdf5Reader h(path);
    const std::string scene = h.string_attr("/", "scene");
    if (scene != "shear_cell")
      throw InputError(path + ": attribute 'scene' of / is '" + scene + "', expected 'shear_cell' (a `segflow dem` "
                              "shear-cell output)");
    const RawCase raw = RawCase::from_string(h.string_attr("/", "case"), path + " (stored case)");
    const double d = case_real(raw, "particle.d", path, true);
    const double rho_bulk = case_real(raw, "material.rho", path, true);
    const double rho_intr = case_real(raw, "intruder.rho", path, false, rho_bulk);
    const double d_ratio = case_real(raw, "intruder.d_ratio", path, false, 1.0);
    const double g = case_real(raw, "shear.g", path, false, kDefaultG);
    const double n_intr = case_real(raw, "intruder.count", path, false, 0.0);

    struct Stat {
      double mean, se;
    };
    auto steady = [&](const std::string& name) {
      const std::string obj = "/shear_cell/series/" + name;
      h.require(obj, "the time series '" + name + "' of the shear-cell scene");
      Stat s{h.attr(obj, "steady_mean"), h.attr(obj, "steady_se")};
      if (!std::isfinite(s.mean))
        throw InputError(path + ": " + obj + " steady_mean is not finite (no steady window: run longer)");
      if (!std::isfinite(s.se) || !(s.se > 0))
        throw InputError(path + ": " + obj + " steady_se = " + num(s.se) +
                         " (expected > 0; too few samples in the steady window for batch means: run longer)");
      return s;
    };
    const Stat phi = steady("phi"), z = steady(opt.z_series), T = steady("temperature"),
               gd = steady("shear_rate"), P = steady("pressure_core");
    if (!(gd.mean > 0) || !(P.mean > 0))
      throw InputError(path + ": steady shear rate " + num(gd.mean) + " 1/s and core pressure " + num(P.mean) +
                       " Pa must both be > 0 to form I");
    // Constant pressure: a core pressure far from the set one means the lid lost contact (the bed
    // dilated): not the steady confined flow the rheology describes.
    // (Under full gravity the core also carries the bed's weight, so there the check does not apply.)
    auto bc = raw.entries().find("shear.boundary");
    auto gr = raw.entries().find("shear.gravity");
    const bool full_gravity = gr != raw.entries().end() && std::holds_alternative<std::string>(gr->second.value) &&
                              std::get<std::string>(gr->second.value) == "full";
    if (!full_gravity && bc != raw.entries().end() && std::holds_alternative<std::string>(bc->second.value) &&
        std::get<std::string>(bc->second.value) == "pressure") {
      const double P_set = case_real(raw, "shear.pressure", path, false);
      if (std::isfinite(P_set) && std::abs(P.mean - P_set) > 0.1 * P_set)
        data.warnings.push_back(path + ": core pressure " + num(P.mean) + " Pa is more than 10 % from the set " +
                                num(P_set) + " Pa: not a confined steady flow (consider leaving this run out)");
    }
    RheologyPoint p;
    if (!full_gravity && bc != raw.entries().end() && std::holds_alternative<std::string>(bc->second.value) &&
        std::get<std::string>(bc->second.value) == "pressure") {
      const double P_set = case_real(raw, "shear.pressure", path, false);
      p.confined = !(std::isfinite(P_set) && std::abs(P.mean - P_set) > 0.1 * P_set);
    }
    p.source = path;
    // As the scene's JSON: ratios of window means (less biased than means of noisy ratios).
    p.I = gd.mean * d * std::sqrt(rho_bulk / P.mean);
    p.I_err = p.I * std::hypot(gd.se / gd.mean, 0.5 * P.se / P.mean);
    p.phi = phi.mean;
    p.phi_err = phi.se;
    p.z = z.mean;
    p.z_err = z.se;
    const double scale = std::pow(d * gd.mean, 2);
    p.T_bar = T.mean / scale;
    p.T_bar_err = p.T_bar * std::hypot(T.se / T.mean, 2.0 * gd.se / gd.mean);
    p.d = d;
    p.g_n = g;
    p.rho_ratio = rho_intr / rho_bulk;
    const std::string slopes = "/shear_cell/intruders/slopes";
    if (n_intr > 0 && rho_intr != rho_bulk && d_ratio == 1.0 && h.exists(slopes)) {
      const double ws = h.attr(slopes, "mean"), se = h.attr(slopes, "se");
      if (std::isfinite(ws) && std::isfinite(se) && se > 0) {
        p.w_s = std::abs(ws);
        p.w_s_err = se;
        const bool sinks = rho_intr > rho_bulk;
        if ((ws < 0) != sinks)
          data.warnings.push_back(path + ": the intruders " + (ws < 0 ? "sank" : "rose") + " although they are " +
                                  (sinks ? "heavier" : "lighter") + " than the bulk");
      } else {
        data.warnings.push_back(path + ": no intruder velocity with an error (" + slopes +
                                " mean/se not finite): the point stays out of the k fit");
      }
    } else if (n_intr > 0 && rho_intr == rho_bulk && d_ratio <= 1.0) {
      read_size_velocity(h, raw, path, d_ratio, p, data.warnings);
    } else if (n_intr > 0 && d_ratio != 1.0) {
      data.warnings.push_back(path + ": intruders differ in size and density (d_ratio = " + num(d_ratio) +
                              "): their velocity stays out of the k and size fits");
    }
    data.points.push_back(p);
  }
  return data;
}

std::string rheology_csv(const RheologyData& data, const std::vector<std::string>& header) {
  std::vector<std::string> cols;
  for (const auto& [name, member] : csv_columns())
    for (const auto& p : data.points)
      if (std::isfinite(p.*member)) {
        cols.push_back(name);
        break;
      }
  std::string s;
  for (const auto& h : header) s += "# " + h + "\n";
  for (std::size_t k = 0; k < cols.size(); ++k) s += (k ? "," : "") + cols[k];
  s += ",source\n";
  for (const auto& p : data.points) {
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const double v = p.*csv_columns().at(cols[k]);
      char b[40];
      std::snprintf(b, sizeof b, "%.17g", v);
      s += (k ? "," : "") + (std::isfinite(v) ? std::string(b) : std::string("nan"));
    }
    s += "," + p.source + "\n";
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Output.

ParamValues merged_rheology(const std::vector<FitResult>& fits, const ParamValues& fixed) {
  ParamValues given;
  for (const auto& [name, v] : fixed.all())
    for (const auto& s : rheology_param_specs())
      if (s.name == name) given.set(name, v.value, v.where);
  for (const auto& f : fits)
    for (const auto& p : f.params)
      if (p.fitted)
        for (const auto& s : rheology_param_specs())
          if (s.name == p.name) given.set(p.name, p.value);
  // Not resolve_params: a fitted value outside the declared range is reported, not rejected.
  ParamValues out;
  for (const auto& s : rheology_param_specs())
    out.set(s.name, given.has(s.name) ? given[s.name] : s.default_value);
  return out;
}

namespace {
std::string fit_note(const FitResult& f, const FitParameter& p) {
  char b[200];
  std::snprintf(b, sizeof b, "fitted, SE %.3g (%s fit: %d points, %s %.3g)", p.se, f.function.c_str(), f.n_points,
                f.weighted ? "reduced chi2" : "residual variance", f.reduced_chi2);
  return b;
}
std::string line(const std::string& name, double v, const std::string& note) {
  char b[300];
  std::snprintf(b, sizeof b, "%-8s = %-14.8g # %s\n", name.c_str(), v, note.c_str());
  return b;
}
}  // namespace

std::string fit_toml(const std::vector<FitResult>& fits, const ParamValues& fixed, std::vector<std::string>& warnings) {
  const ParamValues all = merged_rheology(fits, fixed);
  std::string s = "[rheology]\n";
  for (const auto& spec : rheology_param_specs()) {
    const double v = all[spec.name];
    std::string note = fixed.has(spec.name) ? "fixed (--set)" : "default, not fitted";
    for (const auto& f : fits)
      for (const auto& p : f.params)
        if (p.name == spec.name && p.fitted) note = fit_note(f, p);
    if (spec.name == "I_c" && !fixed.has("I_c") && note.rfind("fitted", 0) != 0) note = "default, held fixed in the z fit";
    if (!spec.in_range(v)) {
      note += "; OUTSIDE the declared range " + spec.range_str();
      warnings.push_back("[rheology] " + spec.name + " = " + num(v) + " is outside its declared range " +
                         spec.range_str() + ": a case will reject it");
    }
    s += line(spec.name, v, note);
  }
  for (const auto& f : fits) {
    if (f.function != "k") continue;
    const FitParameter& k = f.param("k");
    s += "\n[closure]  # model = \"rheology-density\" (Eq. 4-9); only k*beta is determined, beta held at " +
         num(f.value("beta")) + "\n";
    std::string note = fit_note(f, k);
    if (ClosureRegistry::instance().contains("rheology-density"))
      for (const auto& spec : ClosureRegistry::instance().get("rheology-density").params)
        if (spec.name == "k" && !spec.in_range(k.value)) {
          note += "; OUTSIDE the declared range " + spec.range_str();
          warnings.push_back("[closure] k = " + num(k.value) + " is outside its declared range " + spec.range_str());
        }
    s += line("k", k.value, note);
    s += line("beta", f.value("beta"), "fixed");
  }
  return s;
}

nlohmann::json fit_json(const FitResult& f) {
  auto jnum = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["function"] = f.function;
  j["equation"] = f.equation;
  auto& ps = j["parameters"] = nlohmann::json::array();
  for (const auto& p : f.params)
    ps.push_back({{"name", p.name},
                  {"value", jnum(p.value)},
                  {"se", jnum(p.se)},
                  {"se_from_given_errors", jnum(p.se_absolute)},
                  {"fitted", p.fitted}});
  j["points"] = f.n_points;
  j["dof"] = f.dof;
  j["weighted"] = f.weighted;
  j["errors_on_I_used"] = f.effective_variance;
  j["se_scaled_by_reduced_chi2"] = f.se_scaled;
  j["chi2"] = jnum(f.chi2);
  j["reduced_chi2"] = jnum(f.reduced_chi2);
  j["iterations"] = f.iterations;
  nlohmann::json cov = nlohmann::json::array();
  for (int r = 0; r < f.covariance.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < f.covariance.cols(); ++c) row.push_back(jnum(f.covariance(r, c)));
    cov.push_back(row);
  }
  j["covariance_of_fitted"] = cov;
  auto& data = j["data"] = nlohmann::json::array();
  for (std::size_t i = 0; i < f.I.size(); ++i)
    data.push_back({{"I", f.I[i]},
                    {"I_err", f.I_err.empty() ? nlohmann::json(nullptr) : jnum(f.I_err[i])},
                    {"y", f.y[i]},
                    {"y_err", f.y_err.empty() ? nlohmann::json(nullptr) : jnum(f.y_err[i])},
                    {"fitted", jnum(f.fitted.size() == f.I.size() ? f.fitted[i] : f.curve(f.I[i]))}});
  if (!f.r.empty())
    for (std::size_t i = 0; i < f.r.size(); ++i) data[i]["r"] = f.r[i];
  j["warnings"] = f.warnings;
  return j;
}

}  // namespace segflow
