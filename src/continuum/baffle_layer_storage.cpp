// The flowing layer with storage: see baffle_layer_storage.hpp and validation/baffle/STORAGE.md.
#include "continuum/baffle_layer_storage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/segment_scan.hpp"
#include "io/json_number.hpp"

namespace segflow {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kPlateSamples = 400;  // as the DEM scene's cut and the quasi-steady kinematics
constexpr double kLinearBelow = 0.04;  // G = sqrt(u) above u = 0.04 (G = 0.2), linear below: a finite diffusivity
constexpr double kSafety = 0.45;       // of the forward-Euler limit dt (c/dx + 2 D/dx^2) <= 1

// Least-squares line through (x, y): slope and intercept.
std::pair<double, double> line_fit(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {b, (sy - b * sx) / n};
}

}  // namespace

LayerStorageModel::LayerStorageModel(const LayerStorageSpec& spec) : spec_(spec) {
  if (spec_.cells < 8) throw std::invalid_argument("layer storage: cells must be >= 8");
  if (!(spec_.omega > 0.0) || !(spec_.shear_rate > 0.0))
    throw std::invalid_argument("layer storage: omega and the shear rate must be > 0");
  if (!(spec_.theta > spec_.theta_s)) throw std::invalid_argument("layer storage: the dynamic angle must exceed the static one");
  if (!(spec_.baffle.length >= 0.0 && spec_.baffle.length <= spec_.sec.R))
    throw std::invalid_argument("layer storage: baffle length must lie in [0, R]");
  const double L = spec_.sec.L, w = spec_.omega, g = spec_.shear_rate;
  const auto N = static_cast<std::size_t>(spec_.cells);
  delta0_ = L * std::sqrt(w / g);
  sin_excess_ = std::sin(spec_.theta - spec_.theta_s);
  xf_.resize(N + 1);
  // x_{N-i} = -x_i exactly, so the cells' exchanges sum to zero to round-off.
  for (std::size_t i = 0; i <= N; ++i) xf_[i] = L * (2.0 * static_cast<double>(i) - static_cast<double>(N)) / static_cast<double>(N);
  xc_.resize(N);
  dx_.resize(N);
  dss_.resize(N);
  exch_.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    xc_[i] = 0.5 * (xf_[i] + xf_[i + 1]);
    dx_[i] = xf_[i + 1] - xf_[i];
    exch_[i] = -0.5 * w * (xf_[i + 1] * xf_[i + 1] - xf_[i] * xf_[i]);
    // Steady upwind state: the cell's depth carries q = omega (L^2 - x^2)/2 of its downstream face.
    const double q = 0.5 * w * (L * L - xf_[i + 1] * xf_[i + 1]);
    dss_[i] = std::sqrt(std::max(0.0, 2.0 * q / g));
  }
  dss_max_ = *std::max_element(dss_.begin(), dss_.end());
}

double LayerStorageModel::volume(const std::vector<double>& d) const {
  long double v = 0.0L;
  for (std::size_t i = 0; i < d.size(); ++i) v += static_cast<long double>(d[i]) * dx_[i];
  return static_cast<double>(v);
}

double LayerStorageModel::slope_factor(double s_x) const {
  const double u = std::sin(spec_.theta - std::atan(s_x) - spec_.theta_s) / sin_excess_;
  if (u <= 0.0) return 0.0;
  return u < kLinearBelow ? u / std::sqrt(kLinearBelow) : std::sqrt(u);
}

double LayerStorageModel::slope_factor_derivative(double s_x) const {
  const double a = spec_.theta - std::atan(s_x) - spec_.theta_s, u = std::sin(a) / sin_excess_;
  if (u <= 0.0) return 0.0;
  const double dG_du = u < kLinearBelow ? 1.0 / std::sqrt(kLinearBelow) : 0.5 / std::sqrt(u);
  return dG_du * std::abs(std::cos(a)) / sin_excess_ / (1.0 + s_x * s_x);
}

