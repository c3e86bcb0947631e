// The fits as a ready-to-paste TOML table and as JSON (rheology_fit.hpp).
#include <cmath>
#include <cstdio>

#include "models/closure.hpp"
#include "models/rheology_functions.hpp"
#include "models/rheology_fit_internal.hpp"

namespace segflow {

using namespace rheology_fit_detail;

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
