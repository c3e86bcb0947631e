// The measured states from `segflow dem` shear-cell outputs: read_shear_cell_hdf5 (rheology_fit.hpp).
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/case.hpp"
#include "models/rheology_fit_internal.hpp"

namespace segflow {

using namespace rheology_fit_detail;

namespace {

// Silences the HDF5 error stack for the reader's lifetime: every failure becomes an InputError.
struct QuietHdf5 {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

struct Hdf5Reader {
  std::string path;
  hid_t file = -1;
  explicit Hdf5Reader(const std::string& p) : path(p) {
    if (!std::filesystem::exists(p)) throw InputError(p + ": no such file");
    if (H5Fis_hdf5(p.c_str()) <= 0) throw InputError(p + ": not an HDF5 file (expected a `segflow dem` output)");
    file = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) throw InputError(p + ": cannot open the HDF5 file");
  }
  ~Hdf5Reader() {
    if (file >= 0) H5Fclose(file);
  }
  bool exists(const std::string& obj) const {
    // Every level must exist before H5Lexists may be asked about the next.
    std::string cur;
    std::stringstream ss(obj);
    std::string part;
    while (std::getline(ss, part, '/')) {
      if (part.empty()) continue;
      cur += "/" + part;
      if (H5Lexists(file, cur.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
  }
  void require(const std::string& obj, const std::string& what) const {
    if (!exists(obj)) throw InputError(path + ": dataset " + obj + " is missing (expected " + what + ")");
  }
  double attr(const std::string& obj, const std::string& name) const {
    if (H5Aexists_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
      throw InputError(path + ": " + obj + " has no attribute '" + name + "' (expected a number)");
    const hid_t a = H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    double v = kNaN;
    const herr_t e = H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
    if (e < 0) throw InputError(path + ": attribute '" + name + "' of " + obj + " is not a number");
    return v;
  }
  std::string string_attr(const std::string& obj, const std::string& name) const {
    if (H5Aexists_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
      throw InputError(path + ": " + obj + " has no attribute '" + name + "' (expected a string)");
    const hid_t a = H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    const hid_t type = H5Aget_type(a);
    std::string out;
    bool ok = H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type);
    if (ok) {
      out.resize(H5Tget_size(type));
      ok = H5Aread(a, type, out.data()) >= 0;
      out.resize(std::strlen(out.c_str()));
    }
    H5Tclose(type);
    H5Aclose(a);
    if (!ok) throw InputError(path + ": attribute '" + name + "' of " + obj + " is not a fixed-length string");
    return out;
  }
};

double case_real(const RawCase& raw, const std::string& key, const std::string& file, bool required,
                 double fallback = kNaN) {
  auto it = raw.entries().find(key);
  if (it == raw.entries().end()) {
    if (required) throw InputError(file + ": the stored case (attribute 'case' of /) has no key " + key);
    return fallback;
  }
  if (const double* d = std::get_if<double>(&it->second.value)) return *d;
  if (const long* l = std::get_if<long>(&it->second.value)) return static_cast<double>(*l);
  throw InputError(file + ": stored case key " + key + " is not a number");
}

// Size intruders of the bulk's density: the fixed-window slope (unbiased when diffusion dominates;
// validation/fit/size_intruder_check.md §2), else the in-core-track one. Under modified gravity
// they feel their weight, so even r = 1 sinks: such runs measure weight, not size, and stay out.
void read_size_velocity(const Hdf5Reader& h, const RawCase& raw, const std::string& path, double d_ratio,
                        RheologyPoint& p, std::vector<std::string>& warnings) {
  auto g = raw.entries().find("shear.gravity");
  const bool full = g != raw.entries().end() && std::holds_alternative<std::string>(g->second.value) &&
                    std::get<std::string>(g->second.value) == "full";
  if (!full) {
    warnings.push_back(path + ": size intruders under modified gravity feel their weight (r = 1 sinks too): the run "
                              "stays out of the size fit; use shear.gravity = \"full\"");
    return;
  }
  for (const char* obj : {"/shear_cell/intruders/window_slopes", "/shear_cell/intruders/slopes"}) {
    if (!h.exists(obj)) continue;
    const double ws = h.attr(obj, "mean"), se = h.attr(obj, "se");
    if (!std::isfinite(ws) || !std::isfinite(se) || !(se > 0)) continue;
    p.w_size = -ws;  // > 0 when the small ones sink
    p.w_size_err = se;
    p.size_ratio = d_ratio;
    return;
  }
  warnings.push_back(path + ": no size-intruder velocity with an error: the point stays out of the size fit");
}

struct Stat {
  double mean, se;
};

// The steady-window mean and standard error of one series, both required to be usable.
Stat steady_stat(const Hdf5Reader& h, const std::string& path, const std::string& name) {
  const std::string obj = "/shear_cell/series/" + name;
  h.require(obj, "the time series '" + name + "' of the shear-cell scene");
  Stat s{h.attr(obj, "steady_mean"), h.attr(obj, "steady_se")};
  if (!std::isfinite(s.mean))
    throw InputError(path + ": " + obj + " steady_mean is not finite (no steady window: run longer)");
  if (!std::isfinite(s.se) || !(s.se > 0))
    throw InputError(path + ": " + obj + " steady_se = " + num(s.se) +
                     " (expected > 0; too few samples in the steady window for batch means: run longer)");
  return s;
}

bool string_key_is(const RawCase& raw, const std::string& key, const std::string& value) {
  auto it = raw.entries().find(key);
  return it != raw.entries().end() && std::holds_alternative<std::string>(it->second.value) &&
         std::get<std::string>(it->second.value) == value;
}

// Constant pressure: a core pressure far from the set one means the lid lost contact (the bed
// dilated): not the steady confined flow the rheology describes.
// (Under full gravity the core also carries the bed's weight, so there the check does not apply.)
void check_confinement(const RawCase& raw, const std::string& path, double P_core, RheologyPoint& p,
                       std::vector<std::string>& warnings) {
  if (string_key_is(raw, "shear.gravity", "full") || !string_key_is(raw, "shear.boundary", "pressure")) return;
  const double P_set = case_real(raw, "shear.pressure", path, false);
  const bool far = std::isfinite(P_set) && std::abs(P_core - P_set) > 0.1 * P_set;
  if (far)
    warnings.push_back(path + ": core pressure " + num(P_core) + " Pa is more than 10 % from the set " + num(P_set) +
                       " Pa: not a confined steady flow (consider leaving this run out)");
  p.confined = !far;
}

// Density intruders of the bulk's size: the in-core-track slope, for the k fit.
void read_density_velocity(const Hdf5Reader& h, const std::string& path, double rho_intr, double rho_bulk,
                           RheologyPoint& p, std::vector<std::string>& warnings) {
  const std::string slopes = "/shear_cell/intruders/slopes";
  const double ws = h.attr(slopes, "mean"), se = h.attr(slopes, "se");
  if (std::isfinite(ws) && std::isfinite(se) && se > 0) {
    p.w_s = std::abs(ws);
    p.w_s_err = se;
    const bool sinks = rho_intr > rho_bulk;
    if ((ws < 0) != sinks)
      warnings.push_back(path + ": the intruders " + (ws < 0 ? "sank" : "rose") + " although they are " +
                         (sinks ? "heavier" : "lighter") + " than the bulk");
  } else {
    warnings.push_back(path + ": no intruder velocity with an error (" + slopes +
                       " mean/se not finite): the point stays out of the k fit");
  }
}

// One output file: its steady-window state and, where the intruders allow, their velocity.
RheologyPoint read_point(const std::string& path, const DemReadOptions& opt, std::vector<std::string>& warnings) {
  const Hdf5Reader h(path);
  const std::string scene = h.string_attr("/", "scene");
  if (scene != "shear_cell")
    throw InputError(path + ": attribute 'scene' of / is '" + scene + "', expected 'shear_cell' (a `segflow dem` "
                            "shear-cell output)");
  const RawCase raw = RawCase::from_string(h.string_attr("/", "case"), path + " (stored case)");
  const double d = case_real(raw, "particle.d", path, true);
  const double rho_bulk = case_real(raw, "material.rho", path, true);
  const double rho_intr = case_real(raw, "intruder.rho", path, false, rho_bulk);
  const double d_ratio = case_real(raw, "intruder.d_ratio", path, false, 1.0);
  const double g = case_real(raw, "shear.g", path, false, kDefaultG);
  const double n_intr = case_real(raw, "intruder.count", path, false, 0.0);
  const Stat phi = steady_stat(h, path, "phi"), z = steady_stat(h, path, opt.z_series),
             T = steady_stat(h, path, "temperature"), gd = steady_stat(h, path, "shear_rate"),
             P = steady_stat(h, path, "pressure_core");
  if (!(gd.mean > 0) || !(P.mean > 0))
    throw InputError(path + ": steady shear rate " + num(gd.mean) + " 1/s and core pressure " + num(P.mean) +
                     " Pa must both be > 0 to form I");
  RheologyPoint p;
  check_confinement(raw, path, P.mean, p, warnings);
  p.source = path;
  // As the scene's JSON: ratios of window means (less biased than means of noisy ratios).
  p.I = gd.mean * d * std::sqrt(rho_bulk / P.mean);
  p.I_err = p.I * std::hypot(gd.se / gd.mean, 0.5 * P.se / P.mean);
  p.phi = phi.mean;
  p.phi_err = phi.se;
  p.z = z.mean;
  p.z_err = z.se;
  const double scale = std::pow(d * gd.mean, 2);
  p.T_bar = T.mean / scale;
  p.T_bar_err = p.T_bar * std::hypot(T.se / T.mean, 2.0 * gd.se / gd.mean);
  p.d = d;
  p.g_n = g;
  p.rho_ratio = rho_intr / rho_bulk;
  if (n_intr > 0 && rho_intr != rho_bulk && d_ratio == 1.0 && h.exists("/shear_cell/intruders/slopes")) {
    read_density_velocity(h, path, rho_intr, rho_bulk, p, warnings);
  } else if (n_intr > 0 && rho_intr == rho_bulk && d_ratio <= 1.0) {
    read_size_velocity(h, raw, path, d_ratio, p, warnings);
  } else if (n_intr > 0 && d_ratio != 1.0) {
    warnings.push_back(path + ": intruders differ in size and density (d_ratio = " + num(d_ratio) +
                       "): their velocity stays out of the k and size fits");
  }
  return p;
}

}  // namespace

RheologyData read_shear_cell_hdf5(const std::vector<std::string>& paths, const DemReadOptions& opt) {
  const QuietHdf5 quiet;
  RheologyData data;
  for (const auto& path : paths) data.points.push_back(read_point(path, opt, data.warnings));
  return data;
}

}  // namespace segflow
