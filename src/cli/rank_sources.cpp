#include "cli/rank_sources.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include "continuum/continuum_case.hpp"
#include "continuum/tumbler_settings.hpp"
#include "core/case_paths.hpp"
#include "dem/dem_case.hpp"
#include "models/closure_checks.hpp"
#include "models/rank_table.hpp"

namespace segflow::cli {
namespace {

using Lookup = std::function<std::optional<double>(const std::string&)>;

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot read '" + path + "' (from the command line)");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<Override> overrides_of(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const auto& s : sets) out.push_back(parse_override(s));
  return out;
}

// The resolved case a summary embeds. It is read directly, not re-validated: the run validated it,
// and a fully resolved case states defaults that the schema only accepts when omitted.
toml::table embedded_case(const nlohmann::json& j, const std::string& file) {
  if (!j["case_resolved_toml"].is_string()) throw InputError(file + ": key 'case_resolved_toml' is not a string");
  try {
    return toml::parse(j["case_resolved_toml"].get<std::string>(), file + " (case_resolved_toml)");
  } catch (const toml::parse_error& e) {
    throw InputError(file + ": 'case_resolved_toml' is not valid TOML: " + std::string(e.description()));
  }
}

Lookup toml_lookup(const toml::table& t) {
  return [&t](const std::string& k) -> std::optional<double> { return t.at_path(k).value<double>(); };
}

double need(const nlohmann::json& j, const std::string& key, const std::string& file, const std::string& what) {
  const nlohmann::json* v = &j;
  std::string part;
  std::istringstream ks(key);
  while (std::getline(ks, part, '.')) {
    if (!v->is_object() || !v->contains(part)) break;
    v = &(*v)[part];
  }
  if (!ks.eof() || !v->is_number()) throw InputError(file + ": key '" + key + "' missing or not a number; expected " + what);
  return v->get<double>();
}

// A DEM tumbler run: the scene's measured fill, angle, shear rate and steady IS, the rest from its case.
RankPoint dem_point(const nlohmann::json& summary, const std::string& prefix, const Lookup& key, bool baffle,
                    const std::string& file) {
  const std::string what = "the number a `segflow dem --json` tumbler summary carries";
  auto case_key = [&](const std::string& k, std::optional<double> fallback) {
    if (auto v = key(k)) return *v;
    if (fallback) return *fallback;
    throw InputError(file + ": DEM case key '" + k + "' missing; expected a number (the run's resolved case)");
  };
  RankPoint p;
  p.source = file;
  p.IS = need(summary, "IS_steady", file, what + " (" + prefix + "IS_steady)");
  p.fill = need(summary, "fill", file, what);
  p.theta_deg = need(summary, "dynamic_angle", file, what);
  p.shear_rate = need(summary, "layer_shear_rate", file, what);
  const double d = case_key("particle.d", std::nullopt);
  p.drum_diameter = 2.0 * case_key("tumbler.radius", std::nullopt) * d;
  p.rpm = case_key("tumbler.rpm", std::nullopt);
  p.rho1 = case_key("material.rho", std::nullopt);
  p.rho2 = case_key("species2.rho", p.rho1);
  p.d1 = d;
  p.d2 = case_key("species2.d_ratio", 1.0) * d;
  p.c1 = 1.0 - case_key("tumbler.species2_fraction", 0.5);
  p.label = "DEM " + format_number(p.rpm) + " rpm " + (baffle ? "baffled" : "unbaffled");
  rank_flow(p);
  return p;
}

std::vector<RankPoint> from_dem_json(const nlohmann::json& j, const std::string& file, const RankSourceOptions& o,
                                     std::vector<std::string>& notes) {
  RankPoint p;
  bool baffle = false;
  if (j.contains("dem_case") && j.contains("dem_summary")) {  // a stored reference (validation/tumbler_dem)
    const nlohmann::json& dc = j["dem_case"];
    Lookup key = [&](const std::string& k) -> std::optional<double> {
      const auto dot = k.find('.');
      const std::string t = k.substr(0, dot), n = k.substr(dot + 1);
      if (dc.contains(t) && dc[t].contains(n) && dc[t][n].is_number()) return dc[t][n].get<double>();
      return std::nullopt;
    };
    baffle = dc.contains("tumbler") && dc["tumbler"].value("baffle", false);
    p = dem_point(j["dem_summary"], "dem_summary.", key, baffle, file);
    if (j.contains("steady") && j["steady"].contains("IS_se")) p.IS_se = j["steady"]["IS_se"].get<double>();
  } else if (j.contains("case_resolved_toml")) {
    const toml::table t = embedded_case(j, file);
    baffle = t.at_path("tumbler.baffle").value<bool>().value_or(false);
    p = dem_point(j, "", toml_lookup(t), baffle, file);
  } else {
    if (o.case_name.empty())
      throw InputError(file + ": a `segflow dem` summary without 'case_resolved_toml'; give the DEM case it ran with: "
                              "--case NAME|PATH [--set ...]");
    RawCase raw = RawCase::from_file(resolve_case_path(o.case_name));
    raw.apply(overrides_of(o.sets));
    const Case c = dem::load_dem_case(raw);
    Lookup key = [&](const std::string& k) -> std::optional<double> {
      return c.has(k) ? std::optional<double>(c.real(k)) : std::nullopt;
    };
    baffle = c.boolean("tumbler.baffle");
    p = dem_point(j, "", key, baffle, file);
  }
  if (!baffle) notes.push_back(file + ": the DEM drum has no baffle (the thesis' Ch. 3 drum has one)");
  return {p};
}

// A continuum tumbler case as run: its conditions, the shear rate it used and its own mid-layer f/f_crit.
RankPoint continuum_point(const LoadedCase& L, double IS, const std::string& source) {
  if (L.geometry != "tumbler")
    throw InputError(source + ": geometry '" + L.geometry + "'; segflow rank needs tumbler runs (geometry.kind = \"tumbler\")");
  const Case& c = L.resolved;
  const TumblerSettings s = read_tumbler_settings(c, L.mixture);
  RankPoint p;
  p.source = source;
  p.IS = IS;
  p.drum_diameter = c.real("geometry.diameter");
  p.rpm = c.real("flow.rpm");
  p.fill = c.real("geometry.fill");
  p.rho1 = L.mixture.s1.rho;
  p.rho2 = L.mixture.s2.rho;
  p.d1 = L.mixture.s1.d_eff;
  p.d2 = L.mixture.s2.d_eff;
  p.c1 = L.mixture.c0;
  p.theta_deg = c.real("flow.dynamic_angle");
  p.theta_s_deg = c.real("flow.static_angle");
  p.shear_rate = s.shear_rate;
  p.packing = s.packing;
  p.run_closure = L.closure_name;
  const nlohmann::json regime = L.problem->regime();
  if (regime.contains("f_over_f_crit")) p.run_f_ratio = regime["f_over_f_crit"].get<double>();
  p.label = "continuum " + L.closure_name + " " + format_number(p.rpm) + " rpm rho " + format_number(p.rho1) + "/" +
            format_number(p.rho2);
  rank_flow(p);
  return p;
}

Species species_from(const toml::table& t, const std::string& name, const std::string& file) {
  Species s;
  const auto d = t.at_path(name + ".d").value<double>(), rho = t.at_path(name + ".rho").value<double>();
  if (!d || !rho) throw InputError(file + ": case_resolved_toml lacks " + name + ".d or " + name + ".rho");
  s.name = name;
  s.d = *d;
  s.rho = *rho;
  s.shape = t.at_path(name + ".shape").value<std::string>().value_or("sphere");
  s.length = t.at_path(name + ".length").value<double>().value_or(0.0);
  s.shape_method = t.at_path(name + ".shape_method").value<std::string>().value_or("2d-flowing");
  s.d_eff = effective_diameter(s);
  return s;
}

// A `segflow --json` tumbler summary with its embedded case; the shear rate and the run's own
// mid-layer f/f_crit come from its regime.
RankPoint continuum_point_embedded(const nlohmann::json& j, const std::string& file) {
  const toml::table t = embedded_case(j, file);
  const std::string kind = t.at_path("geometry.kind").value<std::string>().value_or("");
  if (kind != "tumbler")
    throw InputError(file + ": geometry '" + kind + "'; segflow rank needs tumbler runs (geometry.kind = \"tumbler\")");
  auto num = [&](const std::string& k) {
    const auto v = t.at_path(k).value<double>();
    if (!v) throw InputError(file + ": case_resolved_toml lacks '" + k + "'; expected a number");
    return *v;
  };
  const Species s1 = species_from(t, "species1", file), s2 = species_from(t, "species2", file);
  RankPoint p;
  p.source = file;
  p.IS = j["IS_steady"].get<double>();
  p.drum_diameter = num("geometry.diameter");
  p.rpm = num("flow.rpm");
  p.fill = num("geometry.fill");
  p.rho1 = s1.rho;
  p.rho2 = s2.rho;
  p.d1 = s1.d_eff;
  p.d2 = s2.d_eff;
  p.c1 = num("mixture.c0");
  p.theta_deg = num("flow.dynamic_angle");
  p.theta_s_deg = num("flow.static_angle");
  p.packing = num("flow.packing_fraction");
  p.shear_rate = need(j, "regime.shear_rate_mid_1_per_s", file, "the shear rate of a tumbler run's regime");
  if (j["regime"].contains("f_over_f_crit")) p.run_f_ratio = j["regime"]["f_over_f_crit"].get<double>();
  p.run_closure = j.value("closure", "");
  p.label = "continuum " + p.run_closure + " " + format_number(p.rpm) + " rpm rho " + format_number(p.rho1) + "/" +
            format_number(p.rho2);
  rank_flow(p);
  return p;
}

std::vector<RankPoint> from_continuum_json(const nlohmann::json& j, const std::string& file, const RankSourceOptions& o) {
  if (!j["IS_steady"].is_number()) throw InputError(file + ": key 'IS_steady' is not a number (the run failed?)");
  if (j.contains("case_resolved_toml")) return {continuum_point_embedded(j, file)};
  if (o.case_name.empty())
    throw InputError(file + ": a continuum summary without 'case_resolved_toml'; give the case it ran with: --case "
                            "NAME|PATH [--set ...]");
  const auto L = load_continuum_case(RawCase::from_file(resolve_case_path(o.case_name)), overrides_of(o.sets));
  return {continuum_point(*L, j["IS_steady"].get<double>(), file)};
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.emplace_back();
    else if (ch != '\r') out.back() += ch;
  }
  return out;
}

