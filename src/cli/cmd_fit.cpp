// `segflow fit (--csv FILE | --dem FILE...) [--fit z,phi,T,k] [--out PREFIX] [--json]`: fits the
// shared [rheology] functions (and the rheology-density k) to measured states, typically DEM
// shear-cell runs, and writes a ready-to-paste TOML table, a JSON summary and a PNG plot.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <unistd.h>

#include "cli/command.hpp"
#include "core/case.hpp"
#include "io/png_image.hpp"
#include "models/rheology_fit.hpp"
#include "models/rheology_functions.hpp"

namespace segflow::cli {
namespace {

struct FitCliOptions {
  std::string csv, fit, out = "segflow_fit", z_series = "z";
  std::vector<std::string> dem, sets;
  bool json = false, fit_I_c = false, absolute = false, no_plot = false, I_errors = false;
} opt;

const std::vector<std::string> kFunctions = {"z", "phi", "T", "k"};

std::string fmt(double v, const char* f = "%.6g") {
  char b[40];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Temp + rename: a failed run never leaves a truncated file.
void write_atomically(const std::string& path, const std::string& text) {
  const auto dir = std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(dir))
    throw InputError("output directory '" + dir.string() + "' (from --out) does not exist");
  const std::string tmp = path + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream f(tmp);
    if (!f) throw InputError("cannot write '" + path + "'");
    f << text;
    if (!f.flush()) throw InputError("cannot write '" + path + "'");
  }
  std::filesystem::rename(tmp, path);
}

ParamValues parse_sets() {
  ParamValues v;
  for (const auto& s : opt.sets) {
    Override o = parse_override(s);
    std::string name = o.path;
    for (const char* prefix : {"rheology.", "closure."})
      if (name.rfind(prefix, 0) == 0) name = name.substr(std::strlen(prefix));
    bool known = name == "beta" || name == "k";
    for (const auto& spec : rheology_param_specs()) known = known || spec.name == name;
    if (!known) {
      std::string names;
      for (const auto& spec : rheology_param_specs()) names += spec.name + ", ";
      throw InputError("--set " + s + ": unknown name '" + name + "'; allowed: " + names + "beta, k");
    }
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(o.value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != o.value.size()) throw InputError("--set " + s + ": '" + o.value + "' is not a number");
    v.set(name, x, SourcePos{"<command line>", 0, 0});
  }
  return v;
}

// --- plot ------------------------------------------------------------------------------------

struct Panel {
  std::string title, ylabel;
  bool log_x = true, log_y = false;
  std::vector<double> x, xe, y, ye;
  std::function<double(double)> curve;
  double mark_x = NAN;  // a vertical guide (I_c)
};

void draw_panel(Canvas& cv, double ox, double oy, double W, double H, const Panel& p) {
  const double L = 70, R = 15, T = 42, B = 45;
  auto tx = [&](double v) { return p.log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return p.log_y ? std::log10(std::max(v, 1e-300)) : v; };
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    x0 = std::min(x0, tx(p.x[i]));
    x1 = std::max(x1, tx(p.x[i]));
    const double e = p.ye.empty() || !std::isfinite(p.ye[i]) ? 0.0 : p.ye[i];
    y0 = std::min(y0, ty(p.y[i] - e > 0 || !p.log_y ? p.y[i] - e : p.y[i]));
    y1 = std::max(y1, ty(p.y[i] + e));
  }
  const double mx = x1 > x0 ? 0.08 * (x1 - x0) : 0.1;
  x0 -= mx;
  x1 += mx;
  std::vector<std::pair<double, double>> cpts;
  for (int k = 0; k <= 200; ++k) {
    const double xt = x0 + (x1 - x0) * k / 200.0;
    const double xv = p.log_x ? std::pow(10.0, xt) : xt;
    const double yv = p.curve(xv);
    if (!std::isfinite(yv) || (p.log_y && !(yv > 0))) continue;
    y0 = std::min(y0, ty(yv));
    y1 = std::max(y1, ty(yv));
    cpts.emplace_back(xt, ty(yv));
  }
  const double my = y1 > y0 ? 0.06 * (y1 - y0) : 0.1;
  y0 -= my;
  y1 += my;
  auto px = [&](double t) { return ox + L + (t - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double t) { return oy + H - B - (t - y0) / (y1 - y0) * (H - T - B); };
  cv.stroke_polyline({{ox + L, oy + T}, {ox + L, oy + H - B}, {ox + W - R, oy + H - B}}, {0, 0, 0}, 1.2);
  for (int k = 0; k <= 4; ++k) {
    const double fx = x0 + (x1 - x0) * k / 4, fy = y0 + (y1 - y0) * k / 4;
    const double sx = px(fx), sy = py(fy);
    cv.stroke_polyline({{sx, oy + H - B}, {sx, oy + H - B + 5}}, {0, 0, 0});
    cv.text(sx - 14, oy + H - B + 18, fmt(p.log_x ? std::pow(10, fx) : fx, "%.3g"), 10);
    cv.stroke_polyline({{ox + L - 5, sy}, {ox + L, sy}}, {0, 0, 0});
    cv.text(ox + 6, sy + 4, fmt(p.log_y ? std::pow(10, fy) : fy, "%.3g"), 10);
  }
  cv.text(ox + L + (W - L - R) / 2 - 20, oy + H - 10, p.log_x ? "I (log)" : "I", 12);
  cv.text(ox + 6, oy + T - 8, p.ylabel + (p.log_y ? " (log)" : ""), 12);
  cv.text(ox + 10, oy + 15, p.title, 11);
  if (std::isfinite(p.mark_x) && tx(p.mark_x) > x0 && tx(p.mark_x) < x1)
    cv.stroke_polyline({{px(tx(p.mark_x)), oy + T}, {px(tx(p.mark_x)), oy + H - B}}, {0.6, 0.6, 0.6}, 1.0);
  std::vector<std::pair<double, double>> line;
  for (const auto& [a, b] : cpts) line.emplace_back(px(a), py(b));
  cv.stroke_polyline(line, {0.80, 0.15, 0.15}, 2.0);
  const Rgb blue{0.13, 0.35, 0.75};
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double cx = px(tx(p.x[i])), cy = py(ty(p.y[i]));
    if (!p.ye.empty() && std::isfinite(p.ye[i])) {
      const double lo = p.y[i] - p.ye[i];
      const double ylo = p.log_y && !(lo > 0) ? y0 : ty(lo);
      cv.stroke_polyline({{cx, py(ylo)}, {cx, py(ty(p.y[i] + p.ye[i]))}}, blue, 1.2);
      cv.stroke_polyline({{cx - 3, py(ylo)}, {cx + 3, py(ylo)}}, blue, 1.2);
      cv.stroke_polyline({{cx - 3, py(ty(p.y[i] + p.ye[i]))}, {cx + 3, py(ty(p.y[i] + p.ye[i]))}}, blue, 1.2);
    }
    if (!p.xe.empty() && std::isfinite(p.xe[i]) && p.x[i] - p.xe[i] > 0)
      cv.stroke_polyline({{px(tx(p.x[i] - p.xe[i])), cy}, {px(tx(p.x[i] + p.xe[i])), cy}}, blue, 1.0);
    cv.circle(cx, cy, 3.5, blue, 1.6);
  }
}

