// Parameter sweeps for scale-up studies: run one case over a grid of values of one or more keys
// (e.g. flow.rpm x geometry.fill for a drum) and tabulate the steady IS of each run.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"

namespace segflow {

struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  // as given to --set, so the schema validates them
};
// "key=a:b:n" (linear), "key=a:b:n:log" (geometric) or "key=v1,v2,...".
SweepAxis parse_sweep_axis(const std::string& spec);

// Scale-up rule for a drum: when geometry.diameter varies, flow.rpm follows it from the base
// case's (D_ref, N_ref) as N = N_ref (D_ref/D)^k. "froude": k = 1/2 (constant Fr = omega^2 R/g,
// the usual rule for rolling drums); "tip-speed": k = 1 (constant omega R, i.e. wall speed);
// "rpm": k = 0 (the same RPM). Empty: no rule.
// With `boxes`, output.box_size also scales with D (geometrically similar IS boxes, the same box
// count); without, it stays the base case's (a sampler of fixed physical size).
struct ScaleRule {
  std::string name;
  bool boxes = false;
  double exponent() const;  // k; throws InputError for an unknown name
};
inline const char* kScaleRules = "froude, tip-speed, rpm";

struct SweepPoint {
  std::vector<std::string> values;  // one per axis
  std::string derived_rpm, derived_box;  // flow.rpm (and output.box_size) set by the scale rule
  double froude = NAN, peclet = NAN;  // from the problem's regime, where it reports them
  bool ok = false;
  std::string error;  // numerical failure message when !ok
  ContinuumResult result;
  std::vector<std::string> warnings;
};

struct SweepResult {
  std::vector<SweepAxis> axes;
  ScaleRule rule;
  std::vector<SweepPoint> points;  // row-major over the axes
  double wall_s = 0.0;
  bool periodic = false;  // a time-periodic geometry (the baffled drum): IS is the period mean
};
// The IS a sweep tabulates, for plots: "steady IS" or, periodic, "period-mean IS".
inline const char* sweep_is_label(bool periodic) { return periodic ? "period-mean IS" : "steady IS"; }

// A validated sweep, not yet run: the base case, each point's overrides and the empty result.
struct SweepPlan {
  RawCase raw;
  std::vector<std::vector<Override>> overrides;  // per point, row-major over the axes
  SweepResult result;                             // axes, rule and points (values; not run)
};
// Validates every grid point (InputError before any run). Unless the case file, `base` or an axis
// sets numerics.t_steady, every point gets numerics.t_steady = none (steady states only, no time
// integration); --set numerics.t_steady=integrate brings t_steady back.
SweepPlan plan_sweep(const std::string& case_path, const std::vector<Override>& base, const std::vector<SweepAxis>& axes,
                     const ScaleRule& rule = {});
// Neighbours along the last axis, one chain per combination of the other axes: the order in
// which continuation runs the points.
std::vector<std::vector<std::size_t>> sweep_chains(const SweepPlan& plan);
// Runs these points of the plan, in this order, into plan.result.points. With `continuation`,
// each point's Newton starts from the previous point's steady state (the first from `start`,
// when given); otherwise every point starts afresh. A point that fails does not break the chain:
// the next starts from the last success.
void run_sweep_points(SweepPlan& plan, const std::vector<std::size_t>& order, bool continuation,
                      std::vector<double> start = {});
// plan_sweep, then the chains in parallel on `jobs` threads (each chain in order).
SweepResult run_sweep(const std::string& case_path, const std::vector<Override>& base, const std::vector<SweepAxis>& axes,
                      int jobs, bool progress_bar, const ScaleRule& rule = {}, bool continuation = true);

// One row per point. A periodic sweep's IS columns are the last revolution's (IS_period_mean,
// IS_normalized_period_mean, IS_period_std; t_periodic_s, periodic_reached); a steady sweep's
// are IS_steady, IS_steady_normalized, IS_steady_std, t_steady_s, steady_reached.
std::string sweep_csv(const SweepResult& s);

}  // namespace segflow
