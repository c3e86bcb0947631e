// `segflow calibrate`: DEM -> closures in one command (issue 12 §1, src/physics.md §8 D1). Runs the
// shear-cell DEM points a fit needs for the user's material (density intruders over a range of I,
// size intruders over a range of r), fits z(I), phi(I), T_bar(I), the rheology-density k and the
// rheology-size A and C (models/rheology_fit.*), and writes a named parameter set (TOML) with the
// DEM case, the commit, the seeds and each parameter's standard error, which a case loads with
// closure.parameter_set = "PREFIX.toml". --runs and --points refit stored outputs without DEM.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "cli/command.hpp"
#include "core/case_paths.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "io/hdf5_file.hpp"
#include "models/parameter_set.hpp"
#include "models/rheology_fit.hpp"
#include "models/rheology_functions.hpp"

namespace segflow::cli {
namespace {

struct CalibrateOptions {
  std::string case_name = "shear_cell_dem", out = "segflow_calibration", name = "calibrated", points_csv;
  std::vector<std::string> sets, density_sets, size_sets, fixes, runs;
  std::vector<double> wall_velocities, size_ratios{0.5, 0.6, 0.75, 0.9, 1.0}, size_wall_velocities;
  double E = NAN, nu = NAN, mu = NAN, rho = NAN, d = NAN, density_ratio = 2.0, size_pressure = 1000.0;
  long seed = 1;
  int threads = 1;
  bool json = false, quiet = false;
} opt;

// The I the density runs aim at (issue 12: about 0.05 to 1), reached by U = I (H/d) sqrt(P/rho).
const std::vector<double> kTargetI = {0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 1.0};
constexpr double kSizeTargetI = 0.35;

std::string fmt(double v, const char* f = "%.6g") {
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream f(tmp);
    if (!f || !(f << text) || !f.flush()) throw InputError("cannot write '" + path + "'");
  }
  std::filesystem::rename(tmp, path);
}

// The source tree's commit at run time (the binary is built from it).
std::string source_commit() {
  const std::string src = std::filesystem::path(SEGFLOW_SOURCE_CASES_DIR).parent_path().string();
  const std::string cmd = "git -C '" + src + "' describe --always --dirty --abbrev=12 2>/dev/null";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char b[128];
    while (fgets(b, sizeof b, p)) out += b;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out.empty() ? "unknown (no git checkout at " + src + ")" : out;
}

// --- the DEM runs ----------------------------------------------------------------------------

struct Run {
  std::string label, h5;
  std::vector<std::string> overrides;
};

std::vector<std::string> material_overrides() {
  std::vector<std::string> o;
  auto add = [&](const char* key, double v) {
    if (std::isfinite(v)) o.push_back(std::string(key) + "=" + fmt(v, "%.10g"));
  };
  add("material.E", opt.E);
  add("material.nu", opt.nu);
  add("material.mu", opt.mu);
  add("material.rho", opt.rho);
  add("particle.d", opt.d);
  for (const auto& s : opt.sets) o.push_back(s);
  return o;
}

Case load_with(const std::string& path, const std::vector<std::string>& overrides) {
  RawCase raw = RawCase::from_file(path);
  std::vector<Override> ov;
  for (const auto& s : overrides) ov.push_back(parse_override(s));
  raw.apply(ov);
  return dem::load_dem_case(raw);
}

std::string joined(const std::vector<std::string>& v, const char* sep = " ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// Density runs (modified gravity, heavy intruders of the same size) at the target I, and size
// runs (full gravity, intruders of the bulk's density) at each r. Overrides apply in order, so
// --density-set / --size-set win over these defaults.
std::vector<Run> plan_runs(const std::string& path, const std::string& dir, std::vector<std::string>& size_common,
                           std::vector<std::string>& density_common) {
  const std::vector<std::string> base = material_overrides();
  const Case c = load_with(path, base);
  const double rho = c.real("material.rho"), H_over_d = c.real("shear.depth");
  const double P = c.real("shear.pressure");
  density_common = base;
  for (const auto& s : std::vector<std::string>{"shear.gravity=modified", "intruder.d_ratio=1",
                                                "intruder.rho=" + fmt(opt.density_ratio * rho, "%.10g"),
                                                "shear.seed=" + std::to_string(opt.seed)})
    density_common.push_back(s);
  for (const auto& s : opt.density_sets) density_common.push_back(s);
  size_common = base;
  for (const auto& s : std::vector<std::string>{"shear.gravity=full", "shear.pressure=" + fmt(opt.size_pressure),
                                                "intruder.rho=" + fmt(rho, "%.10g"), "intruder.count=32",
                                                "shear.strain=120", "intruder.fit_from_strain=15",
                                                "intruder.window_strain=100", "shear.seed=" + std::to_string(opt.seed)})
    size_common.push_back(s);
  for (const auto& s : opt.size_sets) size_common.push_back(s);
  std::vector<double> U = opt.wall_velocities;
  if (U.empty())
    for (double I : kTargetI) U.push_back(I * H_over_d * std::sqrt(P / rho));
  std::vector<Run> runs;
  for (double u : U) {
    Run r{"density U=" + fmt(u, "%.4g"), dir + "/density_U" + fmt(u, "%.4g") + ".h5", density_common};
    r.overrides.push_back("shear.wall_velocity=" + fmt(u, "%.10g"));
    runs.push_back(r);
  }
  std::vector<double> Us = opt.size_wall_velocities;
  if (Us.empty()) Us.push_back(kSizeTargetI * H_over_d * std::sqrt(opt.size_pressure / rho));
  for (double u : Us)
    for (double r : opt.size_ratios) {
      Run run{"size r=" + fmt(r, "%.3g") + " U=" + fmt(u, "%.4g"),
              dir + "/size_r" + fmt(r, "%.3g") + "_U" + fmt(u, "%.4g") + ".h5", size_common};
      run.overrides.push_back("intruder.d_ratio=" + fmt(r, "%.10g"));
      run.overrides.push_back("shear.wall_velocity=" + fmt(u, "%.10g"));
      runs.push_back(run);
    }
  return runs;
}

void run_one(const std::string& path, const Run& r) {
  const Case c = load_with(path, r.overrides);
  const dem::Scene& scene = dem::SceneRegistry::instance().get(c.str("scene.kind"));
  if (scene.name != "shear_cell")
    throw InputError(path + ": scene.kind = '" + scene.name + "': calibrate needs the shear_cell scene");
  dem::SceneContext ctx;
  ctx.progress = false;
  Hdf5File h5(r.h5);
  h5.attr("/", "case", c.to_toml());
  h5.attr("/", "scene", scene.name);
  h5.attr("/", "segflow_version", std::string(SEGFLOW_VERSION));
  const nlohmann::json j = scene.run(c, ctx, h5);
  h5.commit();
  if (!opt.quiet && !opt.json)
    std::cerr << "segflow calibrate: " << r.label << ": I = " << fmt(j.value("inertia_number", NAN), "%.3g")
              << ", " << fmt(j.value("wall_time", NAN), "%.1f") << " s\n";
}

// --- the fits --------------------------------------------------------------------------------

ParamValues parse_fixes() {
  ParamValues v;
  for (const auto& s : opt.fixes) {
    const Override o = parse_override(s);
    std::size_t used = 0;
    double x = NAN;
    try {
      x = std::stod(o.value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != o.value.size()) throw InputError("--fix " + s + ": '" + o.value + "' is not a number");
    bool known = o.path == "beta" || o.path == "rho_power" || o.path == "A" || o.path == "C" || o.path == "phi0" ||
                 o.path == "lambda_power" || o.path == "A_I";
    for (const auto& spec : rheology_param_specs()) known = known || spec.name == o.path;
    if (!known)
      throw InputError("--fix " + s + ": unknown name '" + o.path +
                       "'; allowed: the [rheology] names, beta, rho_power, A, C, phi0, lambda_power, A_I");
    v.set(o.path, x, SourcePos{"<command line>", 0, 0});
  }
  return v;
}

struct Fits {
  std::vector<FitResult> rheology;  // z, phi, T, k
  FitResult size;
  ParamValues merged, fixed;
  std::vector<std::string> warnings, excluded, held;  // held: too few points, kept at the thesis' value
};

Fits fit_all(const RheologyData& all) {
  Fits f;
  f.fixed = parse_fixes();
  RheologyData density, size;
  for (const auto& p : all.points) {
    if (!p.confined) {
      f.excluded.push_back(p.source + " (core pressure > 10 % off the set one: not a confined flow)");
      continue;
    }
    (std::isfinite(p.w_size) ? size : density).points.push_back(p);
  }
  if (density.points.empty()) throw InputError("segflow calibrate: no density-intruder point to fit z, phi, T_bar, k");
  if (size.points.empty()) throw InputError("segflow calibrate: no size-intruder point (full gravity) to fit A, C");
  // An exponent of z(I) that fewer than 2 confined points determine is held at the thesis' value.
  const ParamValues rh0 = merged_rheology({}, f.fixed);
  int below = 0, above = 0;
  for (const auto& p : density.points) (p.I > rh0["I_c"] ? above : below)++;
  for (const auto& [name, n] : {std::pair<std::string, int>{"a_low", below}, {"a_high", above}})
    if (n < 2 && !f.fixed.has(name)) {
      f.fixed.set(name, rh0[name]);
      f.held.push_back("rheology." + name);
      f.warnings.push_back("z fit: only " + std::to_string(n) + " confined point(s) on the " +
                           (name == "a_low" ? "low" : "high") + " side of I_c: " + name + " held at " +
                           fmt(rh0[name]) + " (thesis)");
    }
  FitOptions fo;
  fo.fixed = f.fixed;
  f.rheology.push_back(fit_coordination(density, fo));
  f.rheology.push_back(fit_packing(density, fo));
  f.rheology.push_back(fit_temperature(density, fo));
  f.merged = merged_rheology(f.rheology, f.fixed);
  f.rheology.push_back(fit_density_prefactor(density, f.merged, fo, &f.rheology.front()));
  ParamValues size_fixed;
  size_fixed.set("phi0", 0.74);
  size_fixed.set("lambda_power", 0.0);
  f.size = fit_size_term(size, f.merged, fo, size_fixed);
  f.warnings.insert(f.warnings.begin(), all.warnings.begin(), all.warnings.end());
  for (const auto& r : f.rheology) f.warnings.insert(f.warnings.end(), r.warnings.begin(), r.warnings.end());
  f.warnings.insert(f.warnings.end(), f.size.warnings.begin(), f.size.warnings.end());
  return f;
}

struct Provenance {
  std::string dem_case, commit, density_overrides, size_overrides, command;
  std::vector<std::string> density_runs, size_runs;
};

std::string toml_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return o + "\"";
}

std::string toml_list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + toml_str(v[i]);
  return s + "]";
}

void dem_entry(std::ostringstream& os, const std::string& what, const Provenance& pv, const std::string& overrides,
               const std::vector<std::string>& runs) {
  os << "\n[[parameter_set.dem]]\nwhat = " << toml_str(what) << "\ncase = " << toml_str(pv.dem_case)
     << "\noverrides = " << toml_str(overrides) << "\ncommit = " << toml_str(pv.commit) << "\nseeds = [" << opt.seed
     << "]\nruns = " << toml_list(runs) << "\n";
}

// The parameter set in the format parse_parameter_set reads (checked by a round trip).
std::string set_toml(const Fits& f, const Provenance& pv) {
  std::ostringstream os;
  os << "# segflow parameter set written by `segflow calibrate`; load it with\n#   closure.parameter_set = \""
     << std::filesystem::path(opt.out + ".toml").filename().string() << "\"\n";
  os << "[parameter_set]\nname = " << toml_str(opt.name) << "\ndescription = "
     << toml_str("fitted to segflow's DEM shear cell by segflow calibrate") << "\nfitted_by = " << toml_str(pv.command)
     << "\ncommit = " << toml_str(pv.commit) << "\n";
  dem_entry(os, "density intruders: z(I), phi(I), T_bar(I), k", pv, pv.density_overrides, pv.density_runs);
  dem_entry(os, "size intruders: A, C", pv, pv.size_overrides, pv.size_runs);
  std::ostringstream se_r, se_c;
  os << "\n[rheology]\n";
  for (const auto& s : rheology_param_specs()) os << s.name << " = " << fmt(f.merged[s.name], "%.17g") << "\n";
  for (const auto& r : f.rheology)
    for (const auto& p : r.params)
      if (p.fitted && std::isfinite(p.se)) (r.function == "k" ? se_c : se_r) << p.name << " = " << fmt(p.se, "%.4g") << "\n";
  const FitResult& k = f.rheology.back();
  os << "\n[closure]\nk = " << fmt(k.value("k"), "%.17g") << "\nbeta = " << fmt(k.value("beta"), "%.17g") << "\n";
  if (f.fixed.has("rho_power")) os << "rho_power = " << fmt(f.fixed["rho_power"], "%.17g") << "\n";
  for (const auto& p : f.size.params) {
    os << p.name << " = " << fmt(p.value, "%.17g") << "\n";
    if (p.fitted && std::isfinite(p.se)) se_c << p.name << " = " << fmt(p.se, "%.4g") << "\n";
  }
  os << "\n[standard_error.rheology]\n" << se_r.str() << "\n[standard_error.closure]\n" << se_c.str();
  os << "\n[notes]\n\"closure.beta\" = \"held fixed: density intruders determine only k beta\"\n"
        "\"closure.phi0, closure.lambda_power\" = \"held fixed (0.74; 0: the passage factor is a probability)\"\n";
  if (f.fixed.has("A_I"))
    os << "\"closure.A_I\" = \"held fixed by --fix (A is fitted at it); the shear-cell size intruders have one I\"\n";
  if (f.fixed.has("rho_power"))
    os << "\"closure.rho_power\" = \"held fixed by --fix (k is fitted at it); runs at one density ratio cannot determine it\"\n";
  for (const auto& s : rheology_param_specs()) {
    const bool held = std::find(f.held.begin(), f.held.end(), "rheology." + s.name) != f.held.end();
    if (held) os << "\"rheology." << s.name << "\" = \"held at the thesis' value: fewer than 2 confined points determine it\"\n";
    else if (f.fixed.has(s.name)) os << "\"rheology." << s.name << "\" = \"held fixed by --fix\"\n";
  }
  return os.str();
}

nlohmann::json size_match(const FitResult& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < s.I.size(); ++i) {
    const double dev = (s.y[i] - s.fitted[i]) / s.y_err[i];
    rows.push_back({{"r", s.r[i]}, {"I", s.I[i]}, {"w_dem", s.y[i]}, {"w_dem_se", s.y_err[i]},
                    {"w_model", s.fitted[i]}, {"deviation_in_se", dev}, {"within_2_se", std::abs(dev) <= 2.0}});
  }
  return rows;
}