std::string param_line(const FitResult& f) {
  std::string s;
  for (const auto& p : f.params) {
    if (!p.fitted) continue;
    s += (s.empty() ? "" : ", ") + p.name + " = " + fmt(p.value, "%.4g") + " +- " + fmt(p.se, "%.2g");
  }
  return s;
}

void save_plot(const std::string& path, const std::vector<FitResult>& fits) {
  const int n = static_cast<int>(fits.size());
  const int cols = n > 1 ? 2 : 1, rows = (n + 1) / 2;
  const double PW = 520, PH = 360;
  Canvas cv(static_cast<int>(cols * PW), static_cast<int>(rows * PH));
  for (int k = 0; k < n; ++k) {
    const FitResult& f = fits[k];
    Panel p;
    p.x = f.I;
    p.y = f.y;
    p.ye = f.y_err;
    p.xe = f.I_err;
    p.curve = f.curve;
    p.title = f.function + ": " + param_line(f) + (f.weighted ? ", chi2_red " : ", res. var. ") +
              fmt(f.reduced_chi2, "%.3g");
    if (f.function == "z") {
      p.ylabel = "z";
      p.log_y = true;
      p.mark_x = f.value("I_c");
    } else if (f.function == "phi") {
      p.ylabel = "phi";
      p.log_x = false;
    } else if (f.function == "T") {
      p.ylabel = "T_bar = T/(d gd)^2";
      p.log_y = true;
    } else {
      p.ylabel = "V = |w_s| beta sqrt(rho) / (sqrt(g d) (rho-1))";
      p.log_y = true;
    }
    draw_panel(cv, (k % cols) * PW, (k / cols) * PH, PW, PH, p);
  }
  cv.save(path);
}

