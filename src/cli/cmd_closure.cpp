// `segflow closure MODEL [--case CASE] [--set k=v ...] --I FROM:TO:N [--csv|--json]`: a closure
// evaluated along a sweep of inertia numbers at fixed pressure, the master curve w_s(I).
// Without a case it uses the thesis default mixture (9 mm acetate 1300 / glass 2700 kg/m^3) at
// 78 Pa; --set then reaches [species1], [species2], [mixture], [liquid], [gravity], [closure],
// [rheology] and flow.pressure.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "continuum/continuum_case.hpp"
#include "core/case_paths.hpp"
#include "models/closure_sweep.hpp"
#include "models/parameter_set.hpp"
#include "models/rheology_functions.hpp"

namespace segflow::cli {
namespace {

struct ClosureOptions {
  std::string model, case_name, I_range;
  std::vector<std::string> sets;
  double pressure = 0.0, omega = 0.0;
  bool log_spaced = false, csv = false, json = false;
} opt;

constexpr double kDefaultPressure = 78.0;  // Pa, the thesis' lowest shear-cell wall pressure (Ch. 4)

struct Setup {
  std::unique_ptr<LoadedCase> loaded;  // with --case; owns the mixture its closure points to
  Mixture mixture;                     // without a case
  ClosureContext ctx;
  std::shared_ptr<const Closure> closure;
  double pressure = kDefaultPressure;
  std::string source;
  std::vector<std::string> input_warnings;
  ParameterSetChoice choice;  // closure.parameter_set and what it gave
  const Mixture& mix() const { return loaded ? loaded->mixture : mixture; }
  const ParamValues& rheology() const { return loaded ? loaded->closure_context.rheology : ctx.rheology; }
};

// The case-free schema: the mixture keys default to the thesis mixture (thesis_default_mixture()).
Schema closure_only_schema(const std::string& model) {
  Schema s;
  declare_mixture_keys(s);
  s.add_params("closure", ClosureRegistry::instance().get(model, {}, "MODEL").params);
  s.add_params("rheology", rheology_param_specs());
  declare_parameter_set_key(s);
  s.add_table_doc("flow", "Confining pressure of the sweep.");
  s.add(real_key("flow.pressure", "Pa", kDefaultPressure, 0.0, 1e9, "confining pressure", true));
  return s;
}

// closure.* overrides for MODEL, checked against MODEL's parameters alone.
ParamValues closure_params_from(const std::vector<Override>& sets) {
  Schema s;
  s.add_params("closure", ClosureRegistry::instance().get(opt.model, {}, "MODEL").params);
  RawCase raw = RawCase::from_string("", "<command line>");
  raw.apply(sets);
  return Case::resolve(raw, s).params_under("closure");
}

std::unique_ptr<Setup> make_setup() {
  auto S = std::make_unique<Setup>();
  std::vector<Override> overrides;
  for (const auto& s : opt.sets) overrides.push_back(parse_override(s));
  if (!opt.case_name.empty()) {
    const std::string path = resolve_case_path(opt.case_name);
    RawCase raw = RawCase::from_file(path);
    S->source = path;
    if (raw.peek_string("closure.model") == opt.model) {
      // The case's own closure: its [closure] parameters apply, --set may change them.
      S->loaded = load_continuum_case(raw, overrides);
      S->closure = S->loaded->closure;
    } else {
      // Another closure on the case's mixture and flow: the case's [closure] table belongs to
      // its own model, so MODEL takes its parameters from closure.* overrides only.
      std::vector<Override> case_sets, closure_sets;
      for (auto& o : overrides)
        (o.path.rfind("closure.", 0) == 0 && o.path != kParameterSetKey ? closure_sets : case_sets).push_back(o);
      S->loaded = load_continuum_case(raw, case_sets);
      S->ctx.mixture = &S->loaded->mixture;
      S->ctx.rheology = S->loaded->closure_context.rheology;
      // The case's parameter set gives MODEL's constants too.
      const Case& c = S->loaded->resolved;
      const ParameterSet set = load_parameter_set(c.str(kParameterSetKey), c.file(), c.where(kParameterSetKey), kParameterSetKey);
      const ClosureInputs in = apply_parameter_set(set, ClosureRegistry::instance().get(opt.model).params, {},
                                                   closure_params_from(closure_sets));
      S->choice = in.choice;
      S->closure = ClosureRegistry::instance().create(opt.model, in.closure, S->ctx);
    }
    if (S->choice.name.empty()) S->choice = S->loaded->parameter_set;
    if (S->loaded->resolved.schema().find("flow.pressure")) S->pressure = S->loaded->resolved.real("flow.pressure");
    S->input_warnings = S->loaded->warnings;
    return S;
  }
  RawCase raw = RawCase::from_string("", "<thesis default mixture>");
  raw.apply(overrides);
  const Case c = Case::resolve(raw, closure_only_schema(opt.model));
  S->mixture = mixture_from_case(c, S->input_warnings);
  S->ctx.mixture = &S->mixture;
  const ClosureInputs in = apply_parameter_set(c, ClosureRegistry::instance().get(opt.model).params);
  S->choice = in.choice;
  S->ctx.rheology = resolve_params(rheology_param_specs(), in.rheology, "rheology");
  S->pressure = c.real("flow.pressure");
  S->source = opt.sets.empty() ? "thesis default mixture" : "thesis default mixture with --set overrides";
  S->closure = ClosureRegistry::instance().create(opt.model, in.closure, S->ctx);
  return S;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

constexpr const char* kHeader[] = {"I", "gamma_dot_1/s", "P_Pa", "phi", "z", "T_bar", "w_s_m/s", "w_s/sqrt(g*d)"};

void print_json(const Setup& S, const ClosureSweep& sw, const std::vector<std::string>& warnings) {
  const Mixture& m = S.mix();
  nlohmann::json j;
  j["model"] = opt.model;
  j["source"] = S.source;
  j["terms"] = sw.terms;
  j["parameter_set"] = S.choice.json();
  j["mixture"] = {{"species1", {{"name", m.s1.name}, {"d_eff_m", m.s1.d_eff}, {"rho_kg_per_m3", m.s1.rho}}},
                  {"species2", {{"name", m.s2.name}, {"d_eff_m", m.s2.d_eff}, {"rho_kg_per_m3", m.s2.rho}}},
                  {"c0", m.c0},
                  {"surface_tension_N_per_m", m.surface_tension}};
  j["bulk"] = {{"d_m", sw.d_bulk}, {"rho_kg_per_m3", sw.rho_bulk}, {"g_m_per_s2", sw.g}};
  j["pressure_Pa"] = sw.pressure;
  j["input_warnings"] = S.input_warnings;
  j["warnings"] = warnings;
  auto& pts = j["points"] = nlohmann::json::array();
  for (const auto& p : sw.points)
    pts.push_back({{"I", p.I},
                   {"shear_rate_1_per_s", p.shear_rate},
                   {"pressure_Pa", p.pressure},
                   {"phi", p.phi},
                   {"z", p.z},
                   {"T_bar", p.T_bar},
                   {"w_s_m_per_s", p.w_s},
                   {"w_s_over_sqrt_gd", p.w_s_scaled},
                   {"warnings", p.warnings}});
  if (opt.omega > 0.0) {
    j["omega_rad_per_s"] = opt.omega;
    for (std::size_t i = 0; i < sw.points.size(); ++i) {
      pts[i]["f_Hz"] = sw.points[i].f;
      pts[i]["f_crit_Hz"] = sw.points[i].f_crit;
      pts[i]["f_over_f_crit"] = sw.points[i].f_over_f_crit;  // +inf -> null in JSON: no segregation
    }
  }
  std::cout << j.dump(2) << "\n";
}

void print_csv(const Setup& S, const ClosureSweep& sw, const std::vector<std::string>& warnings) {
  std::cout << "# segflow closure " << opt.model << " on " << S.source << "; bulk d = " << fmt(sw.d_bulk)
            << " m, rho = " << fmt(sw.rho_bulk) << " kg/m^3\n";
  std::cout << "# parameter set: " << S.choice.summary_line() << "\n";
  for (const auto& t : sw.terms) std::cout << "# term: " << t << "\n";
  for (const auto& w : S.input_warnings) std::cout << "# warning: " << w << "\n";
  for (const auto& w : warnings) std::cout << "# warning: " << w << "\n";
  for (std::size_t i = 0; i < 8; ++i) std::cout << (i ? "," : "") << kHeader[i];
  std::cout << (opt.omega > 0.0 ? ",f_Hz,f_crit_Hz,f/f_crit\n" : "\n");
  for (const auto& p : sw.points) {
    std::cout << fmt(p.I) << "," << fmt(p.shear_rate) << "," << fmt(p.pressure) << "," << fmt(p.phi) << ","
              << fmt(p.z) << "," << fmt(p.T_bar) << "," << fmt(p.w_s) << "," << fmt(p.w_s_scaled);
    if (opt.omega > 0.0) std::cout << "," << fmt(p.f) << "," << fmt(p.f_crit) << "," << fmt(p.f_over_f_crit);
    std::cout << "\n";
  }
}

void print_table(const Setup& S, const ClosureSweep& sw, const std::vector<std::string>& warnings) {
  const Mixture& m = S.mix();
  std::cout << "closure " << opt.model << " on " << S.source << ": " << m.s1.name << " (d_eff " << fmt(m.s1.d_eff)
            << " m, " << fmt(m.s1.rho) << " kg/m^3) over " << m.s2.name << " (d_eff " << fmt(m.s2.d_eff) << " m, "
            << fmt(m.s2.rho) << " kg/m^3), c = " << fmt(sw.c) << ", P = " << fmt(sw.pressure) << " Pa\n";
  std::cout << "I = gamma_dot d sqrt(rho/P) with bulk d = " << fmt(sw.d_bulk) << " m, rho = " << fmt(sw.rho_bulk)
            << " kg/m^3\n";
  std::cout << "parameter set: " << S.choice.summary_line() << "\n";
  for (const auto& t : sw.terms) std::cout << "term: " << t << "\n";
  std::cout << "\n";
  for (const char* h : kHeader) std::printf("%14s", h);
  if (opt.omega > 0.0) std::printf("%14s%14s%14s", "f_Hz", "f_crit_Hz", "f/f_crit");
  std::printf("\n");
  for (const auto& p : sw.points) {
    std::printf("%14.6g%14.6g%14.6g%14.6g%14.6g%14.6g%14.6g%14.6g", p.I, p.shear_rate, p.pressure, p.phi, p.z,
                p.T_bar, p.w_s, p.w_s_scaled);
    if (opt.omega > 0.0) std::printf("%14.6g%14.6g%14.6g", p.f, p.f_crit, p.f_over_f_crit);
    std::printf("\n");
  }
  std::fflush(stdout);
  for (const auto& w : S.input_warnings) std::cout << "warning: " << w << "\n";
  for (const auto& w : warnings) std::cout << "warning: " << w << "\n";
}

int closure_command() {
  ClosureRegistry::instance().get(opt.model, {}, "MODEL");
  if (opt.csv && opt.json) throw InputError("segflow closure: give --csv or --json, not both");
  const InertiaRange range = parse_inertia_range(opt.I_range, opt.log_spaced);
  auto S = make_setup();
  if (opt.pressure > 0.0) S->pressure = opt.pressure;
  const ClosureSweep sw = sweep_closure(*S->closure, S->mix(), S->rheology(), S->pressure, range, opt.omega);
  const auto warnings = sw.distinct_warnings();
  if (opt.json) print_json(*S, sw, warnings);
  else if (opt.csv) print_csv(*S, sw, warnings);
  else print_table(*S, sw, warnings);
  return 0;
}

const Commands::Registration reg(
    {"closure", "evaluate a closure along a sweep of inertia numbers (the master curve w_s(I))",
     [](CLI::App& sub) -> std::function<int()> {
       sub.add_option("model", opt.model, "closure name (`segflow list models`)")->required();
       sub.add_option("--case", opt.case_name, "case NAME or PATH for the mixture, [closure] and [rheology] "
                                               "(default: thesis mixture, 9 mm acetate/glass at 78 Pa)");
       sub.add_option("--set", opt.sets, "override: table.key=value, e.g. closure.beta=2, species2.rho=3900")
           ->take_all();
       sub.add_option("--I", opt.I_range, "inertia-number sweep FROM:TO:N (linear; --log for geometric)")->required();
       sub.add_flag("--log", opt.log_spaced, "geometric spacing of the I sweep");
       sub.add_option("--pressure", opt.pressure, "confining pressure in Pa (default: the case's flow.pressure, or 78)")
           ->check(CLI::PositiveNumber);
       sub.add_option("--omega", opt.omega,
                      "rotation rate in rad/s: adds f = sqrt(omega gamma_dot)/(2 pi), f_crit = |w_s|/d_small and "
                      "f/f_crit (Eq. 3-2, 3-1, 3-4)")
           ->check(CLI::PositiveNumber);
       sub.add_flag("--csv", opt.csv, "comma-separated output (comments start with #)");
       sub.add_flag("--json", opt.json, "one JSON object with terms, warnings and points");
       return closure_command;
     }});

}  // namespace
}  // namespace segflow::cli