double LayerStorageModel::interp(const std::vector<double>& v, double x) const {
  const std::size_t N = xc_.size();
  if (x <= xc_[0]) return v[0];
  if (x >= xc_[N - 1]) return v[N - 1];
  const auto i = std::min(N - 2, static_cast<std::size_t>((x - xc_[0]) / dx_[0]));
  const double a = (x - xc_[i]) / (xc_[i + 1] - xc_[i]);
  return v[i] + a * (v[i + 1] - v[i]);
}

double LayerStorageModel::plate_capacity(double t) const {
  const double l = spec_.baffle.length;
  if (!(l > 0.0)) return 0.0;
  const double beta = baffle_angle(spec_.baffle, t);
  const PlatePoint r = baffle_point(spec_.sec, spec_.baffle, beta, spec_.sec.R);
  if (!(r.x < 0.0)) return 0.0;  // the bucket (plate + wall) opens upwards only on the rising side
  const PlatePoint p = baffle_point(spec_.sec, spec_.baffle, beta, spec_.sec.R - l);
  // Gravity in the surface frame is (sin theta, -cos theta): the plate's descent towards its tip.
  const double down = ((p.x - r.x) * std::sin(spec_.theta) - (p.y - r.y) * std::cos(spec_.theta)) / l;
  const double a = std::asin(std::clamp(down, -1.0, 1.0));
  if (!(a < spec_.theta_s)) return 0.0;
  return 0.5 * l * l * std::tan(std::min(spec_.theta_s - a, 0.25 * M_PI));
}

double LayerStorageModel::measured_angle(double t, const std::vector<double>& d, double load) const {
  const double L = spec_.sec.L, h = spec_.sec.h, sn = std::sin(spec_.theta), cs = std::cos(spec_.theta);
  const double width = spec_.column_width > 0.0 ? spec_.column_width : (spec_.plate_thickness > 0.0 ? spec_.plate_thickness : 0.1 * L);
  const double span = 0.6 * L;
  const int ncol = std::max(3, static_cast<int>(std::floor(2.0 * span / width)));
  const double w = 2.0 * span / ncol;
  std::vector<double> s(d.size()), X(ncol), Y(ncol);
  for (std::size_t i = 0; i < d.size(); ++i) s[i] = d[i] - dss_[i];
  // Surface frame (x, y) -> laboratory: X = h sin - x cos - y sin, Y = -h cos - x sin + y cos (the DEM's
  // frame: axis at the origin, the surface rising to +X).
  for (int k = 0; k < ncol; ++k) {
    X[k] = -span + (k + 0.5) * w;
    double x = (h * sn - X[k]) / cs;
    for (int it = 0; it < 60; ++it) {  // a contraction by |s_x| tan(theta)
      const double x1 = (h * sn - interp(s, x) * sn - X[k]) / cs;
      const bool done = std::abs(x1 - x) < 1e-13 * L;
      x = x1;
      if (done) break;
    }
    Y[k] = -h * cs - x * sn + interp(s, x) * cs;
  }
  const double l = spec_.baffle.length;
  if (l > 0.0 && (spec_.plate_thickness > 0.0 || load > 0.0)) {
    const double beta = baffle_angle(spec_.baffle, t);
    const PlatePoint r = baffle_point(spec_.sec, spec_.baffle, beta, spec_.sec.R);
    const PlatePoint p = baffle_point(spec_.sec, spec_.baffle, beta, spec_.sec.R - l);
    const double solid = spec_.plate_thickness * l / kPlateSamples / w, carried = load / kPlateSamples / w;
    for (int m = 0; m < kPlateSamples; ++m) {
      const double a = (m + 0.5) / kPlateSamples, x = r.x + a * (p.x - r.x), y = r.y + a * (p.y - r.y);
      const int k = static_cast<int>(std::floor((h * sn - x * cs - y * sn + span) / w));
      if (k < 0 || k >= ncol) continue;
      // Beyond the chord's ends the drum holds bed below the chord's level only.
      const bool submerged = std::abs(x) < L ? y < interp(s, x) : y < 0.0;
      if (submerged) Y[k] -= solid;
      Y[k] += carried;
    }
  }
  return std::atan(line_fit(X, Y).first) * 180.0 / M_PI;
}

