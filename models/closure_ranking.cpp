#include "models/closure_ranking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <set>

#include "core/error.hpp"
#include "models/closure_checks.hpp"
#include "models/critical_frequency.hpp"
#include "models/parameter_set.hpp"
#include "models/rheology_functions.hpp"

namespace segflow {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.81;
constexpr double kChouLeeM = 1.36;  // Eq. 3-3, the continuum tumbler's default flow.M

void require(bool ok, const RankPoint& p, const std::string& key, const std::string& allowed, double v) {
  if (ok) return;
  const std::string what = (std::isnan(v) ? std::string("missing") : "value " + format_number(v)) +
                           " is not allowed; expected " + allowed;
  if (p.where.file.empty()) throw InputError(p.source + ": '" + key + "': " + what);
  SourcePos at = p.where;
  const auto it = p.column.find(key);
  at.column = it == p.column.end() ? 1 : it->second;
  throw InputError(at, key, what);
}

void check_point(const RankPoint& p) {
  require(p.IS >= 0.0 && p.IS <= 1.0, p, "IS", "0 <= IS <= 1", p.IS);
  require(p.drum_diameter > 0.0 && p.drum_diameter < 100.0, p, "drum_diameter_m", "0 < D < 100 m", p.drum_diameter);
  require(p.rpm > 0.0 && p.rpm < 1e4, p, "rpm", "0 < rpm < 1e4", p.rpm);
  require(p.fill > 0.0 && p.fill < 1.0, p, "fill", "0 < fill < 1", p.fill);
  require(p.rho1 > 0.0 && p.rho1 < 1e5, p, "rho1_kg_m3", "0 < rho < 1e5 kg/m^3", p.rho1);
  require(p.rho2 > 0.0 && p.rho2 < 1e5, p, "rho2_kg_m3", "0 < rho < 1e5 kg/m^3", p.rho2);
  require(p.d1 > 0.0 && p.d1 < 1.0, p, "d1_m", "0 < d < 1 m", p.d1);
  require(p.d2 > 0.0 && p.d2 < 1.0, p, "d2_m", "0 < d < 1 m", p.d2);
  require(p.c1 > 0.0 && p.c1 < 1.0, p, "c1", "0 < c1 < 1", p.c1);
  require(p.theta_deg > 0.0 && p.theta_deg < 90.0, p, "theta_deg", "0 < theta < 90 deg", p.theta_deg);
  require(std::isnan(p.theta_s_deg) || (p.theta_s_deg >= 0.0 && p.theta_s_deg < 90.0), p, "theta_s_deg",
          "0 <= theta_s < 90 deg", p.theta_s_deg);
  require(std::isnan(p.shear_rate) || (p.shear_rate > 0.0 && p.shear_rate < 1e5), p, "shear_rate_1_s",
          "0 < gamma_dot < 1e5 1/s, or empty for Eq. 3-3", p.shear_rate);
  require(p.packing > 0.3 && p.packing <= 0.74, p, "packing", "0.3 < packing <= 0.74", p.packing);
}

Species sphere(const std::string& name, double d, double rho) {
  Species s;
  s.name = name;
  s.d = s.d_eff = d;
  s.rho = rho;
  s.shape = "sphere";
  return s;
}

FlowState state_at(const RankFlow& f, double pressure) {
  const Mixture& m = f.mixture;
  FlowState s;
  s.c = m.c0;
  s.shear_rate = f.shear_rate;
  s.pressure = pressure;
  s.inertia = f.shear_rate * m.d_mean(m.c0) * std::sqrt(m.rho_mean(m.c0) / pressure);  // Eq. 2-4, bulk d, rho
  s.g_n = m.g * std::cos(f.theta);
  s.tan_theta = std::tan(f.theta);
  return s;
}

// Pearson correlation of two rank vectors; NaN when either is constant.
// Half chord of the free surface, L = R sin(Theta/2) with f = (Theta - sin Theta)/(2 pi) (§2.2);
// bisection, as the continuum's DrumSection (models may not include measure/).
double half_chord(double R, double fill) {
  double lo = 0.0, hi = 2.0 * std::numbers::pi;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    ((mid - std::sin(mid)) / (2.0 * std::numbers::pi) < fill ? lo : hi) = mid;
  }
  return R * std::sin(0.25 * (lo + hi));
}

double rank_pearson(const std::vector<double>& rx, const std::vector<double>& ry) {
  const double n = static_cast<double>(rx.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n, my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx <= 0.0 || syy <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  return sxy / std::sqrt(sxx * syy);
}

double spearman_or_nan(const std::vector<double>& x, const std::vector<double>& y) {
  return rank_pearson(average_ranks(x), average_ranks(y));
}

std::vector<double> pick(const std::vector<double>& v, const std::vector<std::size_t>& idx) {
  std::vector<double> out(idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i) out[i] = v[idx[i]];
  return out;
}
}  // namespace

double chou_lee_shear_rate(double M, double g, double d, double theta, double theta_s) {
  return M * std::sqrt(g * std::sin(theta - theta_s) / (d * std::cos(theta_s)));
}