// --- command ---------------------------------------------------------------------------------

// The measured states, from --csv or --dem; `source` names them for messages.
RheologyData read_data(std::string& source) {
  if (!opt.csv.empty()) {
    source = opt.csv;
    return read_rheology_csv(opt.csv);
  }
  if (opt.z_series != "z" && opt.z_series != "z_nonrattler")
    throw InputError("--dem-z: '" + opt.z_series + "', expected z or z_nonrattler");
  DemReadOptions ro;
  ro.z_series = opt.z_series;
  RheologyData data = read_shear_cell_hdf5(opt.dem, ro);
  for (const auto& f : opt.dem) source += (source.empty() ? "" : " ") + f;
  return data;
}

// Which functions: --fit, or every one the data measured.
std::set<std::string> wanted_functions(const RheologyData& data, const std::string& source) {
  auto has = [&](double RheologyPoint::*m) {
    return std::any_of(data.points.begin(), data.points.end(), [&](const RheologyPoint& p) { return std::isfinite(p.*m); });
  };
  const std::map<std::string, double RheologyPoint::*> column = {
      {"z", &RheologyPoint::z}, {"phi", &RheologyPoint::phi}, {"T", &RheologyPoint::T_bar}, {"k", &RheologyPoint::w_s}};
  std::set<std::string> wanted;
  if (opt.fit.empty()) {
    for (const auto& f : kFunctions)
      if (has(column.at(f))) wanted.insert(f);
    if (wanted.empty()) throw InputError(source + ": no column to fit (z, phi, T_bar or w_s)");
    return wanted;
  }
  std::stringstream ss(opt.fit);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!column.count(item)) throw InputError("--fit: unknown function '" + item + "'; expected z, phi, T, k");
    if (!has(column.at(item)))
      throw InputError("--fit " + item + ": " + source + " has no " +
                       (item == "T" ? "T_bar" : item == "k" ? "w_s" : item) + " values");
    wanted.insert(item);
  }
  return wanted;
}

std::vector<FitResult> run_fits(const RheologyData& data, const std::set<std::string>& wanted, const ParamValues& fixed) {
  FitOptions fo;
  fo.fixed = fixed;
  fo.fit_I_c = opt.fit_I_c;
  fo.absolute_sigma = opt.absolute;
  fo.use_I_errors = opt.I_errors;
  std::vector<FitResult> fits;
  if (wanted.count("z")) fits.push_back(fit_coordination(data, fo));
  if (wanted.count("phi")) fits.push_back(fit_packing(data, fo));
  if (wanted.count("T")) fits.push_back(fit_temperature(data, fo));
  if (wanted.count("k")) {
    const FitResult* z_fit = wanted.count("z") ? &fits.front() : nullptr;
    FitResult k = fit_density_prefactor(data, merged_rheology(fits, fixed), fo, z_fit);
    fits.push_back(std::move(k));
  }
  return fits;
}

void print_summary(const RheologyData& data, const std::string& source, const std::vector<FitResult>& fits,
                   const std::string& toml, const std::string& written) {
  std::cout << "segflow fit: " << data.points.size() << " points from " << source << "\n";
  for (const auto& f : fits) {
    std::cout << "  " << f.function << ": " << f.equation << "\n    " << param_line(f) << "  (" << f.n_points
              << " points, " << (f.weighted ? "reduced chi2 " : "unweighted, residual variance ")
              << fmt(f.reduced_chi2, "%.3g") << ")\n";
  }
  std::cout << "\n" << toml << "\nwrote " << written << "\n";
}

