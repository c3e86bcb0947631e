// The fits of the shared [rheology] functions: z(I), phi(I), T_bar(I) (rheology_fit.hpp).
#include "models/rheology_fit.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "models/rheology_fit_internal.hpp"

namespace segflow {

using namespace rheology_fit_detail;

namespace {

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

}  // namespace segflow
