// The baffled drum's periodic state: see baffle_periodic.hpp.
#include "continuum/baffle_periodic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "continuum/baffled_tumbler.hpp"
#include "continuum/run_record.hpp"
#include "io/hdf5_file.hpp"
#include "io/json_number.hpp"
#include "io/progress.hpp"
#include "time/periodic_solve.hpp"

namespace segflow {
namespace {

constexpr double kSettleFraction = 0.01;  // period-mean IS "reached": within 1 % of the last period's

double frac(double x) { return x - std::floor(x); }

long periods_to_settle(const std::vector<double>& means) {
  if (means.empty()) return 0;
  const double last = means.back(), band = kSettleFraction * std::abs(last);
  long first = static_cast<long>(means.size());
  for (long n = static_cast<long>(means.size()); n >= 1; --n) {
    if (std::abs(means[static_cast<std::size_t>(n - 1)] - last) > band) break;
    first = n;
  }
  return first;
}

// Time average of IS over [t0, t1] from the recorded series (linear between samples).
double window_mean(const std::vector<double>& t, const std::vector<double>& x, double t0, double t1) {
  double sum = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double a = std::max(t0, t[k - 1]), b = std::min(t1, t[k]);
    if (!(b > a)) continue;
    const double dt = t[k] - t[k - 1];
    auto at = [&](double s) { return x[k - 1] + (x[k] - x[k - 1]) * (s - t[k - 1]) / dt; };
    sum += 0.5 * (at(a) + at(b)) * (b - a);
  }
  return sum / (t1 - t0);
}

}  // namespace

void summarise_last_period(const std::vector<double>& t, const std::vector<double>& IS, double period, double phase0,
                           long bins, PeriodicSummary& s) {
  const double t1 = t.back(), t0 = t1 - period;
  s.period = period;
  s.IS_mean = window_mean(t, IS, t0, t1);
  s.IS_min = INFINITY;
  s.IS_max = -INFINITY;
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.0), dur(static_cast<std::size_t>(bins), 0.0);
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double a = std::max(t0, t[k - 1]), b = std::min(t1, t[k]);
    if (!(b > a)) continue;
    const double dt = t[k] - t[k - 1];
    auto at = [&](double u) { return IS[k - 1] + (IS[k] - IS[k - 1]) * (u - t[k - 1]) / dt; };
    s.IS_min = std::min({s.IS_min, at(a), at(b)});
    s.IS_max = std::max({s.IS_max, at(a), at(b)});
    // Split [a, b] at the bin edges of the phase phase0 + u / period.
    for (double u = a; u < b;) {
      const double ph = frac(phase0 + u / period) * static_cast<double>(bins);
      const auto bin = std::min(bins - 1, static_cast<long>(ph));
      double e = u + (static_cast<double>(bin + 1) - ph) / static_cast<double>(bins) * period;
      if (!(e > u)) e = std::nextafter(u, INFINITY);
      e = std::min(e, b);
      sum[static_cast<std::size_t>(bin)] += 0.5 * (at(u) + at(e)) * (e - u);
      dur[static_cast<std::size_t>(bin)] += e - u;
      u = e;
    }
  }
  s.IS_phase.assign(static_cast<std::size_t>(bins), NAN);
  double m = 0.0;
  long used = 0;
  for (std::size_t p = 0; p < sum.size(); ++p)
    if (dur[p] > 0.0) {
      s.IS_phase[p] = sum[p] / dur[p];
      m += s.IS_phase[p];
      ++used;
    }
  s.IS_phase_mean = used > 0 ? m / static_cast<double>(used) : NAN;
}

