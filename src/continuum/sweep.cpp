#include "continuum/sweep.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "io/progress.hpp"

namespace segflow {

namespace {
constexpr const char* kTSteadyKey = "numerics.t_steady";
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace

SweepAxis parse_sweep_axis(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--vary expects key=from:to:n[:log] or key=v1,v2,...; got '" + spec + "'");
  SweepAxis a;
  a.key = spec.substr(0, eq);
  const std::string rhs = spec.substr(eq + 1);
  if (rhs.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(rhs);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    const bool geometric = parts.size() == 4 && parts[3] == "log";
    if (parts.size() != 3 && !geometric)
      throw InputError("--vary " + a.key + ": expected from:to:n or from:to:n:log, got '" + rhs + "'");
    double from = 0, to = 0;
    long n = 0;
    try {
      from = std::stod(parts[0]);
      to = std::stod(parts[1]);
      n = std::stol(parts[2]);
    } catch (const std::exception&) {
      throw InputError("--vary " + a.key + ": from, to and n must be numbers, got '" + rhs + "'");
    }
    if (n < 1 || n > 10000) throw InputError("--vary " + a.key + ": n must be in [1, 10000], got " + parts[2]);
    if (geometric && (from <= 0 || to <= 0)) throw InputError("--vary " + a.key + ": a log range needs from, to > 0");
    for (long i = 0; i < n; ++i) {
      const double s = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      a.values.push_back(num(geometric ? from * std::pow(to / from, s) : from + s * (to - from)));
    }
  } else {
    std::stringstream ss(rhs);
    for (std::string p; std::getline(ss, p, ',');)
      if (!p.empty()) a.values.push_back(p);
    if (a.values.empty()) throw InputError("--vary " + a.key + ": no values given");
  }
  return a;
}

double ScaleRule::exponent() const {
  if (name == "froude") return 0.5;
  if (name == "tip-speed") return 1.0;
  if (name == "rpm") return 0.0;
  throw InputError("--scale: unknown rule '" + name + "'; allowed: " + kScaleRules);
}

SweepPlan plan_sweep(const std::string& case_path, const std::vector<Override>& base, const std::vector<SweepAxis>& axes,
                     const ScaleRule& rule) {
  SweepPlan plan{RawCase::from_file(case_path), {}, {}};
  SweepResult& s = plan.result;
  s.axes = axes;
  s.rule = rule;
  std::size_t total = 1;
  for (const auto& a : axes) total *= a.values.size();
  const RawCase& raw = plan.raw;
  // Scale rule: the reference drum is the base case itself.
  std::size_t diameter_axis = axes.size();
  double k_rule = 0.0, D_ref = 0.0, N_ref = 0.0, box_ref = 0.0;
  if (!rule.name.empty()) {
    k_rule = rule.exponent();
    for (std::size_t ax = 0; ax < axes.size(); ++ax) {
      if (axes[ax].key == "geometry.diameter") diameter_axis = ax;
      if (axes[ax].key == "flow.rpm")
        throw InputError("--scale " + rule.name + " sets flow.rpm from geometry.diameter; do not also --vary flow.rpm");
    }
    if (diameter_axis == axes.size())
      throw InputError("--scale " + rule.name + " needs --vary geometry.diameter=... (the rule maps the diameter to flow.rpm)");
    const auto ref = load_continuum_case(raw, base);
    if (ref->geometry != "tumbler") throw InputError("--scale applies to the tumbler, not to '" + ref->geometry + "'");
    D_ref = ref->resolved.real("geometry.diameter");
    N_ref = ref->resolved.real("flow.rpm");
    box_ref = ref->resolved.real("output.box_size");
    for (std::size_t ax = 0; ax < axes.size(); ++ax)
      if (rule.boxes && axes[ax].key == "output.box_size")
        throw InputError("--scale-boxes sets output.box_size from geometry.diameter; do not also --vary it");
  } else if (rule.boxes) {
    throw InputError("--scale-boxes needs a --scale rule");
  }
  plan.overrides.resize(total);
  // A sweep tabulates steady states: no time integration for t_steady unless the case or --set asks.
  std::vector<Override> base_o = base;
  bool t_steady_given = raw.peek_string(kTSteadyKey).has_value();
  for (const auto& b : base) t_steady_given = t_steady_given || b.path == kTSteadyKey;
  for (const auto& a : axes) t_steady_given = t_steady_given || a.key == kTSteadyKey;
  if (!t_steady_given) base_o.push_back({kTSteadyKey, "none"});
  for (std::size_t k = 0; k < total; ++k) {
    SweepPoint p;
    std::size_t rest = k;
    std::vector<Override> o = base_o;
    for (std::size_t ax = axes.size(); ax-- > 0;) {
      const auto& vals = axes[ax].values;
      p.values.insert(p.values.begin(), vals[rest % vals.size()]);
      rest /= vals.size();
    }
    for (std::size_t ax = 0; ax < axes.size(); ++ax) o.push_back({axes[ax].key, p.values[ax]});
    if (diameter_axis < axes.size()) {
      const double D = std::stod(p.values[diameter_axis]);
      p.derived_rpm = num(N_ref * std::pow(D_ref / D, k_rule));
      o.push_back({"flow.rpm", p.derived_rpm});
      if (rule.boxes) {
        p.derived_box = num(box_ref * D / D_ref);
        o.push_back({"output.box_size", p.derived_box});
      }
    }
    // Validation only: any bad point stops the sweep before it runs.
    if (load_continuum_case(raw, o)->problem->period() > 0.0) s.periodic = true;
    plan.overrides[k] = std::move(o);
    s.points.push_back(std::move(p));
  }
  return plan;
}

std::vector<std::vector<std::size_t>> sweep_chains(const SweepPlan& plan) {
  const std::size_t total = plan.result.points.size();
  const std::size_t run = plan.result.axes.empty() ? total : plan.result.axes.back().values.size();
  std::vector<std::vector<std::size_t>> chains;
  for (std::size_t k = 0; k < total; ++k) {
    if (k % run == 0) chains.emplace_back();
    chains.back().push_back(k);
  }
  return chains;
}

void run_sweep_points(SweepPlan& plan, const std::vector<std::size_t>& order, bool continuation, std::vector<double> start) {
  for (std::size_t k : order) {
    SweepPoint& p = plan.result.points.at(k);
    try {
      auto L = load_continuum_case(plan.raw, plan.overrides[k]);
      p.result = run_continuum_case(*L, false, continuation ? start : std::vector<double>{});
      const auto reg = L->problem->regime();
      if (reg.contains("Froude")) p.froude = reg["Froude"].get<double>();
      if (reg.contains("Peclet")) p.peclet = reg["Peclet"].get<double>();
      p.warnings = L->warnings;
      p.warnings.insert(p.warnings.end(), p.result.warnings.begin(), p.result.warnings.end());
      p.ok = true;
      if (p.result.newton.converged) start = p.result.c_final;
    } catch (const NumericalError& e) {
      p.error = e.what();
    }
  }
}

SweepResult run_sweep(const std::string& case_path, const std::vector<Override>& base, const std::vector<SweepAxis>& axes,
                      int jobs, bool progress_bar, const ScaleRule& rule, bool continuation) {
  const auto start = std::chrono::steady_clock::now();
  SweepPlan plan = plan_sweep(case_path, base, axes, rule);
  const auto chains = continuation ? sweep_chains(plan) : [&] {
    std::vector<std::vector<std::size_t>> single;
    for (std::size_t k = 0; k < plan.result.points.size(); ++k) single.push_back({k});
    return single;
  }();
  const std::size_t total = plan.result.points.size();
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex bar_mutex;
  ProgressBar bar("sweep", progress_bar);
  auto worker = [&] {
    for (std::size_t c; (c = next++) < chains.size();) {
      run_sweep_points(plan, chains[c], continuation);
      const std::size_t d = done += chains[c].size();
      std::lock_guard<std::mutex> lock(bar_mutex);
      bar.update(static_cast<double>(d) / static_cast<double>(total), std::to_string(d) + "/" + std::to_string(total) + " runs");
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  bar.finish();
  plan.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return std::move(plan.result);
}

std::string sweep_csv(const SweepResult& s) {
  std::ostringstream os;
  for (const auto& a : s.axes) os << a.key << ",";
  if (!s.rule.name.empty()) os << "flow.rpm (" << s.rule.name << " rule),";
  if (s.rule.boxes) os << "output.box_size (scaled),";
  os << "Froude,Peclet,ok,"
     << (s.periodic ? "IS_period_mean,IS_normalized_period_mean,IS_period_std,t_periodic_s,periodic_reached,"
                    : "IS_steady,IS_steady_normalized,IS_steady_std,t_steady_s,steady_reached,")
     << "mass_error,c_min,c_max,steps,rhs_evals,jac_evals,wall_s,warnings\n";
  for (const auto& p : s.points) {
    for (const auto& v : p.values) os << v << ",";
    if (!s.rule.name.empty()) os << p.derived_rpm << ",";
    if (s.rule.boxes) os << p.derived_box << ",";
    os << (std::isnan(p.froude) ? "" : num(p.froude)) << "," << (std::isnan(p.peclet) ? "" : num(p.peclet)) << ",";
    const auto& r = p.result;
    std::string w = p.ok ? "" : p.error;
    for (const auto& x : p.warnings) w += (w.empty() ? "" : " | ") + x;
    for (auto& ch : w)
      if (ch == '"') ch = '\'';
    if (p.ok)
      os << "1," << num(r.IS_steady) << "," << num(r.IS_steady_normalized) << "," << num(r.plateau.stddev) << ","
         << (std::isfinite(r.t_steady) ? num(r.t_steady) : "") << "," << r.steady_reached << "," << num(r.mass_error) << "," << num(r.c_min) << ","
         << num(r.c_max) << "," << r.stats.steps << "," << r.stats.rhs_evals << "," << r.stats.jac_evals << ","
         << num(r.wall_s) << ",\"" << w << "\"\n";
    else
      os << "0,,,,,,,,,,,,,\"" << w << "\"\n";
  }
  return os.str();
}

}  // namespace segflow