void print_summary(const Fits& f, const std::string& toml_path) {
  std::cout << "segflow calibrate: parameter set '" << opt.name << "' -> " << toml_path << "\n";
  for (const auto& r : f.rheology) {
    std::cout << "  " << r.function << ":";
    for (const auto& p : r.params)
      if (p.fitted) std::cout << " " << p.name << " = " << fmt(p.value, "%.4g") << " +- " << fmt(p.se, "%.2g");
    std::cout << "  (" << r.n_points << " points, reduced chi2 " << fmt(r.reduced_chi2, "%.3g") << ")\n";
  }
  std::cout << "  size:";
  for (const auto& p : f.size.params)
    if (p.fitted) std::cout << " " << p.name << " = " << fmt(p.value, "%.4g") << " +- " << fmt(p.se, "%.2g");
  std::cout << "  (" << f.size.n_points << " points, reduced chi2 " << fmt(f.size.reduced_chi2, "%.3g") << ")\n";
  std::cout << "  size intruders, DEM against the fitted term:\n      r       I     w_DEM (m/s)          w_model     "
               "dev/SE\n";
  for (const auto& row : size_match(f.size))
    std::cout << "    " << fmt(row["r"], "%5.3f") << "  " << fmt(row["I"], "%6.3f") << "  "
              << fmt(row["w_dem"], "%9.5f") << " +- " << fmt(row["w_dem_se"], "%7.5f") << "  "
              << fmt(row["w_model"], "%9.5f") << "  " << fmt(row["deviation_in_se"], "%+6.2f") << "\n";
  for (const auto& e : f.excluded) std::cout << "  left out: " << e << "\n";
}

