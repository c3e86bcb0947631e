// The fits of the segregation terms to intruder velocities: the rheology-density prefactor k
// (Eq. 4-9) and the rheology-size constants A, C (rheology_fit.hpp).
#include <cmath>

#include "core/error.hpp"
#include "models/rheology_fit_internal.hpp"
#include "models/rheology_functions.hpp"
#include "models/rheology_terms.hpp"

namespace segflow {

using namespace rheology_fit_detail;

namespace {

// Adds the z fit's covariance to the SE of k, by central differences of the closed-form k (the
// model is linear in 1/k) in the fitted z parameters.
void add_z_uncertainty(FitResult& res, const Column& c, const ParamValues& rheology, double beta,
                       const FitResult& z_fit) {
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
  for (const auto& q : z_fit.params)
    if (q.fitted) zp.push_back(&q);
  Eigen::VectorXd grad(zp.size());
  for (std::size_t j = 0; j < zp.size(); ++j) {
    const double h = std::isfinite(zp[j]->se) && zp[j]->se > 0 ? 1e-3 * zp[j]->se : 1e-6 * std::abs(zp[j]->value);
    ParamValues up = rheology, dn = rheology;
    up.set(zp[j]->name, zp[j]->value + h);
    dn.set(zp[j]->name, zp[j]->value - h);
    grad[j] = (k_for(up) - k_for(dn)) / (2 * h);
  }
  const double var_z = grad.dot(z_fit.covariance * grad);
  FitParameter& k = res.params[0];
  k.se = std::sqrt(k.se * k.se + var_z);
  if (std::isfinite(k.se_absolute)) k.se_absolute = std::sqrt(k.se_absolute * k.se_absolute + var_z);
  res.covariance(0, 0) = k.se * k.se;
  res.equation += "; SE includes the z fit's uncertainty";
}

}  // namespace

FitResult fit_density_prefactor(const RheologyData& data, const ParamValues& rheology, const FitOptions& opt,
                                const FitResult* z_fit) {
  const RheologyFunctions rf(rheology);
  double beta = 1.0;
  if (opt.fixed.has("beta")) beta = opt.fixed["beta"];
  if (!(beta > 0)) throw InputError("k fit: beta must be > 0 (got " + num(beta) + ")");
  if (opt.fixed.has("k")) throw InputError("k fit: k is fixed (--set k); nothing to fit");
  // The density ratio's exponent q (closure.rho_power, Eq. 4-9: 1/2) is held: runs at one ratio
  // cannot determine it (validation/fit/density_ratio.py measures it from runs at several).
  const double q = opt.fixed.has("rho_power") ? opt.fixed["rho_power"] : 0.5;
  if (!(q >= 0.0 && q <= 2.0)) throw InputError("k fit: rho_power must be in [0, 2] (got " + num(q) + ")");
  // Fit in the rescaled velocity of Fig. 4.5(b), V = |w_s| beta rho^q / (sqrt(g_n d) (rho - 1)),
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
    const double s = beta * (q == 0.5 ? std::sqrt(rho) : std::pow(rho, q)) / (std::sqrt(g * p.d) * (rho - 1.0));
    RheologyPoint q = p;
    q.w_s = std::abs(p.w_s) * s;
    q.w_s_err = p.w_s_err * s;
    scaled.points.push_back(q);
  }
  const Column c = select(scaled, "k", "w_s", &RheologyPoint::w_s, &RheologyPoint::w_s_err, true);
  Problem pr;
  pr.function = "k";
  pr.equation = q == 0.5 ? "|w_s| = sqrt(g_n d) z(I) I (rho - 1) / (k beta sqrt(rho)), z(I) fixed"
                         : "|w_s| = sqrt(g_n d) z(I) I (rho - 1) / (k beta rho^" + num(q) + "), z(I) fixed";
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
  if (z_fit) add_z_uncertainty(res, c, rheology, beta, *z_fit);
  res.equation += " (z_c = " + num(rf.z_c()) + ", a_low = " + num(rf.a_low()) + ", a_high = " + num(rf.a_high()) +
                  ", I_c = " + num(rf.I_c()) + "; y is the rescaled velocity |w_s| beta sqrt(rho)/(sqrt(g_n d)(rho-1)))";
  return res;
}