StorageObstruction LayerStorageModel::obstruction(double t, const std::vector<double>& d) const {
  StorageObstruction o;
  if (spec_.baffle.length <= 0.0) return o;
  const double beta = baffle_angle(spec_.baffle, t), R = spec_.sec.R, L = spec_.sec.L;
  const PlatePoint r = baffle_point(spec_.sec, spec_.baffle, beta, R);
  const PlatePoint p = baffle_point(spec_.sec, spec_.baffle, beta, R - spec_.baffle.length);
  const double half = 0.5 * spec_.plate_thickness;
  // Nothing to scan when the plate lies wholly below the deepest bottom or above the highest surface.
  double s_max = -INFINITY;
  for (std::size_t i = 0; i < d.size(); ++i) s_max = std::max(s_max, d[i] - dss_[i]);
  if (std::max(r.y, p.y) + half <= -dss_max_ || std::min(r.y, p.y) - half >= s_max) return o;
  if ((r.x >= L && p.x >= L) || (r.x <= -L && p.x <= -L)) return o;
  // The layer at x: bottom -d_ss, surface -d_ss + d (the current one, so a fuller layer upstream
  // of a weir lowers its crest's share); the plate's points classified against it.
  bool below = false, above = false;
  double z_lo = INFINITY, z_hi = -INFINITY;
  const SegmentBandScan in = scan_segment(r.x, r.y, p.x, p.y, kPlateSamples, [&](double x, double y) {
    if (!(std::abs(x) < L)) return false;
    const double b = -interp(dss_, x), depth = interp(d, x);
    if (!(depth > 0.0)) return false;
    const double lo = y - half, hi = y + half;  // the plate's solid extent at this point
    if (lo <= b) below = true;
    if (hi >= b + depth) above = true;
    if (hi <= b || lo >= b + depth) return false;
    z_lo = std::min(z_lo, (lo - b) / depth);
    z_hi = std::max(z_hi, (hi - b) / depth);
    return true;
  });
  if (in.n == 0) return o;
  o.present = true;
  o.x = in.x_sum / in.n;
  o.pos = std::clamp((o.x - xf_[0]) / dx_[0], 1.0, static_cast<double>(xc_.size() - 1));
  o.face = static_cast<std::size_t>(std::lround(o.pos));
  o.full = below && above;
  o.open_lo = below ? 0.0 : std::max(0.0, z_lo);
  o.open_hi = above ? 0.0 : std::max(0.0, 1.0 - z_hi);
  return o;
}

void LayerStorageModel::fluxes(double t, const std::vector<double>& d, std::vector<double>& q) const {
  face_fluxes(d, obstruction(t, d), q);
}

void LayerStorageModel::face_fluxes(const std::vector<double>& d, const StorageObstruction& o, std::vector<double>& q) const {
  const std::size_t N = xc_.size();
  const double g = spec_.shear_rate;
  q.assign(N + 1, 0.0);
  for (std::size_t k = 1; k < N; ++k) {
    const double up = std::max(d[k - 1], 0.0);
    if (up == 0.0) continue;
    const double s_x = ((d[k] - dss_[k]) - (d[k - 1] - dss_[k - 1])) / (xc_[k] - xc_[k - 1]);
    q[k] = 0.5 * g * up * up * slope_factor(s_x);
  }
  if (!o.present) return;
  // The nearest face (within half a cell) takes the whole obstruction and the next one a share
  // ramping from 1 to 0 over the next half cell: continuous in time as the plate moves along,
  // and never a leak through a wall.
  const double F = o.open_lo * o.open_lo + o.open_hi * o.open_hi;
  const auto k0 = static_cast<std::size_t>(std::floor(o.pos));
  for (std::size_t k = k0; k <= k0 + 1; ++k) {
    if (k < 1 || k > N - 1) continue;
    const double w = std::clamp(2.0 - 2.0 * std::abs(o.pos - static_cast<double>(k)), 0.0, 1.0);
    q[k] *= 1.0 - w * (1.0 - F);
  }
}