// --- command ---------------------------------------------------------------------------------

// Provenance comments of a points CSV: "# key: value" lines, read back by --points.
std::map<std::string, std::string> csv_provenance(const std::string& path) {
  std::map<std::string, std::string> m;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("# ", 0) == 0 && line.find(": ") != std::string::npos) {
      const auto c = line.find(": ");
      m[line.substr(2, c - 2)] = line.substr(c + 2);
    }
  return m;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string x;
  while (ss >> x) v.push_back(x);
  return v;
}

int calibrate_command(const std::string& command_line) {
  namespace fs = std::filesystem;
  const auto dir = fs::absolute(opt.out).parent_path();
  if (!fs::is_directory(dir)) throw InputError("output directory '" + dir.string() + "' (from --out) does not exist");
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  for (double r : opt.size_ratios)
    if (!(r > 0 && r <= 1)) throw InputError("--size-ratios: " + fmt(r) + " is not in (0, 1]");
  Provenance pv;
  pv.command = command_line;
  pv.commit = source_commit();
  RheologyData data;
  if (!opt.points_csv.empty()) {
    data = read_rheology_csv(opt.points_csv);
    auto m = csv_provenance(opt.points_csv);
    pv.dem_case = m["dem_case"];
    if (!m["commit"].empty()) pv.commit = m["commit"];
    pv.density_overrides = m["density_overrides"];
    pv.size_overrides = m["size_overrides"];
    pv.density_runs = split_list(m["density_runs"]);
    pv.size_runs = split_list(m["size_runs"]);
  } else {
    std::vector<std::string> h5 = opt.runs;
    const std::string path = resolve_case_path(opt.case_name);
    pv.dem_case = path;
    std::vector<std::string> size_common, density_common;
    if (h5.empty()) {
      const std::string runs_dir = opt.out + "_runs";
      fs::create_directories(runs_dir);
      const auto plan = plan_runs(path, runs_dir, size_common, density_common);
      for (const auto& r : plan) run_one(path, r);
      for (const auto& r : plan) h5.push_back(r.h5);
      pv.density_overrides = joined(density_common) + " shear.wall_velocity=U per run";
      pv.size_overrides = joined(size_common) + " intruder.d_ratio=r shear.wall_velocity=U per run";
    } else {
      pv.dem_case = "see each run's stored case (attribute 'case' of /)";
      pv.density_overrides = pv.size_overrides = "as stored in each run";
    }
    data = read_shear_cell_hdf5(h5);
    for (const auto& p : data.points) (std::isfinite(p.w_size) ? pv.size_runs : pv.density_runs).push_back(p.source);
  }
  const Fits f = fit_all(data);
  const std::string text = set_toml(f, pv);
  parse_parameter_set(text, opt.out + ".toml");  // the set must load as written
  nlohmann::json j;
  j["parameter_set"] = opt.name;
  j["commit"] = pv.commit;
  for (const auto& r : f.rheology) j["fits"][r.function] = fit_json(r);
  j["fits"]["size"] = fit_json(f.size);
  j["size_match"] = size_match(f.size);
  j["left_out"] = f.excluded;
  j["warnings"] = f.warnings;
  j["files"] = {{"parameter_set", opt.out + ".toml"}, {"json", opt.out + ".json"}};
  if (opt.points_csv.empty()) {
    const std::vector<std::string> header = {
        "segflow calibrate DEM points (regenerate the fit: segflow calibrate --points THIS_FILE)",
        "dem_case: " + pv.dem_case, "commit: " + pv.commit, "seeds: " + std::to_string(opt.seed),
        "density_overrides: " + pv.density_overrides, "size_overrides: " + pv.size_overrides,
        "density_runs: " + joined(pv.density_runs), "size_runs: " + joined(pv.size_runs)};
    RheologyData kept;  // the CSV carries the points the fit used (a refit from it is the same fit)
    std::vector<std::string> h = header;
    for (const auto& p : data.points) {
      if (p.confined) kept.points.push_back(p);
      else h.push_back("left out (not confined): " + p.source);
    }
    write_atomically(opt.out + "_points.csv", rheology_csv(kept, h));
    j["files"]["points"] = opt.out + "_points.csv";
  }
  write_atomically(opt.out + ".toml", text);
  write_atomically(opt.out + ".json", j.dump(2) + "\n");
  if (opt.json) std::cout << j.dump(2) << "\n";
  else print_summary(f, opt.out + ".toml");
  for (const auto& w : f.warnings) std::cerr << "segflow calibrate: warning: " << w << "\n";
  return 0;
}

