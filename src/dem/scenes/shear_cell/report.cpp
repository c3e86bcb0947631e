#include "dem/scenes/shear_cell/report.hpp"

#include <cmath>
#include <sstream>
#include <tuple>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/json_number.hpp"

namespace segflow::dem::scenes::shear_cell {

void write_series_csv(const Case& c, const std::string& key, const std::vector<Series>& S) {
  std::ostringstream f;
  for (std::size_t k = 0; k < S.size(); ++k) f << (k ? "," : "") << S[k].name << "[" << S[k].unit << "]";
  f << "\n";
  f.precision(9);
  for (std::size_t r = 0; r < S[0].v.size(); ++r) {
    for (std::size_t k = 0; k < S.size(); ++k) f << (k ? "," : "") << S[k].v[r];
    f << "\n";
  }
  write_text_atomically(c.str(key), f.str());  // a full disk is exit 3 and leaves no file
}

// Steady window: after the settle strain and the compaction, and after the warm-up that MSER
// finds in the boundary-controlled variable (the gap in CP, the pressure in CV).
double steady_start(Record& rec, const Spec& sp, const Schedule& sc, const LidControl& lc) {
  const auto& t = rec.col("t");
  const Plateau pl = detect_plateau(t, sp.cp ? rec.col("gap") : rec.col("pressure_top"));
  double t_steady = sc.t_settle;
  if (std::isfinite(lc.t_handover)) t_steady = std::max(t_steady, lc.t_handover);
  if (pl.found) t_steady = std::max(t_steady, std::min(pl.t_start, 0.5 * (sc.t_settle + t.back())));
  return t_steady;
}

nlohmann::json write_series(Record& rec, double t_steady, int batches, Hdf5File& out) {
  nlohmann::json steady;
  const auto& t = rec.col("t");
  for (auto& se : rec.S) {
    const std::string path = "/shear_cell/series/" + se.name;
    out.write(path, se.v, se.unit, se.doc);
    if (se.name == "t" || se.name == "strain") continue;
    const SteadyStat st = steady_average(t, se.v, t_steady, batches);
    out.attr(path, "steady_mean", st.mean);
    out.attr(path, "steady_se", st.se);
    steady[se.name] = {{"mean", st.mean}, {"se", st.se}, {"unit", se.unit}};
  }
  return steady;
}

namespace {

// Mean over the (independent) intruders and its standard error from their spread.
std::pair<double, double> mean_se(const std::vector<double>& v) {
  std::pair<double, double> m{kNaN, kNaN};
  if (v.empty()) return m;
  m.first = 0;
  for (double x : v) m.first += x;
  m.first /= static_cast<double>(v.size());
  if (v.size() >= 2) {
    double var = 0;
    for (double x : v) var += (x - m.first) * (x - m.first);
    m.second = std::sqrt(var / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  }
  return m;
}

}  // namespace

// Segregation velocity: per-intruder slopes of y(t) over their first in-core track after
// fit_from_strain (spread over the independent intruders = uncertainty); and a fixed-window
// estimator that keeps every intruder (the first favours intruders that wander towards the nearer
// core edge early: +0.009 m/s for an r = 1 control under full gravity,
// validation/fit/size_intruder_check.md).
IntruderFit fit_intruders(const Case& c, const Spec& sp, Record& rec) {
  IntruderFit r;
  const int n_intr = sp.n_intr;
  const auto& t = rec.col("t");
  const std::size_t ns = t.size();
  const double t_fit0 = c.real("intruder.fit_from_strain") / sp.gamma_nom;
  const double min_track = c.real("intruder.min_fit_strain") / sp.gamma_nom;
  r.track_t0.assign(n_intr, kNaN);
  r.track_t1.assign(n_intr, kNaN);
  for (int q = 0; q < n_intr; ++q) {
    std::vector<double> tt, yy;
    bool started = false;
    for (std::size_t k = 0; k < ns; ++k) {
      if (t[k] < t_fit0) continue;
      const double y = rec.intr_y[k * n_intr + q];
      const bool in = y >= rec.core_lo[k] && y <= rec.core_hi[k];
      if (in) {
        started = true;
        tt.push_back(t[k]);
        yy.push_back(y);
      } else if (started) {
        break;
      }
    }
    if (tt.size() < 5 || tt.back() - tt.front() < min_track) continue;
    const LinearFit lf = fit_line(tt, yy);
    r.slopes.push_back(lf.slope);
    r.slope_se.push_back(lf.slope_se);
    r.track_t0[q] = tt.front();
    r.track_t1[q] = tt.back();
  }
  std::tie(r.ws, r.ws_se) = mean_se(r.slopes);
  if (r.slopes.size() == 1) r.ws_se = r.slope_se[0];
  const double t_win = c.real("intruder.window_strain") / sp.gamma_nom;
  if (t_win > 0.0)
    for (int q = 0; q < n_intr; ++q) {
      std::vector<double> tt, yy;
      for (std::size_t k = 0; k < ns; ++k)
        if (t[k] >= t_fit0 && t[k] <= t_fit0 + t_win) {
          tt.push_back(t[k]);
          yy.push_back(rec.intr_y[k * n_intr + q]);
        }
      if (tt.size() >= 5) r.win_slopes.push_back(fit_line(tt, yy).slope);
    }
  if (r.win_slopes.size() >= 2) std::tie(r.ww, r.ww_se) = mean_se(r.win_slopes);
  return r;
}

void write_intruders(const IntruderFit& r, const Record& rec, int n_intr, Hdf5File& out) {
  if (n_intr <= 0) return;
  const std::size_t ns = rec.core_lo.size();
  out.write("/shear_cell/intruders/y", rec.intr_y, ns, n_intr, "m", "intruder heights per sample");
  out.write("/shear_cell/intruders/core_bottom", rec.core_lo, "m", "lower edge of the core per sample");
  out.write("/shear_cell/intruders/core_top", rec.core_hi, "m", "upper edge of the core per sample");
  out.write("/shear_cell/intruders/slopes", r.slopes, "m/s", "fitted dy/dt of each intruder's in-core track");
  out.write("/shear_cell/intruders/track_start", r.track_t0, "s", "start of each fitted track (NaN: not fitted)");
  out.write("/shear_cell/intruders/track_end", r.track_t1, "s", "end of each fitted track");
  out.attr("/shear_cell/intruders/slopes", "mean", r.ws);
  out.attr("/shear_cell/intruders/slopes", "se", r.ws_se);
  if (!r.win_slopes.empty()) {
    out.write("/shear_cell/intruders/window_slopes", r.win_slopes, "m/s",
              "dy/dt of each intruder over the fixed window (intruder.window_strain from fit_from_strain)");
    out.attr("/shear_cell/intruders/window_slopes", "mean", r.ww);
    out.attr("/shear_cell/intruders/window_slopes", "se", r.ww_se);
  }
}

void write_profiles(const Record& rec, Hdf5File& out) {
  const int n_bins = rec.n_bins;
  std::vector<double> py(n_bins), pvx(n_bins, kNaN), pphi(n_bins, kNaN), pT(n_bins, kNaN);
  for (int k = 0; k < n_bins; ++k) {
    py[k] = (k + 0.5) * rec.bw;
    if (rec.acc_count[k] > 0) pvx[k] = rec.acc_vx[k] / rec.acc_count[k];
    if (rec.acc_samples > 0) pphi[k] = rec.acc_vol[k] / rec.acc_samples;
    if (rec.acc_Tn[k] > 0) pT[k] = rec.acc_T[k] / rec.acc_Tn[k];
  }
  out.write("/shear_cell/profile/y", py, "m", "bin centre above the bottom wall surface");
  out.write("/shear_cell/profile/vx", pvx, "m/s", "steady-window mean streamwise velocity of bulk particles");
  out.write("/shear_cell/profile/phi", pphi, "-", "steady-window solid fraction (bins above the top wall read low)");
  out.write("/shear_cell/profile/temperature", pT, "m^2/s^2", "steady-window granular temperature");
}

// Bulk rheology and structure of the steady window. I and mu_eff from the window means (ratios of
// means are less biased than means of noisy ratios).
void summary_rheology(nlohmann::json& j, Record& rec, const Cell& cell, const Spec& sp, double t_steady,
                      nlohmann::json& steady) {
  const auto& t = rec.col("t");
  const int batches = sp.batches;
  const SteadyStat Pt = steady_average(t, rec.col("pressure_top"), t_steady, batches);
  const SteadyStat Pc = steady_average(t, rec.col("pressure_core"), t_steady, batches);
  const SteadyStat gd = steady_average(t, rec.col("shear_rate"), t_steady, batches);
  const SteadyStat mu_t = steady_average(t, rec.col("shear_stress_top"), t_steady, batches);
  const SteadyStat& P_I = rec.replayed ? Pt : Pc;  // replayed states have no core stress (record.hpp)
  const double I = gd.mean * sp.d * std::sqrt(sp.bulk.rho / P_I.mean);
  const double I_se = I * std::hypot(gd.se / gd.mean, 0.5 * P_I.se / P_I.mean);
  const double mu = mu_t.mean / Pt.mean;
  const double mu_se = std::abs(mu) * std::hypot(mu_t.se / mu_t.mean, Pt.se / Pt.mean);
  j["boundary"] = sp.cp ? "pressure" : "volume";
  j["pressure_set"] = sp.cp ? nlohmann::json(sp.P_set) : nlohmann::json(nullptr);
  j["pressure"] = Pt.mean;
  j["pressure_se"] = Pt.se;
  j["pressure_bottom"] = steady["pressure_bottom"]["mean"];
  j["pressure_bottom_se"] = steady["pressure_bottom"]["se"];
  // What the bottom wall must carry in a steady state: the top stress plus every body force.
  const Engine& eng = *cell.eng;
  double body = 0;
  for (std::size_t i = 0; i < eng.size(); ++i)
    if (cell.is_free[i]) body += sp.modified ? -eng.external_forces()[i].y : eng.masses()[i] * sp.g;
  j["pressure_bottom_expected"] = Pt.mean + body / sp.A;
  j["pressure_core"] = Pc.mean;
  j["pressure_core_se"] = Pc.se;
  j["mu_core"] = steady["mu_core"]["mean"];
  j["mu_core_se"] = steady["mu_core"]["se"];
  j["gap"] = steady["gap"]["mean"];
  j["gap_se"] = steady["gap"]["se"];
  j["mu_eff"] = mu;
  j["mu_eff_se"] = mu_se;
  for (const char* k : {"phi", "z", "z_intruder", "z_nonrattler", "rattler_fraction", "temperature"}) {
    j[k] = steady[k]["mean"];
    j[std::string(k) + "_se"] = steady[k]["se"];
  }
  j["temperature_scaled"] = steady["temperature"]["mean"].get<double>() / std::pow(sp.d * gd.mean, 2);
  j["shear_rate"] = gd.mean;
  j["shear_rate_se"] = gd.se;
  j["shear_rate_nominal"] = sp.U / steady["gap"]["mean"].get<double>();
  j["inertia_number"] = I;
  j["inertia_number_se"] = I_se;
}

void summary_segregation(nlohmann::json& j, const Case& c, const Spec& sp, const IntruderFit& r) {
  const double sqrt_gd = std::sqrt(sp.g * sp.d);
  const double rho_ratio = sp.intr.rho / sp.bulk.rho;
  j["segregation_velocity"] = r.ws;  // signed dy/dt, m/s (< 0: sinking)
  j["segregation_velocity_se"] = r.ws_se;
  j["intruders_fitted"] = static_cast<long>(r.slopes.size());
  j["segregation_velocity_window"] = json_number(r.ww);
  j["segregation_velocity_window_se"] = json_number(r.ww_se);
  j["window_strain"] = c.real("intruder.window_strain");
  j["segregation_velocity_scaled"] = std::abs(r.ws) / sqrt_gd;
  // Fig. 4.5(b): |v_s|/sqrt(g d) rescaled by the density scaling of Eq. 4-7, sqrt(rho)/(rho - 1).
  const double rr = std::max(rho_ratio, 1 / rho_ratio);
  j["segregation_velocity_rescaled"] =
      rho_ratio != 1.0 ? nlohmann::json(std::abs(r.ws) / sqrt_gd * std::sqrt(rr) / (rr - 1.0)) : nlohmann::json(nullptr);
  j["density_ratio"] = rho_ratio;
  j["size_ratio"] = sp.r_ratio;
}

void summary_run(nlohmann::json& j, const Cell& cell, const Spec& sp, const IntruderFit& r, double t_steady,
                 const Record& rec, const LidControl& lc, double wall_s) {
  const Engine& eng = *cell.eng;
  j["steady_window"] = {t_steady, rec.S[0].v.back()};
  j["compaction_end"] = lc.t_handover;
  j["dt"] = eng.dt();
  // The list's schedule: a restart rebuilds the list, so these differ from an unbroken run.
  j["neighbour"] = {{"skin_final", eng.skin()}, {"rebuilds", eng.rebuild_count()}};
  j["steps"] = eng.step_count();
  j["particles"] = static_cast<long>(cell.bulk_ids.size() + cell.intr_ids.size());
  j["wall_particles"] = static_cast<long>(cell.bottom.size() + cell.lid.size());
  j["wall_time"] = wall_s;
  j["stiffness_factor"] = sp.factor;
  j["units"] = {{"pressure", "Pa"}, {"pressure_se", "Pa"}, {"pressure_bottom", "Pa"}, {"pressure_core", "Pa"},
                {"gap", "m"}, {"temperature", "m^2/s^2"}, {"shear_rate", "1/s"}, {"shear_rate_nominal", "1/s"},
                {"segregation_velocity", "m/s"}, {"segregation_velocity_se", "m/s"}, {"segregation_velocity_window", "m/s"},
                {"segregation_velocity_window_se", "m/s"}, {"dt", "s"},
                {"wall_time", "s"}, {"pressure_set", "Pa"}, {"pressure_bottom_expected", "Pa"}};
  j["warnings"] = cell.warnings;
  if (!std::isnan(r.ww) && !std::isnan(r.ws) && std::abs(r.ww - r.ws) > 3.0 * std::hypot(r.ww_se, r.ws_se)) {
    std::ostringstream os;
    os.precision(3);
    os << "the in-core-track estimate (" << r.ws << " m/s) and the fixed-window one (" << r.ww << " +- " << r.ww_se
       << " m/s) differ by more than 3 SE: when diffusion dominates the drift, tracks that leave the core early are "
          "selected; prefer segregation_velocity_window";
    j["warnings"].push_back(os.str());
  }
  if (!r.slopes.empty() && r.slopes.size() < 3)
    j["warnings"].push_back("only " + std::to_string(r.slopes.size()) +
                            " intruder tracks were long enough to fit: run longer or lower intruder.min_fit_strain");
}

}  // namespace segflow::dem::scenes::shear_cell
