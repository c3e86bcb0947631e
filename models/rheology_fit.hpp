// Fits of the shared [rheology] functions (models/rheology_functions.hpp) to measured states,
// typically the steady-window averages of DEM shear-cell runs (src/physics.md §3, §6): the link
// DEM -> closures. Every fit is weighted least squares (Levenberg-Marquardt on the model in its
// own space, started from the log-space linear solution), so Gaussian errors on the measured
// quantity give the maximum-likelihood estimate; log space alone would bias noisy power laws.
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/params.hpp"

namespace segflow {

// One measured state. NaN = not measured (the point then stays out of that fit); an error of
// NaN = not given (that fit is unweighted when no point of it carries an error).
struct RheologyPoint {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double I = kNone, I_err = kNone;
  double phi = kNone, phi_err = kNone;
  double z = kNone, z_err = kNone;
  double T_bar = kNone, T_bar_err = kNone;  // T / (d gamma_dot)^2
  double w_s = kNone, w_s_err = kNone;      // |intruder segregation velocity|, m/s (density intruders)
  // Size intruders of the bulk's density: their sinking velocity (m/s, > 0 when the small ones
  // sink; signed, so an r = 1 control reads about 0) and size ratio d_intruder/d_bulk <= 1.
  double w_size = kNone, w_size_err = kNone;
  double size_ratio = kNone;
  double d = kNone;                         // bulk diameter, m (for w_s)
  double rho_ratio = kNone;                 // rho_heavy / rho_light, intruder vs bulk (> 1)
  double g_n = kNone;                       // m/s^2
  std::string source;                       // "file:line" (CSV) or "file" (HDF5), for messages
  bool confined = true;                     // false: a CP run whose core pressure is > 10 % off the set one
};

struct RheologyData {
  std::vector<RheologyPoint> points;
  std::vector<std::string> warnings;
};

// CSV with a header row naming the columns (I, I_err, phi, phi_err, z, z_err, T_bar, T_bar_err,
// w_s, w_s_err, d, rho_ratio, g_n, w_size, w_size_err, size_ratio, and a text column `source`;
// others are ignored, with a warning). '#' starts a comment
// line; an empty field or "nan" means not measured. InputError names file:line and the column.
RheologyData read_rheology_csv(const std::string& path);

// One `segflow dem` shear-cell output (scene "shear_cell"): the steady-window means and standard
// errors of /shear_cell/series/{phi,z,temperature,shear_rate,pressure_core}, the intruder slopes,
// and d, rho and g from the stored case. I = gamma_dot d sqrt(rho/P_core) and
// T_bar = T/(d gamma_dot)^2 are formed from the window means (as the scene's JSON does), errors
// propagated as uncorrelated. InputError names the file and the dataset or attribute.
struct DemReadOptions {
  std::string z_series = "z";  // or "z_nonrattler"
};
// One point per file; notes (e.g. a run without usable intruder velocity) go to warnings.
RheologyData read_shear_cell_hdf5(const std::vector<std::string>& paths, const DemReadOptions& opt = {});
// The points as a CSV that read_rheology_csv reads back (the measured columns only), with
// `header` lines written as '#' comments (provenance).
std::string rheology_csv(const RheologyData& data, const std::vector<std::string>& header);

struct FitParameter {
  std::string name;
  double value = 0.0;
  double se = std::numeric_limits<double>::quiet_NaN();           // reported standard error
  double se_absolute = std::numeric_limits<double>::quiet_NaN();  // from the given errors alone
  bool fitted = false;  // false: held fixed at `value`
};

struct FitResult {
  std::string function;  // "z", "phi", "T", "k"
  std::string equation;
  std::vector<FitParameter> params;  // all of the function's parameters, fixed ones included
  Eigen::MatrixXd covariance;        // of the fitted parameters, in params order (reported scaling)
  int n_points = 0, dof = 0, iterations = 0;
  bool weighted = false;  // true: the data carried errors
  bool se_scaled = true;  // true: SEs scaled by sqrt(reduced chi2)
  bool effective_variance = false;  // true: errors on I entered the weights
  double chi2 = 0.0;      // sum of weighted squared residuals (unweighted: residual sum of squares)
  double reduced_chi2 = std::numeric_limits<double>::quiet_NaN();  // chi2 / dof
  std::vector<double> I, y, y_err, I_err;  // the data used
  std::function<double(double)> curve;     // the fitted function of I (size fit: of r, at plot_I)
  std::vector<double> r;                   // size fit: the size ratio of each point
  std::vector<double> fitted;              // the model at each point
  double plot_I = std::numeric_limits<double>::quiet_NaN();  // size fit: I of `curve`
  std::vector<std::string> warnings;
  const FitParameter& param(const std::string& name) const;
  double value(const std::string& name) const { return param(name).value; }
  double se(const std::string& name) const { return param(name).se; }
};

struct FitOptions {
  // Values held fixed: any [rheology] name (I_c, z_c, ...) and, for the k fit, beta. A fixed
  // name is left out of the fit it belongs to; names no fit uses still feed the k fit's z(I).
  ParamValues fixed;
  bool fit_I_c = false;         // fit the break of z(I) as well (needs >= 2 points on each side)
  bool absolute_sigma = false;  // report SEs from the given errors, not scaled by reduced chi2
  // Effective variance (Orear 1982): sigma_i^2 = sigma_y^2 + (f'(I_i) sigma_I)^2, iterated with the
  // fit, so that errors on I count too. Needs y errors; a point without I_err counts as exact in I.
  bool use_I_errors = false;
};

// z(I) = z_c (I/I_c)^-a, a = a_low for I <= I_c and a_high above: continuous at I_c by
// construction (one z_c). I_c is fixed (default 0.5, the thesis break) unless fit_I_c.
FitResult fit_coordination(const RheologyData& data, const FitOptions& opt);
// phi(I) = phi_max - b I.
FitResult fit_packing(const RheologyData& data, const FitOptions& opt);
// T_bar(I) = T0 I^-n_T.
FitResult fit_temperature(const RheologyData& data, const FitOptions& opt);
// Intruder velocities against the rheology-density term (Eq. 4-9):
//   |w_s| = sqrt(g_n d) z(I) I (rho - 1) / (k beta sqrt(rho)),
// with z(I) from `rheology` (fitted or fixed) and beta fixed (only k beta is identifiable).
// Given the z fit that produced `rheology`, its covariance is propagated into the SE of k (by
// central differences of the k estimate in the z parameters), so that SE covers both sources.
FitResult fit_density_prefactor(const RheologyData& data, const ParamValues& rheology, const FitOptions& opt,
                                const FitResult* z_fit = nullptr);

// Size intruders against the rheology-size term (src/physics.md §8 D1, models/rheology_terms.hpp):
//   w_size = sqrt(g_n d) A lambda^-m r^2 z(I) I sqrt(T_bar(I)) [P(r) - P(1)],
// with z, phi, T_bar from `rheology`; A and C are fitted (unless fixed: opt.fixed "A", "C"),
// phi0 and m = lambda_power are fixed (opt.fixed or `size_fixed`). r = 1 controls enter with a
// model value of 0, so they test the limit.
FitResult fit_size_term(const RheologyData& data, const ParamValues& rheology, const FitOptions& opt,
                        const ParamValues& size_fixed);

// The fitted values merged over `fixed` and the [rheology] defaults: every [rheology] key.
ParamValues merged_rheology(const std::vector<FitResult>& fits, const ParamValues& fixed);

// A ready-to-paste [rheology] table (all keys; comments say fitted +- SE, fixed, or default) and,
// after a k fit, a [closure] table for rheology-density. Values outside the declared ParamSpec
// ranges are written as fitted and reported in `warnings`.
std::string fit_toml(const std::vector<FitResult>& fits, const ParamValues& fixed, std::vector<std::string>& warnings);
nlohmann::json fit_json(const FitResult& f);

}  // namespace segflow