void LayerStorageModel::rates(double t, const std::vector<double>& d, std::vector<double>& r) const {
  std::vector<double> q;
  fluxes(t, d, q);
  divergence(q, r);
}

void LayerStorageModel::divergence(const std::vector<double>& q, std::vector<double>& r) const {
  r.resize(xc_.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = (q[i] - q[i + 1] + exch_[i]) / dx_[i];
}

double LayerStorageModel::stable_step(const std::vector<double>& d) const {
  // Upwind speed dq/dd_up and diffusivity (gamma_dot d^2/2) |dG/ds_x| of every face, at their largest.
  double c = 0.0, D = 0.0;
  for (std::size_t k = 1; k < xc_.size(); ++k) {
    const double up = std::max(d[k - 1], 0.0);
    const double s_x = ((d[k] - dss_[k]) - (d[k - 1] - dss_[k - 1])) / (xc_[k] - xc_[k - 1]);
    c = std::max(c, spec_.shear_rate * up * slope_factor(s_x));
    D = std::max(D, 0.5 * spec_.shear_rate * up * up * slope_factor_derivative(s_x));
  }
  const double h = dx_[0];
  const double rate = c / h + 2.0 * D / (h * h);
  return rate > 0.0 ? kSafety / rate : 0.01 * 2.0 * M_PI / spec_.omega;
}

// Time sums of one period, per phase bin.
struct LayerStorageModel::PhaseSums {
  std::vector<std::vector<double>> depth, flux;
  std::vector<double> dur, mid, full, plate_x, plate_t, angle, angle_flat, load;
  double load_max = 0.0, captured = 0.0, released = 0.0;
  PhaseSums(std::size_t bins, std::size_t n)
      : depth(bins, std::vector<double>(n, 0.0)), flux(bins, std::vector<double>(n, 0.0)), dur(bins, 0.0), mid(bins, 0.0),
        full(bins, 0.0), plate_x(bins, 0.0), plate_t(bins, 0.0), angle(bins, 0.0), angle_flat(bins, 0.0), load(bins, 0.0) {}
};

// The plate's load, between steps (operator split; the layer volume plus the load is unchanged to
// round-off): when the upstream wall of the last step has opened, the cells upstream of its face give
// up their rise over the steady depth, in proportion, up to the room left on the plate; whatever the
// load exceeds the plate's capacity now spills into the cell under the tip. True if d changed.
bool LayerStorageModel::load_step(double t, const StorageObstruction& o, bool wall_up, std::size_t wall_face,
                                  std::vector<double>& d, double& load, PhaseSums& sums) const {
  const double C = plate_capacity(t);
  bool changed = false;
  if (wall_up && !o.full && C > load) {
    double excess = 0.0;
    for (std::size_t i = 0; i < wall_face; ++i) excess += std::max(0.0, d[i] - dss_[i]) * dx_[i];
    if (excess > 0.0) {
      const double take = std::min(excess, C - load), share = take / excess;
      double taken = 0.0;
      for (std::size_t i = 0; i < wall_face; ++i) {
        const double dv = share * std::max(0.0, d[i] - dss_[i]);
        d[i] -= dv;
        taken += dv * dx_[i];
      }
      load += taken;
      sums.captured += taken;
      changed = true;
    }
  }
  if (load > C) {
    const double spill = load - C;
    const PlatePoint p = baffle_point(spec_.sec, spec_.baffle, baffle_angle(spec_.baffle, t), spec_.sec.R - spec_.baffle.length);
    const auto j = static_cast<std::size_t>(std::clamp((p.x - xf_[0]) / dx_[0], 0.0, static_cast<double>(xc_.size()) - 0.5));
    d[j] += spill / dx_[j];
    load = C;
    sums.released += spill;
    changed = true;
  }
  return changed;
}

LayerStorageResult LayerStorageModel::run_periodic(const LayerStorageOptions& opt) const {
  const std::size_t N = xc_.size(), B = static_cast<std::size_t>(std::max(1L, opt.bins));
  const double T = 2.0 * M_PI / spec_.omega, L = spec_.sec.L;
  LayerStorageResult res;
  res.x = xc_;
  res.steady_depth = dss_;
  std::vector<double> d = dss_, d1(N), k1, k2, q;
  const double V0 = volume(d);
  std::size_t n_mid = 0;
  for (double x : xc_) n_mid += std::abs(x) < 0.5 * L;
  PhaseSums sums(B, N);
  double min_depth = INFINITY, load = 0.0;
  bool wall_up = false;  // the last step's plate walled the layer at the upstream end (x < 0)
  std::size_t wall_face = 0;
  for (long n = 1; n <= opt.max_periods; ++n) {
    const std::vector<double> d_start = d;
    sums = PhaseSums(B, N);
    min_depth = INFINITY;
    const double t0 = static_cast<double>(n - 1) * T, t_end = static_cast<double>(n) * T;
    for (double t = t0; t_end - t > 1e-12 * T;) {
      StorageObstruction o = obstruction(t, d);  // the plate is held over the step
      if (spec_.plate_load && load_step(t, o, wall_up, wall_face, d, load, sums)) o = obstruction(t, d);
      wall_up = o.full && o.x < 0.0;
      wall_face = o.face;
      const double dt = std::min(stable_step(d), t_end - t);
      face_fluxes(d, o, q);
      // Phase bin of the step's midpoint; left-rectangle time sums of the step's start state.
      const auto b = std::min(B - 1, static_cast<std::size_t>(baffle_angle(spec_.baffle, t + 0.5 * dt) / (2.0 * M_PI) * B));
      sums.dur[b] += dt;
      double qm = 0.0;
      for (std::size_t i = 0; i < N; ++i) {
        const double qc = 0.5 * (q[i] + q[i + 1]);
        sums.depth[b][i] += dt * d[i];
        sums.flux[b][i] += dt * qc;
        if (std::abs(xc_[i]) < 0.5 * L) qm += qc;
        min_depth = std::min(min_depth, d[i]);
      }
      sums.mid[b] += dt * qm / static_cast<double>(n_mid);
      sums.angle[b] += dt * measured_angle(t, d, load);
      sums.angle_flat[b] += dt * measured_angle(t, dss_, 0.0);
      sums.load[b] += dt * load;
      sums.load_max = std::max(sums.load_max, load);
      if (o.present) {
        sums.full[b] += o.full ? dt : 0.0;
        sums.plate_x[b] += dt * o.x;
        sums.plate_t[b] += dt;
      }
      // Heun (SSP-RK2): both stages conserve the volume, so their mean does.
      divergence(q, k1);
      for (std::size_t i = 0; i < N; ++i) d1[i] = d[i] + dt * k1[i];
      face_fluxes(d1, o, q);
      divergence(q, k2);
      for (std::size_t i = 0; i < N; ++i) d[i] += 0.5 * dt * (k1[i] + k2[i]);
      t += dt;
      ++res.steps;
      res.mass_error_max = std::max(res.mass_error_max, std::abs(volume(d) + load - V0) / V0);
    }
    double change = 0.0;
    for (std::size_t i = 0; i < N; ++i) change = std::max(change, std::abs(d[i] - d_start[i]) / delta0_);
    res.change_per_period.push_back(change);
    res.periods = n;
    if (change < opt.tol) {
      res.converged = true;
      break;
    }
  }
  summarise(sums, min_depth, res);
  res.load_end = load;
  return res;
}

void LayerStorageModel::summarise(const PhaseSums& sums, double min_depth, LayerStorageResult& res) const {
  const std::size_t B = sums.dur.size(), N = xc_.size();
  double total = 0.0, full = 0.0, mid_mean = 0.0;
  std::size_t used = 0;
  res.depth.assign(B, std::vector<double>(N, kNaN));
  res.flux = res.surface = res.depth;
  res.tilt_deg.assign(B, kNaN);
  res.measured_angle_deg.assign(B, kNaN);
  res.measured_angle_flat_deg.assign(B, kNaN);
  res.load.assign(B, kNaN);
  res.load_max = sums.load_max;
  res.load_captured = sums.captured;
  res.load_released = sums.released;
  res.mid_flux_ratio.assign(B, kNaN);
  res.full_cut.assign(B, kNaN);
  res.plate_x.assign(B, kNaN);
  for (std::size_t b = 0; b < B; ++b) {
    const double w = sums.dur[b];
    total += w;
    full += sums.full[b];
    if (!(w > 0.0)) continue;
    std::vector<double> s(N);
    for (std::size_t i = 0; i < N; ++i) {
      res.depth[b][i] = sums.depth[b][i] / w;
      res.flux[b][i] = sums.flux[b][i] / w;
      s[i] = res.depth[b][i] - dss_[i];
    }
    const auto [slope, icpt] = line_fit(xc_, s);
    for (std::size_t i = 0; i < N; ++i) res.surface[b][i] = s[i] - (icpt + slope * xc_[i]);
    res.tilt_deg[b] = -std::atan(slope) * 180.0 / M_PI;  // the surface rising downstream is less steep
    res.mid_flux_ratio[b] = sums.mid[b] / w;
    res.measured_angle_deg[b] = sums.angle[b] / w;
    res.measured_angle_flat_deg[b] = sums.angle_flat[b] / w;
    res.load[b] = sums.load[b] / w;
    res.full_cut[b] = sums.full[b] / w;
    if (sums.plate_t[b] > 0.0) res.plate_x[b] = sums.plate_x[b] / sums.plate_t[b];
    mid_mean += res.mid_flux_ratio[b];
    ++used;
  }
  mid_mean /= static_cast<double>(used);
  for (double& m : res.mid_flux_ratio) m /= mid_mean;
  res.full_cut_fraction = full / total;
  res.min_depth_over_delta0 = min_depth / delta0_;
}

nlohmann::json layer_storage_json(const LayerStorageResult& r) {
  auto arr = [](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(json_number(x));
    return a;
  };
  auto rows = [&](const std::vector<std::vector<double>>& m) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& v : m) a.push_back(arr(v));
    return a;
  };
  return {{"model", "depth-averaged thin layer with storage: d_t + q_x = -omega x, q = gamma_dot d^2 G(slope) / 2, the plate a "
                    "weir / gate / wall at one face, optionally carrying a load out of the layer at the upstream end (validation/baffle/STORAGE.md); kinematics only, the segregation runs on "
                    "the quasi-steady layer"},
          {"periods", r.periods},
          {"converged", r.converged},
          {"steps", r.steps},
          {"change_per_period", arr(r.change_per_period)},
          {"load_max_m2", r.load_max},
          {"load_captured_m2_last_period", r.load_captured},
          {"load_released_m2_last_period", r.load_released},
          {"load_end_m2", r.load_end},
          {"volume_error_max_relative", r.mass_error_max},
          {"full_cut_fraction_of_period", r.full_cut_fraction},
          {"min_depth_over_delta0", r.min_depth_over_delta0},
          {"x_m", arr(r.x)},
          {"steady_depth_m", arr(r.steady_depth)},
          {"phase",
           {{"depth_m", rows(r.depth)},
            {"flux_m2_per_s", rows(r.flux)},
            {"surface_detrended_m", rows(r.surface)},
            {"tilt_deg", arr(r.tilt_deg)},
            {"mid_chord_flux_ratio", arr(r.mid_flux_ratio)},
            {"full_cut_fraction", arr(r.full_cut)},
            {"plate_x_m", arr(r.plate_x)},
            {"measured_angle_deg", arr(r.measured_angle_deg)},
            {"measured_angle_steady_surface_deg", arr(r.measured_angle_flat_deg)},
            {"load_m2", arr(r.load)}}}};
}

}  // namespace segflow
