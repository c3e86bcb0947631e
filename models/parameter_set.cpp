#include "models/parameter_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "models/closure.hpp"
#include "models/rheology_functions.hpp"

namespace segflow {

// Generated at configure time from models/parameter_sets/*.toml (models/CMakeLists.txt).
const std::vector<std::pair<std::string, std::string>>& embedded_parameter_sets();

namespace {

std::string num(double v, const char* f = "%.4g") {
  char b[40];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

SourcePos pos(const toml::node& n, const std::string& label) {
  const auto& r = n.source();
  return SourcePos{label, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
}

// Every closure's declaration of a parameter name (a name may be declared by several closures).
std::vector<const ParamSpec*> closure_specs_named(const std::string& name) {
  std::vector<const ParamSpec*> out;
  for (const auto& [_, e] : ClosureRegistry::instance().entries())
    for (const auto& s : e.params)
      if (s.name == name) out.push_back(&s);
  return out;
}

std::string closure_param_names() {
  std::vector<std::string> names;
  for (const auto& [_, e] : ClosureRegistry::instance().entries())
    for (const auto& s : e.params)
      if (std::find(names.begin(), names.end(), s.name) == names.end()) names.push_back(s.name);
  std::sort(names.begin(), names.end());
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

double number_at(const toml::node& n, const std::string& label, const std::string& key) {
  if (auto d = n.value<double>()) return *d;
  throw InputError(pos(n, label), key, "expected a number");
}

std::string string_at(const toml::table& t, const std::string& k, const std::string& label, const std::string& prefix,
                      bool required) {
  const toml::node* n = t.get(k);
  if (!n) {
    if (required) throw InputError(SourcePos{label, 1, 1}, prefix + k, "is required in a parameter set");
    return "";
  }
  if (auto s = n->value<std::string>()) return *s;
  throw InputError(pos(*n, label), prefix + k, "expected a string");
}

void check_range(const ParamSpec& s, double v, const SourcePos& where, const std::string& key) {
  if (!s.in_range(v))
    throw InputError(where, key, num(v, "%.6g") + " is outside the declared range " + s.range_str());
}

// [rheology] or [closure] values, each checked against its declarations.
void read_values(const toml::table& t, const std::string& table, const std::string& label, ParamValues& out) {
  for (const auto& [k, n] : t) {
    const std::string name(k.str()), key = table + "." + name;
    const double v = number_at(n, label, key);
    if (table == "rheology") {
      const ParamSpec* spec = nullptr;
      for (const auto& s : rheology_param_specs())
        if (s.name == name) spec = &s;
      if (!spec) {
        std::string names;
        for (const auto& s : rheology_param_specs()) names += (names.empty() ? "" : ", ") + s.name;
        throw InputError(pos(n, label), key, "unknown [rheology] parameter; allowed: " + names);
      }
      check_range(*spec, v, pos(n, label), key);
    } else {
      const auto specs = closure_specs_named(name);
      if (specs.empty())
        throw InputError(pos(n, label), key, "no closure declares this parameter; allowed: " + closure_param_names());
      for (const ParamSpec* s : specs) check_range(*s, v, pos(n, label), key);
    }
    out.set(name, v, pos(n, label));
  }
}

DemSource read_dem(const toml::table& t, const std::string& label) {
  const std::string p = "parameter_set.dem.";
  DemSource d;
  d.what = string_at(t, "what", label, p, true);
  d.dem_case = string_at(t, "case", label, p, true);
  d.overrides = string_at(t, "overrides", label, p, false);
  d.commit = string_at(t, "commit", label, p, true);
  const toml::array* seeds = t["seeds"].as_array();
  if (!seeds || seeds->empty()) throw InputError(SourcePos{label, 1, 1}, p + "seeds", "is required: a list of integers");
  for (const auto& s : *seeds) {
    auto v = s.value<int64_t>();
    if (!v) throw InputError(pos(s, label), p + "seeds", "expected integers");
    d.seeds.push_back(*v);
  }
  if (const toml::array* runs = t["runs"].as_array())
    for (const auto& r : *runs)
      if (auto v = r.value<std::string>()) d.runs.push_back(*v);
  return d;
}

ParameterSet thesis_set() {
  ParameterSet s;
  s.name = "thesis";
  s.description = "the thesis' printed constants (the declared defaults of every closure and of [rheology])";
  s.origin = "built-in";
  s.fitted_by = "Liu 2018, Ch. 4-7 (src/physics.md §3)";
  return s;
}

}  // namespace

nlohmann::json ParameterSet::provenance_json() const {
  nlohmann::json j;
  j["name"] = name;
  j["description"] = description;
  j["origin"] = origin;
  if (!fitted_by.empty()) j["fitted_by"] = fitted_by;
  if (!commit.empty()) j["commit"] = commit;
  j["dem"] = nlohmann::json::array();
  for (const auto& d : dem)
    j["dem"].push_back({{"what", d.what},
                        {"case", d.dem_case},
                        {"overrides", d.overrides},
                        {"commit", d.commit},
                        {"seeds", d.seeds},
                        {"runs", d.runs}});
  nlohmann::json se_j = nlohmann::json::object();
  for (const auto& [k, v] : se) se_j[k] = v;
  j["standard_errors"] = se_j;
  return j;
}

std::string ParameterSet::provenance_line() const {
  if (dem.empty()) return description;
  std::ostringstream os;  // (a stream: GCC 12 warns falsely on chained string +)
  os << description << "; DEM:";
  for (const auto& d : dem) {
    os << " [" << d.what << ": " << d.dem_case << (d.overrides.empty() ? "" : " ") << d.overrides << ", commit "
       << d.commit << ", seeds";
    for (std::size_t i = 0; i < d.seeds.size(); ++i) os << (i ? "," : " ") << d.seeds[i];
    os << "]";
  }
  return os.str();
}

ParameterSet parse_parameter_set(const std::string& text, const std::string& label) {
  toml::table root;
  try {
    root = toml::parse(text, label);
  } catch (const toml::parse_error& e) {
    const auto& r = e.source();
    throw InputError(SourcePos{label, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)}, "",
                     "TOML syntax error: " + std::string(e.description()));
  }
  const toml::table* head = root["parameter_set"].as_table();
  if (!head) throw InputError(SourcePos{label, 1, 1}, "parameter_set", "a parameter set needs a [parameter_set] table");
  ParameterSet s;
  const std::string p = "parameter_set.";
  s.name = string_at(*head, "name", label, p, true);
  s.description = string_at(*head, "description", label, p, true);
  s.fitted_by = string_at(*head, "fitted_by", label, p, false);
  s.commit = string_at(*head, "commit", label, p, false);
  s.origin = label;
  if (const toml::array* dem = (*head)["dem"].as_array())
    for (const auto& d : *dem)
      if (const toml::table* t = d.as_table()) s.dem.push_back(read_dem(*t, label));
  for (const auto& [k, n] : root) {
    const std::string table(k.str());
    if (table == "parameter_set") continue;
    const toml::table* t = n.as_table();
    if (table == "rheology" && t) read_values(*t, "rheology", label, s.rheology);
    else if (table == "closure" && t) read_values(*t, "closure", label, s.closure);
    else if (table == "standard_error" && t) {
      for (const auto& [sk, sn] : *t) {
        const toml::table* st = sn.as_table();
        const std::string sub(sk.str());
        if (!st || (sub != "rheology" && sub != "closure"))
          throw InputError(pos(sn, label), "standard_error." + sub, "expected [standard_error.rheology] or [standard_error.closure]");
        for (const auto& [ek, en] : *st) {
          const std::string key = sub + "." + std::string(ek.str());
          const double v = number_at(en, label, "standard_error." + key);
          if (!(v >= 0)) throw InputError(pos(en, label), "standard_error." + key, "a standard error must be >= 0");
          s.se[key] = v;
        }
      }
    } else if (table == "notes" && t) {
      for (const auto& [nk, nn] : *t)
        if (auto v = nn.value<std::string>()) s.notes[std::string(nk.str())] = *v;
    } else {
      throw InputError(pos(n, label), table,
                       "unknown table in a parameter set; allowed: parameter_set, rheology, closure, standard_error, notes");
    }
  }
  for (const auto& [key, _] : s.se) {
    const bool rh = key.rfind("rheology.", 0) == 0;
    const std::string name = key.substr(key.find('.') + 1);
    if (!(rh ? s.rheology.has(name) : s.closure.has(name)))
      throw InputError(SourcePos{label, 1, 1}, "standard_error." + key, "a standard error for a value the set does not give");
  }
  return s;
}

std::vector<std::string> builtin_parameter_set_names() {
  std::vector<std::string> out{"thesis"};
  for (const auto& [n, _] : embedded_parameter_sets()) out.push_back(n);
  std::sort(out.begin(), out.end());
  return out;
}

const ParameterSet& builtin_parameter_set(const std::string& name) {
  static const std::map<std::string, ParameterSet> sets = [] {
    std::map<std::string, ParameterSet> m;
    m["thesis"] = thesis_set();
    for (const auto& [n, text] : embedded_parameter_sets()) {
      ParameterSet s = parse_parameter_set(text, "models/parameter_sets/" + n + ".toml");
      s.origin = "built-in (models/parameter_sets/" + n + ".toml)";
      m[n] = s;
    }
    return m;
  }();
  auto it = sets.find(name);
  if (it == sets.end()) throw std::logic_error("no built-in parameter set '" + name + "'");
  return it->second;
}

ParameterSet load_parameter_set(const std::string& v, const std::string& relative_to, const SourcePos& where,
                                const std::string& key) {
  const auto names = builtin_parameter_set_names();
  if (std::find(names.begin(), names.end(), v) != names.end()) return builtin_parameter_set(v);
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  namespace fs = std::filesystem;
  if (fs::path(v).extension() != ".toml")
    throw InputError(where, key, "unknown parameter set '" + v + "'; allowed: " + allowed +
                                     ", or a path to a .toml file written by `segflow calibrate`");
  fs::path path(v);
  if (path.is_relative() && !relative_to.empty()) {
    const fs::path near = fs::path(relative_to).parent_path() / path;
    if (fs::exists(near)) path = near;
  }
  std::ifstream in(path);
  if (!in) throw InputError(where, key, "cannot open parameter set file '" + v + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_parameter_set(ss.str(), path.string());
}

void declare_parameter_set_key(Schema& s) {
  std::string names;
  for (const auto& n : builtin_parameter_set_names()) names += (names.empty() ? "" : ", ") + n;
  s.add(string_key(kParameterSetKey, std::string(kDefaultParameterSet), {},
                   "named closure parameter set: " + names +
                       " (`segflow describe MODEL` lists them), or a .toml file written by `segflow calibrate`; "
                       "[closure] and [rheology] keys given in the case win over the set"));
}

nlohmann::json ParameterSetChoice::json() const {
  return {{"name", name}, {"origin", origin}, {"provenance", provenance}, {"from_set", from_set}, {"from_case", from_case}};
}

std::string ParameterSetChoice::summary_line() const {
  std::string s = name + " (" + origin + "): " + std::to_string(from_set.size()) + " value(s) from the set";
  if (!from_case.empty()) {
    s += ", the case's own for";
    for (const auto& k : from_case) s += " " + k;
  }
  return s;
}

ClosureInputs apply_parameter_set(const ParameterSet& set, const std::vector<ParamSpec>& closure_specs,
                                  const ParamValues& rheology_given, const ParamValues& closure_given) {
  ClosureInputs out;
  out.choice.name = set.name;
  out.choice.origin = set.origin;
  out.choice.provenance = set.provenance_line();
  auto take = [&](const std::string& table, const std::vector<ParamSpec>& specs, const ParamValues& from_set,
                  const ParamValues& given, ParamValues& into) {
    for (const auto& spec : specs) {
      const std::string key = table + "." + spec.name;
      if (given.has(spec.name)) {
        into.set(spec.name, given[spec.name], given.where(spec.name));
        if (from_set.has(spec.name)) out.choice.from_case.push_back(key);
      } else if (from_set.has(spec.name)) {
        into.set(spec.name, from_set[spec.name], from_set.where(spec.name));
        auto se = set.se.find(key);
        out.choice.from_set.push_back(key + " = " + num(from_set[spec.name], "%.6g") +
                                      (se != set.se.end() ? " +- " + num(se->second, "%.2g") : ""));
      }
    }
    // Unknown names stay in, so that resolve_params rejects them with the case's position.
    for (const auto& [name, v] : given.all())
      if (!into.has(name)) into.set(name, v.value, v.where);
  };
  take("rheology", rheology_param_specs(), set.rheology, rheology_given, out.rheology);
  take("closure", closure_specs, set.closure, closure_given, out.closure);
  return out;
}

ClosureInputs apply_parameter_set(const Case& c, const std::vector<ParamSpec>& closure_specs) {
  const std::string v = c.str(kParameterSetKey);
  const ParameterSet set = load_parameter_set(v, c.file(), c.where(kParameterSetKey), kParameterSetKey);
  return apply_parameter_set(set, closure_specs, c.params_under("rheology"), c.params_under("closure"));
}

std::string describe_parameter_sets(const std::vector<ParamSpec>& closure_specs, bool uses_rheology) {
  std::ostringstream os;
  os << "\n  parameter sets (" << kParameterSetKey << "; the case's own [closure]/[rheology] keys win):\n";
  const auto names = builtin_parameter_set_names();
  os << "    " << std::left;
  char b[200];
  std::snprintf(b, sizeof b, "%-24s", "key");
  os << b;
  for (const auto& n : names) {
    std::snprintf(b, sizeof b, "%-26s", (n + (n == kDefaultParameterSet ? " (default)" : "")).c_str());
    os << b;
  }
  os << "\n";
  auto row = [&](const std::string& table, const ParamSpec& spec) {
    std::snprintf(b, sizeof b, "    %-24s", (table + "." + spec.name).c_str());
    os << b;
    for (const auto& n : names) {
      const ParameterSet& s = builtin_parameter_set(n);
      const ParamValues& vals = table == "rheology" ? s.rheology : s.closure;
      std::string cell = num(vals.has(spec.name) ? vals[spec.name] : spec.default_value, "%.4g");
      auto se = s.se.find(table + "." + spec.name);
      if (se != s.se.end()) cell += " +- " + num(se->second, "%.2g");
      else if (!vals.has(spec.name) && n != "thesis") cell += " (thesis)";
      std::snprintf(b, sizeof b, "%-26s", cell.c_str());
      os << b;
    }
    os << "\n";
  };
  for (const auto& spec : closure_specs) row("closure", spec);
  if (uses_rheology)
    for (const auto& spec : rheology_param_specs()) row("rheology", spec);
  for (const auto& n : names) {
    const ParameterSet& s = builtin_parameter_set(n);
    os << "    " << n << ": " << s.provenance_line() << "\n";
    for (const auto& [k, note] : s.notes) os << "      " << k << ": " << note << "\n";
  }
  return os.str();
}

}  // namespace segflow