namespace {

// numerics.* and the baffle's keys as options of the periodic solve; t_end > 0: a plain
// integration over whole revolutions.
PeriodicOptions periodic_options(const BaffledTumblerProblem& bp, const NumericsOptions& opt) {
  PeriodicOptions po;
  po.period = bp.period();
  po.tol = bp.baffle().periodic_tol;
  po.max_periods = bp.baffle().max_periods;
  if (opt.t_end > 0.0) {
    po.max_periods = std::max(1L, static_cast<long>(std::ceil(opt.t_end / po.period - 1e-9)));
    po.tol = 0.0;
  }
  po.io.rtol = opt.rtol;
  po.io.atol = opt.atol;
  po.io.max_steps = opt.max_steps;
  po.io.max_step = bp.max_step();
  return po;
}

// The last revolution's statistics into the result (IS_steady = the period mean).
void adopt_periodic(ContinuumResult& r, const PeriodicStats& st, const PeriodicOptions& po, const BaffledTumblerProblem& bp,
                    const NumericsOptions& opt) {
  const double T = po.period;
  PeriodicSummary& s = r.periodic;
  s.on = true;
  s.converged = st.converged;
  s.tol = po.tol;
  s.periods = st.periods;
  s.change_per_period = st.change;
  s.periods_to_IS = periods_to_settle(s.IS_mean_per_period);
  summarise_last_period(r.t, r.IS, T, bp.baffle().spec.angle0 / (2.0 * M_PI), bp.baffle().phase_bins, s);
  if (bp.baffle().layer_storage) s.layer_storage = bp.layer_storage();
  s.IS_normalized_mean = window_mean(r.t, r.IS_normalized, r.t.back() - T, r.t.back());
  r.steady_reached = st.converged;
  r.t_steady = static_cast<double>(s.periods_to_IS - 1) * T;
  r.t_final = r.t.back();
  r.IS_final = r.IS.back();
  r.IS_steady = s.IS_mean;
  r.IS_steady_normalized = s.IS_normalized_mean;
  std::vector<double> sq(r.IS.size());
  for (std::size_t k = 0; k < sq.size(); ++k) sq[k] = r.IS[k] * r.IS[k];
  const double var = window_mean(r.t, sq, r.t_final - T, r.t_final) - s.IS_mean * s.IS_mean;
  r.plateau = {true, r.t_final - T, r.t_final, s.IS_mean, std::sqrt(std::max(0.0, var)), 0};  // std over the revolution
  r.plateau_normalized = r.plateau;
  r.plateau_normalized.mean = s.IS_normalized_mean;
  r.stats = st.cvode;
  std::ostringstream path;
  path << "CVODE time integration to the periodic state, revolution by revolution: " << st.periods
       << " revolutions, max|c(t + T) - c(t)| = " << st.change.back() << (st.converged ? " < " : " >= ")
       << "numerics.periodic_tol = " << po.tol;
  r.path = path.str();
  if (!st.converged && opt.t_end <= 0.0) {
    std::ostringstream w;
    w << "periodic state not reached in numerics.max_periods = " << po.max_periods << " revolutions (last change "
      << st.change.back() << "); the period IS is that of the last revolution";
    r.warnings.push_back(w.str());
  }
}

}  // namespace