// A `segflow sweep` CSV: the columns before "Froude" are the swept keys (the scale rule's derived
// flow.rpm / output.box_size included); each row is the sweep's case with those overrides.
std::vector<RankPoint> from_sweep_csv(const std::string& text, const std::string& file, const RankSourceOptions& o,
                                      std::vector<std::string>& notes) {
  if (o.case_name.empty())
    throw InputError(file + ": a `segflow sweep` table; give the case and --set overrides it ran with: --case NAME|PATH");
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_csv_line(line);
  std::size_t n_axes = 0, is_col = 0, ok_col = 0;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == "Froude" && n_axes == 0) n_axes = k;
    if (header[k] == "IS_steady") is_col = k;
    if (header[k] == "ok") ok_col = k;
  }
  const std::string path = resolve_case_path(o.case_name);
  std::vector<RankPoint> out;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv_line(line);
    const std::string where = file + ":" + std::to_string(lineno);
    if (f.size() != header.size())
      throw InputError(SourcePos{file, lineno, 1}, "", std::to_string(f.size()) + " fields, the header has " +
                                                            std::to_string(header.size()));
    if (f[ok_col] != "1") {
      notes.push_back(where + ": the sweep point failed (ok = " + f[ok_col] + "); skipped");
      continue;
    }
    std::vector<Override> ov = overrides_of(o.sets);
    for (std::size_t k = 0; k < n_axes; ++k)
      ov.push_back({header[k].substr(0, header[k].find(' ')), f[k]});  // "flow.rpm (froude rule)" -> flow.rpm
    const auto L = load_continuum_case(RawCase::from_file(path), ov);
    try {
      out.push_back(continuum_point(*L, std::stod(f[is_col]), where));
    } catch (const std::invalid_argument&) {
      throw InputError(SourcePos{file, lineno, 1}, "IS_steady", "'" + f[is_col] + "' is not a number");
    }
  }
  return out;
}

}  // namespace