RankFlow rank_flow(const RankPoint& p) {
  check_point(p);
  RankFlow f;
  f.mixture.s1 = sphere("species 1", p.d1, p.rho1);
  f.mixture.s2 = sphere("species 2", p.d2, p.rho2);
  f.mixture.c0 = p.c1;
  f.mixture.g = kG;
  const Mixture& m = f.mixture;
  f.omega = 2.0 * std::numbers::pi * p.rpm / 60.0;
  f.theta = p.theta_deg * kDeg;
  if (std::isnan(p.shear_rate)) {
    require(!std::isnan(p.theta_s_deg), p, "theta_s_deg", "a static angle when shear_rate_1_s is empty (Eq. 3-3)",
            p.theta_s_deg);
    require(p.theta_deg > p.theta_s_deg, p, "theta_s_deg",
            "theta_s below theta = " + format_number(p.theta_deg) + " deg for Eq. 3-3, or give shear_rate_1_s",
            p.theta_s_deg);
    f.shear_rate = chou_lee_shear_rate(kChouLeeM, m.g, m.d_mean(m.c0), f.theta, p.theta_s_deg * kDeg);
  } else {
    f.shear_rate = p.shear_rate;
  }
  f.delta0 = half_chord(0.5 * p.drum_diameter, p.fill) * std::sqrt(f.omega / f.shear_rate);
  const double rho = m.rho_mean(m.c0), cos_t = std::cos(f.theta);
  f.pressure_grain = rho * m.g * m.d_small() * cos_t;  // Eq. 3-11, d as in Eq. 3-4 (d_small, Eq. 3-15)
  f.pressure_mid = p.packing * rho * m.g * cos_t * std::max(0.5 * f.delta0, 0.5 * m.d_mean(m.c0));  // §2.2, y = -delta0/2
  f.grain = state_at(f, f.pressure_grain);
  f.mid = state_at(f, f.pressure_mid);
  return f;
}

double spearman_p_value(const std::vector<double>& x, const std::vector<double>& y, const RankOptions& opt,
                        bool& exact) {
  const std::vector<double> rx = average_ranks(x);
  std::vector<double> ry = average_ranks(y);
  const double r_obs = std::abs(rank_pearson(rx, ry));
  if (std::isnan(r_obs)) return std::numeric_limits<double>::quiet_NaN();
  const double tol = 1e-12;
  std::size_t hits = 0, total = 0;
  exact = x.size() <= opt.exact_permutation_max;
  if (exact) {
    // Every ordering of y's ranks against x's: the exact null distribution, ties included.
    std::vector<std::size_t> perm(ry.size());
    std::iota(perm.begin(), perm.end(), 0);
    do {
      ++total;
      if (std::abs(rank_pearson(rx, pick(ry, perm))) >= r_obs - tol) ++hits;
    } while (std::next_permutation(perm.begin(), perm.end()));
    return static_cast<double>(hits) / static_cast<double>(total);
  }
  std::mt19937_64 rng(opt.seed ^ 0x9e3779b97f4a7c15ULL);
  for (std::size_t k = 0; k < opt.permutations; ++k) {
    std::shuffle(ry.begin(), ry.end(), rng);
    if (std::abs(rank_pearson(rx, ry)) >= r_obs - tol) ++hits;
  }
  return static_cast<double>(hits + 1) / static_cast<double>(opt.permutations + 1);  // Monte Carlo, never 0
}