namespace {

struct SizePoint {
  double I, r, s;  // s = sqrt(g d)
};

// The size-intruder points of `data`, checked, into the problem's data (x is the point's index).
std::vector<SizePoint> size_points(const RheologyData& data, Problem& pr) {
  std::vector<SizePoint> pts;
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
  return pts;
}

// The points' I and r, and the fitted curve w_size(r) at their mean I, for the plot.
void add_size_curve(FitResult& res, const std::vector<SizePoint>& pts, const RheologyFunctions& rf, double phi0,
                    double m) {
  res.I.clear();
  double I_mean = 0;
  for (const auto& q : pts) {
    res.I.push_back(q.I);
    res.r.push_back(q.r);
    I_mean += q.I / pts.size();
  }
  res.I_err.assign(pts.size(), kNaN);
  res.plot_I = I_mean;
  const RheologySizeTerm::Constants k{res.value("A"), res.value("C"), phi0, m, res.value("A_I")};
  const double s_mean = pts.front().s;
  res.curve = [rf, k, I_mean, s_mean](double r) {
    return s_mean * k.A * RheologySizeTerm::saturation(I_mean, k) * r * r * rf.z_times_I(I_mean) *
           std::sqrt(rf.T_bar(I_mean)) * RheologySizeTerm::passage_factor(r, rf.phi(I_mean), k);
  };
}

}  // namespace

FitResult fit_size_term(const RheologyData& data, const ParamValues& rheology, const FitOptions& opt,
                        const ParamValues& size_fixed) {
  const RheologyFunctions rf(rheology);
  auto fixed_or = [&](const char* n, double dflt) {
    return opt.fixed.has(n) ? opt.fixed[n] : size_fixed.has(n) ? size_fixed[n] : dflt;
  };
  const double phi0 = fixed_or("phi0", 0.74), m = fixed_or("lambda_power", 0.0), A_I = fixed_or("A_I", 0.0);
  Problem pr;
  const std::vector<SizePoint> pts = size_points(data, pr);
  pr.function = "size";
  pr.equation = "w_size = sqrt(g_n d) A/(1 + A_I I) lambda^-m r^2 z(I) I sqrt(T_bar(I)) [exp(-(r/L)^2) - exp(-(1/L)^2)], "
                "L = (C phi0/phi(I))^(1/3) - 1, lambda = (phi0/phi(I))^(1/3) - 1";
  pr.names = {"A", "C", "phi0", "lambda_power", "A_I"};
  pr.p0.resize(5);
  pr.p0 << 1.0, fixed_or("C", 2.7), phi0, m, A_I;
  pr.free = {!opt.fixed.has("A"), !opt.fixed.has("C"), false, false, false};
  if (opt.fixed.has("A")) pr.p0[0] = opt.fixed["A"];
  auto shape = [rf, pts](int i, const Eigen::VectorXd& p) {  // w_size / A
    const SizePoint& q = pts[i];
    const RheologySizeTerm::Constants k{1.0, p[1], p[2], p[3], p[4]};
    return q.s * RheologySizeTerm::saturation(q.I, k) * q.r * q.r * rf.z_times_I(q.I) * std::sqrt(rf.T_bar(q.I)) *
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
  add_size_curve(res, pts, rf, phi0, m);
  res.equation += " (z, phi, T_bar from [rheology]: z_c = " + num(rf.z_c()) + ", phi_max = " + num(rf.phi_max()) +
                  "; SEs exclude their uncertainty)";
  return res;
}

}  // namespace segflow