std::vector<RankPoint> load_rank_source(const std::string& path, const RankSourceOptions& o,
                                        std::vector<std::string>& notes) {
  const std::string text = read_text(path);
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(path + ": not valid JSON (" + e.what() + ")");
    }
    if (!j.is_object()) throw InputError(path + ": expected a JSON object");
    if ((j.contains("dem_case") && j.contains("dem_summary")) || j.value("scene", "") == "tumbler")
      return from_dem_json(j, path, o, notes);
    if (j.contains("IS_steady") && j.contains("geometry")) return from_continuum_json(j, path, o);
    throw InputError(path + ": neither a `segflow --json` continuum summary (keys IS_steady, geometry) nor a "
                            "`segflow dem --json` tumbler summary (scene = \"tumbler\") nor a DEM reference (dem_case, "
                            "dem_summary)");
  }
  if (ext != ".csv") throw InputError(path + ": unknown input type '" + ext + "'; allowed: .csv (a rank table or a "
                                             "`segflow sweep` table), .json (segflow --json / segflow dem --json)");
  const std::string header = text.substr(0, text.find('\n'));
  const auto cols = split_csv_line(header);
  const bool sweep = std::find(cols.begin(), cols.end(), "IS_steady") != cols.end() &&
                     std::find(cols.begin(), cols.end(), "ok") != cols.end() &&
                     std::find(cols.begin(), cols.end(), "Froude") != cols.end();
  return sweep ? from_sweep_csv(text, path, o, notes) : parse_rank_table(text, path);
}

}  // namespace segflow::cli