namespace {

// One closure's f/f_crit at every point: general Eq. 3-4 (grain and mid-layer pressure), printed form.
ClosureRank closure_ratios(const std::string& name, const RankResult& R, const ParameterSet& set) {
  ClosureRank c;
  c.closure = name;
  const ClosureInputs in = apply_parameter_set(set, ClosureRegistry::instance().get(name).params, {}, {});
  const ParamValues rheology = resolve_params(rheology_param_specs(), in.rheology, "rheology");
  std::set<std::string> warnings;
  bool has_closed = true;
  for (const RankFlow& f : R.flows) {
    ClosureContext ctx;
    ctx.mixture = &f.mixture;
    ctx.rheology = rheology;
    std::unique_ptr<Closure> cl;
    try {
      cl = ClosureRegistry::instance().create(name, in.closure, ctx);
    } catch (const InputError& e) {
      c.note = std::string("not applicable: ") + e.what();
      return c;
    }
    for (const auto& w : cl->validity_warnings(f.grain)) warnings.insert(w);
    c.general.push_back(frequency_ratio(*cl, f.mixture, f.grain, f.omega).ratio);
    c.mid.push_back(frequency_ratio(*cl, f.mixture, f.mid, f.omega).ratio);
    const auto closed = closed_form_frequency_ratio(name, f.mixture, f.grain, f.omega);
    has_closed = has_closed && closed.has_value();
    if (closed) c.closed.push_back(*closed);
  }
  if (!has_closed) c.closed.clear();
  for (const auto& w : warnings) c.note += (c.note.empty() ? "" : " | ") + w;
  return c;
}

// SE of r_s and P(first) from one set of bootstrap resamples shared by all closures.
void bootstrap(std::vector<ClosureRank>& ranked, const std::vector<double>& IS, const RankOptions& opt) {
  const std::size_t n = IS.size();
  std::mt19937_64 rng(opt.seed);
  std::uniform_int_distribution<std::size_t> draw(0, n - 1);
  std::vector<std::vector<double>> samples(ranked.size());
  std::vector<double> first(ranked.size(), 0.0);
  std::size_t valid = 0;
  for (std::size_t b = 0; b < opt.bootstrap; ++b) {
    std::vector<std::size_t> idx(n);
    for (auto& i : idx) i = draw(rng);
    const std::vector<double> y = pick(IS, idx);
    std::vector<double> r(ranked.size(), 0.0);
    bool any = false;
    for (std::size_t k = 0; k < ranked.size(); ++k) {
      const double rk = spearman_or_nan(pick(ranked[k].general, idx), y);
      if (std::isnan(rk)) continue;  // a constant resample carries no ranking information
      samples[k].push_back(rk);
      r[k] = std::abs(rk);
      any = true;
    }
    if (!any) continue;
    ++valid;
    const double best = *std::max_element(r.begin(), r.end());
    const double ties = static_cast<double>(std::count_if(r.begin(), r.end(), [&](double v) { return v >= best - 1e-12; }));
    for (std::size_t k = 0; k < ranked.size(); ++k)
      if (r[k] >= best - 1e-12) first[k] += 1.0 / ties;
  }
  for (std::size_t k = 0; k < ranked.size(); ++k) {
    auto& s = ranked[k].stats;
    s.bootstrap_used = samples[k].size();
    if (samples[k].size() >= 2) {
      const double mean = std::accumulate(samples[k].begin(), samples[k].end(), 0.0) / samples[k].size();
      double ss = 0.0;
      for (double v : samples[k]) ss += (v - mean) * (v - mean);
      s.se = std::sqrt(ss / static_cast<double>(samples[k].size() - 1));
    }
    ranked[k].p_first = valid > 0 ? first[k] / static_cast<double>(valid) : 0.0;
  }
}

bool constant(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); });
}

}  // namespace

RankResult rank_closures(const std::vector<RankPoint>& points, const RankOptions& opt) {
  if (points.size() < 3)
    throw InputError("segflow rank: " + std::to_string(points.size()) +
                     " measured point(s); a Spearman ranking needs at least 3 (more than 8 for p < 0.05 to be reachable "
                     "with ties)");
  RankResult R;
  std::vector<double> IS;
  for (const auto& p : points) {
    R.flows.push_back(rank_flow(p));
    IS.push_back(p.IS);
  }
  if (constant(IS)) throw InputError("segflow rank: IS is " + format_number(IS.front()) + " at every point; nothing to rank");
  const ParameterSet set = load_parameter_set(opt.parameter_set, "", SourcePos{}, "--parameter-set");
  R.parameter_set = opt.parameter_set;
  std::vector<ClosureRank> ranked, unranked;
  for (const auto& name : ClosureRegistry::instance().names()) {
    ClosureRank c = closure_ratios(name, R, set);
    if (c.general.empty()) {
      unranked.push_back(std::move(c));
      continue;
    }
    if (std::all_of(c.general.begin(), c.general.end(), [](double v) { return std::isinf(v); })) {
      c.note = "predicts no segregation for this data (w_s = 0, f/f_crit infinite)" + (c.note.empty() ? "" : " | " + c.note);
      unranked.push_back(std::move(c));
      continue;
    }
    if (constant(c.general)) {
      c.note = "f/f_crit is the same at every point; no ranking" + (c.note.empty() ? "" : " | " + c.note);
      unranked.push_back(std::move(c));
      continue;
    }
    if (name == "constant")  // w_s does not depend on the flow: f/f_crit follows f alone
      c.note = "baseline: constant w_s, so f/f_crit is proportional to f = sqrt(omega gamma_dot)/(2 pi)" +
               (c.note.empty() ? "" : " | " + c.note);
    c.ranked = true;
    c.stats.n = IS.size();
    c.stats.r_s = spearman_or_nan(c.general, IS);
    c.stats.p_value = spearman_p_value(c.general, IS, opt, c.stats.p_exact);
    if (!c.closed.empty() && !constant(c.closed)) c.r_s_closed = spearman_or_nan(c.closed, IS);
    if (!constant(c.mid)) c.r_s_mid = spearman_or_nan(c.mid, IS);
    ranked.push_back(std::move(c));
  }
  bootstrap(ranked, IS, opt);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const ClosureRank& a, const ClosureRank& b) { return std::abs(a.stats.r_s) > std::abs(b.stats.r_s); });
  for (auto& c : ranked)
    c.rank = 1 + static_cast<int>(std::count_if(ranked.begin(), ranked.end(), [&](const ClosureRank& o) {
               return std::abs(o.stats.r_s) > std::abs(c.stats.r_s) + 1e-12;
             }));
  R.closures = std::move(ranked);
  for (auto& c : unranked) R.closures.push_back(std::move(c));
  return R;
}

}  // namespace segflow
