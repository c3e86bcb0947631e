// The thesis' Ch. 3 method as a tool (issue 13 §3, src/physics.md §4, §8 D3): for measured steady
// IS against drum conditions, each registered closure's f/f_crit per point, and the closures
// ranked by Spearman |r_s| between IS and f/f_crit, with a bootstrap standard error, a
// permutation p-value and how often each closure ranks first under resampling.
#pragma once
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "models/closure.hpp"
#include "models/mixture.hpp"

namespace segflow {

// One measured steady state and the conditions it was measured at. Species 1 and 2 are as the
// source gives them; only |w_s| enters f/f_crit, so which one rises does not matter here.
struct RankPoint {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  std::string label;
  std::string source;                 // where the point came from, for messages ("file:line", "file")
  SourcePos where;                    // file and line when read from a table (else empty)
  std::map<std::string, int> column;  // table column name -> character column, for messages
  double IS = kUnset, IS_se = kUnset;
  double drum_diameter = kUnset;  // m
  double rpm = kUnset, fill = kUnset;
  double rho1 = kUnset, rho2 = kUnset;  // kg/m^3
  double d1 = kUnset, d2 = kUnset;      // m
  double c1 = 0.5;                      // volume fraction of species 1
  double theta_deg = kUnset;            // dynamic angle of repose
  double theta_s_deg = kUnset;          // static angle; needed only when shear_rate is unset (Eq. 3-3)
  double shear_rate = kUnset;           // 1/s; unset: Eq. 3-3 with M = 1.36
  double packing = 0.55;                // solid fraction of the layer (continuum's mid-layer pressure)
  // From a continuum run: its own closure and its reported mid-layer f/f_crit (regime).
  std::string run_closure;
  double run_f_ratio = kUnset;
};

// The flow a point implies: rotation, shear rate (given or Eq. 3-3), layer depth, and the two
// pressures: one grain deep (Eq. 3-11, the f/f_crit framework, D3) and mid-layer lithostatic at
// the drum centre line (what the continuum closures see).
struct RankFlow {
  Mixture mixture;
  double omega = 0.0, shear_rate = 0.0, theta = 0.0, delta0 = 0.0;
  double pressure_grain = 0.0, pressure_mid = 0.0;  // Pa
  FlowState grain, mid;
};
// Throws InputError (naming the point's source) when the conditions are inconsistent.
RankFlow rank_flow(const RankPoint& p);

// Eq. 3-3 (Chou & Lee): gamma_dot = M sqrt(g sin(theta - theta_s) / (d cos theta_s)).
double chou_lee_shear_rate(double M, double g, double d, double theta, double theta_s);

struct SpearmanStats {
  std::size_t n = 0;
  double r_s = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();  // bootstrap standard error of r_s
  std::size_t bootstrap_used = 0;                          // resamples with both series non-constant
  double p_value = std::numeric_limits<double>::quiet_NaN();  // two-sided, H0: no association
  bool p_exact = false;                                    // all n! permutations, else Monte Carlo
};
struct RankOptions {
  std::size_t bootstrap = 2000;
  std::size_t permutations = 20000;  // Monte Carlo permutations when n > exact_permutation_max
  std::size_t exact_permutation_max = 8;
  std::uint64_t seed = 20261216;
  // Closure constants: a built-in set name or a calibrate-written .toml, as closure.parameter_set.
  // The default is the runs' default, so rank's f/f_crit matches the runs it ranks.
  std::string parameter_set = "dem-fit";
};
// Permutation p-value of |r_s|: exact over all n! orderings of y for n <= opt.exact_permutation_max.
double spearman_p_value(const std::vector<double>& x, const std::vector<double>& y, const RankOptions& opt,
                        bool& exact);

struct ClosureRank {
  std::string closure;
  bool ranked = false;   // false: not applicable or f/f_crit constant over the data
  std::string note;      // why not ranked, or the closure's validity warnings
  std::vector<double> general, closed, mid;  // per point; closed empty without a printed form
  SpearmanStats stats;                       // IS against `general` (Eq. 3-4, Eq. 3-11 pressure)
  std::optional<double> r_s_closed, r_s_mid;  // the same with the printed form / mid-layer pressure
  double p_first = 0.0;  // fraction of bootstrap resamples in which this closure has the largest |r_s|
  int rank = 0;          // 1 = best; closures with equal |r_s| (to 1e-12) share a rank
};
struct RankResult {
  std::vector<RankFlow> flows;      // per point
  std::vector<ClosureRank> closures;  // ranked ones first, best first
  std::string parameter_set;          // the set every closure was evaluated with
};
// Every closure in the registry, its constants and [rheology] from opt.parameter_set. Throws InputError
// for fewer than 3 points or a constant IS.
RankResult rank_closures(const std::vector<RankPoint>& points, const RankOptions& opt = {});

}  // namespace segflow