ContinuumResult run_periodic(ContinuumProblem& problem, const NumericsOptions& opt, bool progress_bar) {
  auto* bp = dynamic_cast<BaffledTumblerProblem*>(&problem);
  if (!bp || !(problem.period() > 0.0)) throw std::invalid_argument("run_periodic: not a periodic (baffled) drum");
  const auto start = std::chrono::steady_clock::now();
  ContinuumResult r;
  FvSystem& sys = problem.system();
  std::vector<double> c = problem.initial_state();
  problem.restart(c.data());
  const SparsityPattern stencil = sys.jacobian_pattern();
  PeriodicOptions po = periodic_options(*bp, opt);
  const double T = po.period;
  po.io.projection = bound_projection(sys, stencil, r);  // as the steady runner's
  auto observe = [&](double t, const double* x) { record_sample(r, problem, t, x, NAN); };
  observe(0.0, c.data());
  ProgressBar bar(problem.name(), progress_bar);
  auto period_done = [&](long n, const double*) {
    auto& means = r.periodic.IS_mean_per_period;
    means.push_back(window_mean(r.t, r.IS, static_cast<double>(n - 1) * T, static_cast<double>(n) * T));
    std::ostringstream d;
    d << "revolution " << n << ", IS = " << means.back();
    bar.update(std::min(1.0, static_cast<double>(n) / static_cast<double>(po.max_periods)), d.str());
  };
  const PeriodicStats st = integrate_to_periodic(sys, c, po, observe, period_done);
  bar.finish();
  r.c_final = c;
  adopt_periodic(r, st, po, *bp, opt);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json periodic_json(const PeriodicSummary& s) {
  nlohmann::json phase = nlohmann::json::array();
  for (double v : s.IS_phase) phase.push_back(json_number(v));
  nlohmann::json j = {{"period_s", s.period},
          {"converged", s.converged},
          {"periodic_tol", s.tol},
          {"periods", s.periods},
          {"periods_to_IS_within_1_percent", s.periods_to_IS},
          {"IS_period_mean", s.IS_mean},
          {"IS_period_min", s.IS_min},
          {"IS_period_max", s.IS_max},
          {"IS_normalized_period_mean", s.IS_normalized_mean},
          {"IS_phase_bins_mean", json_number(s.IS_phase_mean)},
          {"IS_phase", phase},
          {"change_per_period", s.change_per_period},
          {"IS_mean_per_period", s.IS_mean_per_period}};
  if (!s.layer_storage.is_null()) j["layer_storage"] = s.layer_storage;
  return j;
}

namespace {

// The storage model's phase-binned profiles (JSON rows, null = NaN) as a bins x cells dataset.
void write_rows(Hdf5File& f, const std::string& path, const nlohmann::json& rows, const std::string& units,
                const std::string& what) {
  std::vector<double> v;
  for (const auto& row : rows)
    for (const auto& x : row) v.push_back(x.is_null() ? NAN : x.get<double>());
  const std::size_t cols = rows.empty() ? 0 : rows[0].size();
  f.write(path, v, rows.size(), cols, units, what);
}

std::vector<double> numbers(const nlohmann::json& a) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(x.is_null() ? NAN : x.get<double>());
  return v;
}

void write_storage_h5(Hdf5File& f, const nlohmann::json& j) {
  const std::string g = "/periodic/layer_storage";
  const auto& p = j.at("phase");
  f.write(g + "/x", numbers(j.at("x_m")), "m", "cell centres along the chord");
  f.write(g + "/steady_depth", numbers(j.at("steady_depth_m")), "m", "steady thin-layer depth");
  write_rows(f, g + "/depth", p.at("depth_m"), "m", "per phase bin: time-mean layer depth (< 0: a hollow below the steady bottom)");
  write_rows(f, g + "/flux", p.at("flux_m2_per_s"), "m^2/s", "per phase bin: time-mean layer flux at the cell centres");
  write_rows(f, g + "/surface_detrended", p.at("surface_detrended_m"), "m", "per phase bin: surface less its least-squares line");
  f.write(g + "/tilt", numbers(p.at("tilt_deg")), "deg", "per phase bin: tilt of the surface's line (+ steeper)");
  f.write(g + "/mid_chord_flux_ratio", numbers(p.at("mid_chord_flux_ratio")), "-", "per phase bin: flux over |x| < L/2 / period mean");
  f.attr(g, "volume_error_max_relative", j.at("volume_error_max_relative").get<double>());
  f.attr(g, "full_cut_fraction_of_period", j.at("full_cut_fraction_of_period").get<double>());
  f.attr(g, "periods", j.at("periods").get<long>());
}

}  // namespace


void write_periodic_h5(Hdf5File& f, const PeriodicSummary& s) {
  const std::string g = "/periodic";
  f.write(g + "/IS_phase", s.IS_phase, "-", "last revolution: time-averaged IS per bin of the baffle angle (bin p: [p, p+1) 360/P deg from the bottom)");
  f.write(g + "/change_per_period", s.change_per_period, "-", "max |c(nT) - c((n-1)T)| over layer cells and bed bands");
  f.write(g + "/IS_mean_per_period", s.IS_mean_per_period, "-", "time-averaged IS of each revolution");
  f.attr(g, "period_s", s.period);
  f.attr(g, "converged", static_cast<long>(s.converged));
  f.attr(g, "periodic_tol", s.tol);
  f.attr(g, "periods", s.periods);
  f.attr(g, "periods_to_IS_within_1_percent", s.periods_to_IS);
  f.attr(g, "IS_period_mean", s.IS_mean);
  f.attr(g, "IS_period_min", s.IS_min);
  f.attr(g, "IS_period_max", s.IS_max);
  f.attr(g, "IS_phase_bins_mean", s.IS_phase_mean);
  if (!s.layer_storage.is_null()) write_storage_h5(f, s.layer_storage);
}

}  // namespace segflow