int fit_command() {
  if (opt.csv.empty() == opt.dem.empty()) throw InputError("segflow fit: give --csv FILE or --dem FILE..., not both");
  const ParamValues fixed = parse_sets();
  std::string source;
  const RheologyData data = read_data(source);
  const std::set<std::string> wanted = wanted_functions(data, source);
  const std::vector<FitResult> fits = run_fits(data, wanted, fixed);

  std::vector<std::string> warnings = data.warnings;
  for (const auto& f : fits) warnings.insert(warnings.end(), f.warnings.begin(), f.warnings.end());
  if (!wanted.count("z") && wanted.count("k"))
    warnings.push_back("k fit: z(I) is not fitted here; it uses the [rheology] defaults and --set values");
  const std::string toml = "# segflow fit of " + source + "\n" + fit_toml(fits, fixed, warnings);

  nlohmann::json j;
  j["source"] = source;
  j["points"] = data.points.size();
  j["se_convention"] = opt.absolute ? "from the given errors (absolute)"
                                    : "scaled by sqrt(reduced chi2) (unweighted fits: residual variance)";
  for (const auto& f : fits) j["fits"][f.function] = fit_json(f);
  const ParamValues all = merged_rheology(fits, fixed);
  for (const auto& s : rheology_param_specs()) j["rheology"][s.name] = all[s.name];
  j["toml"] = toml;
  j["warnings"] = warnings;

  const std::string toml_path = opt.out + ".toml", json_path = opt.out + ".json", png_path = opt.out + ".png";
  j["files"] = {{"toml", toml_path}, {"json", json_path}};
  if (!opt.no_plot) j["files"]["png"] = png_path;
  write_atomically(toml_path, toml);
  write_atomically(json_path, j.dump(2) + "\n");
  if (!opt.no_plot) save_plot(png_path, fits);

  if (opt.json) std::cout << j.dump(2) << "\n";
  else print_summary(data, source, fits, toml, toml_path + ", " + json_path + (opt.no_plot ? "" : ", " + png_path));
  for (const auto& w : warnings) std::cerr << "segflow fit: warning: " << w << "\n";
  return 0;
}

const Commands::Registration reg(
    {"fit", "fit the [rheology] functions z(I), phi(I), T_bar(I) (and rheology-density k) to CSV or DEM data",
     [](CLI::App& sub) -> std::function<int()> {
       sub.footer(
           "Fits (weighted least squares; SEs from the covariance, scaled by sqrt(reduced chi2)):\n"
           "  z    z = z_c (I/I_c)^-a, a = a_low (I <= I_c), a_high (I > I_c); continuous at I_c.\n"
           "       I_c is held at its [rheology] value (0.5, the thesis break) unless --fit-Ic.\n"
           "  phi  phi = phi_max - b I\n"
           "  T    T_bar = T/(d gamma_dot)^2 = T0 I^-n_T\n"
           "  k    |w_s| = sqrt(g_n d) z(I) I (rho-1)/(k beta sqrt(rho)) (Eq. 4-9), z(I) from the z fit\n"
           "       (or [rheology] defaults / --set), beta fixed (default 1): only k beta is determined.\n"
           "CSV: a header row naming columns I, I_err, phi, phi_err, z, z_err, T_bar, T_bar_err, w_s, w_s_err,\n"
           "  d (m), rho_ratio (rho_heavy/rho_light), g_n (m/s^2, default 9.81); '#' lines are comments; an\n"
           "  empty field or nan = not measured; a fit without error column is unweighted.\n"
           "DEM: `segflow dem` shear-cell outputs, one steady state (one I) per file.\n"
           "Writes PREFIX.toml (ready-to-paste [rheology] table), PREFIX.json and PREFIX.png.\n"
           "Example: segflow fit --dem run1.h5 run2.h5 run3.h5 --fit z,phi,T --out validation/fit/dem");
       auto* csv = sub.add_option("--csv", opt.csv, "CSV file of measured states");
       auto* dem = sub.add_option("--dem", opt.dem, "HDF5 outputs of `segflow dem` shear-cell runs")->take_all();
       csv->excludes(dem);
       sub.add_option("--fit", opt.fit, "comma list of z, phi, T, k (default: all the data measured)");
       sub.add_option("--out", opt.out, "prefix of the output files (default: segflow_fit)");
       sub.add_option("--set", opt.sets, "hold a parameter fixed: NAME=VALUE ([rheology] names, beta, k)")
           ->take_all();
       sub.add_flag("--fit-Ic", opt.fit_I_c, "fit the break I_c of z(I) too (needs >= 2 points on each side)");
       sub.add_flag("--absolute-errors", opt.absolute,
                    "SEs from the stated errors alone, not scaled by sqrt(reduced chi2)");
       sub.add_flag("--with-I-errors", opt.I_errors,
                    "count the errors on I too (effective variance sigma^2 = sigma_y^2 + (f' sigma_I)^2)");
       sub.add_option("--dem-z", opt.z_series, "DEM coordination series: z (rattlers included) or z_nonrattler");
       sub.add_flag("--no-plot", opt.no_plot, "do not write PREFIX.png");
       sub.add_flag("--json", opt.json, "print the JSON summary on stdout");
       return fit_command;
     }});

}  // namespace
}  // namespace segflow::cli