const Commands::Registration reg(
    {"calibrate", "run the DEM shear-cell points and fit a closure parameter set for a material",
     [](CLI::App& sub) -> std::function<int()> {
       sub.footer(
           "Runs density intruders (modified gravity, rho_i = density-ratio x rho) at wall speeds that aim at\n"
           "I = 0.05 ... 1 (U = I (H/d) sqrt(P/rho)), and size intruders (full gravity, bulk density, CP\n"
           "--size-pressure) at each --size-ratios, then fits z(I), phi(I), T_bar(I), k and the size term's A\n"
           "and C, and writes PREFIX.toml (a parameter set), PREFIX.json and PREFIX_points.csv.\n"
           "Use it in a case:  [closure] parameter_set = \"PREFIX.toml\"\n"
           "Example: segflow calibrate --E 7e10 --nu 0.25 --mu 0.3 --rho 2500 --d 0.003 --out glass");
       sub.add_option("--case", opt.case_name, "DEM shear-cell case NAME|PATH (default shear_cell_dem)");
       sub.add_option("--E", opt.E, "Young's modulus (Pa) of the material");
       sub.add_option("--nu", opt.nu, "Poisson's ratio");
       sub.add_option("--mu", opt.mu, "sliding friction coefficient");
       sub.add_option("--rho", opt.rho, "particle density (kg/m^3)");
       sub.add_option("--d", opt.d, "particle diameter (m)");
       sub.add_option("--set", opt.sets, "DEM case override for every run: table.key=value")->take_all();
       sub.add_option("--density-set", opt.density_sets, "override for the density runs only")->take_all();
       sub.add_option("--size-set", opt.size_sets, "override for the size runs only")->take_all();
       sub.add_option("--density-ratio", opt.density_ratio, "rho_intruder / rho of the density runs (default 2)");
       sub.add_option("--wall-velocities", opt.wall_velocities, "density runs' wall speeds, m/s (default: aim at I)")
           ->delimiter(',');
       sub.add_option("--size-ratios", opt.size_ratios, "size runs' d_intruder/d (default 0.5,0.6,0.75,0.9,1)")
           ->delimiter(',');
       sub.add_option("--size-wall-velocities", opt.size_wall_velocities,
                      "size runs' wall speeds, m/s (default: aim at I = 0.35)")
           ->delimiter(',');
       sub.add_option("--size-pressure", opt.size_pressure, "size runs' lid pressure, Pa (default 1000)");
       sub.add_option("--seed", opt.seed, "shear.seed of every run (default 1)");
       sub.add_option("--fix", opt.fixes, "hold a parameter fixed: NAME=VALUE ([rheology] names, beta, rho_power, A, C)")
           ->take_all();
       sub.add_option("--name", opt.name, "name of the parameter set (default: calibrated)");
       sub.add_option("--out", opt.out, "prefix of the outputs (default: segflow_calibration)");
       auto* runs = sub.add_option("--runs", opt.runs, "fit these stored shear-cell outputs (.h5) instead of running")
                        ->take_all();
       sub.add_option("--points", opt.points_csv, "fit a stored PREFIX_points.csv instead of running")->excludes(runs);
       sub.add_option("--threads", opt.threads, "OpenMP threads per DEM run (default 1)");
       sub.add_flag("--json", opt.json, "print the JSON summary on stdout");
       sub.add_flag("--quiet", opt.quiet, "no per-run progress lines");
       return [&sub] {
         std::string cl = "segflow calibrate";
         for (const auto& o : sub.get_options())
           if (o->count() > 0 && o->get_name() != "--help")
             cl += " " + o->get_name() + (o->get_expected_min() > 0 ? " " + joined(o->as<std::vector<std::string>>()) : "");
         return calibrate_command(cl);
       };
     }});

}  // namespace
}  // namespace segflow::cli
