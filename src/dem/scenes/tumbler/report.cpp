#include "dem/scenes/tumbler/report.hpp"

#include <cmath>
#include <string>
#include <tuple>

#include "measure/intensity.hpp"

namespace segflow::dem::scenes::tumbler {

std::pair<double, double> random_mixing_is(const Case& c, const Drum& dr, const Observer& obs, const Frame& f,
                                           Rng& rng) {
  const long N = static_cast<long>(dr.sp.size());
  const int K = static_cast<int>(c.integer("tumbler.random_mixing_samples"));
  std::vector<double> vals;
  std::vector<std::uint8_t> lab = dr.sp;
  for (int k = 0; k < K; ++k) {
    for (long q = N - 1; q > 0; --q) std::swap(lab[q], lab[rng.index(q + 1)]);
    vals.push_back(obs.intensity(f, lab, nullptr).first.IS);
  }
  double m = 0;
  for (double v : vals) m += v;
  m /= vals.size();
  double var = 0;
  for (double v : vals) var += (v - m) * (v - m);
  return {m, vals.size() > 1 ? std::sqrt(var / (vals.size() - 1)) : kNaN};
}

Layer flowing_layer(const Record& rec, double d) {
  Layer L;
  const double bin = kLayerBin * d;
  for (std::size_t k = 0; k < rec.lay_u.size(); ++k)
    if (rec.lay_n[k] > 0) {
      L.depth.push_back((k + 0.5) * bin);
      L.u.push_back(rec.lay_u[k] / rec.lay_n[k]);
    }
  const auto& ly = L.depth;
  const auto& lu = L.u;
  for (std::size_t k = 0; k + 1 < lu.size(); ++k) {
    if (k == 0) L.u_surf = lu[0];
    if (lu[k] > 0 && lu[k + 1] <= 0) {
      L.delta = ly[k] + (ly[k + 1] - ly[k]) * lu[k] / (lu[k] - lu[k + 1]);
      break;
    }
  }
  if (!std::isfinite(L.delta)) return L;
  auto pick = [&](auto inside) {
    std::vector<double> yy, uu;
    for (std::size_t k = 0; k < ly.size(); ++k)
      if (inside(ly[k])) {
        yy.push_back(-ly[k]);
        uu.push_back(lu[k]);
      }
    return std::pair{yy, uu};
  };
  auto [yy, uu] = pick([&](double y) { return y >= 0.2 * L.delta && y <= 0.8 * L.delta; });
  L.status = "ok";
  if (static_cast<int>(yy.size()) < kLayerFitMinBins) {
    std::tie(yy, uu) = pick([&](double y) { return y + 0.5 * bin <= L.delta; });
    L.status = "widened";
  }
  L.fit_bins = static_cast<long>(yy.size());
  if (static_cast<int>(yy.size()) < kLayerFitMinBins) {
    L.status = "degenerate: " + std::to_string(yy.size()) + " depth bins of 0.5 d wholly above the layer base (need " +
               std::to_string(kLayerFitMinBins) + ")";
    return L;
  }
  L.fit_from = -yy.front();
  L.fit_to = -yy.back();
  const LinearFit lf = fit_line(yy, uu);
  L.gd = lf.slope;
  L.gd_se = lf.slope_se;
  if (!std::isfinite(L.gd)) {
    L.status = "degenerate: the fit has no slope";
    L.gd_se = kNaN;
  } else if (!(L.gd_se > 1e-9 * std::abs(L.gd))) {  // residuals at rounding level: no SE
    L.status = "degenerate: zero residuals, no standard error";
    L.gd_se = kNaN;
  }
  return L;
}

void write_outputs(const Record& rec, const Observer& obs, const Layer& L, Hdf5File& out) {
  out.write("/tumbler/series/t", rec.ts, "s", "time since rotation started");
  out.write("/tumbler/series/IS", rec.IS, "-", "intensity of segregation on the continuum boxes (Eq. 3-20)");
  out.write("/tumbler/series/IS_normalized", rec.ISn, "-", "IS / sqrt(<C>(1-<C>))");
  out.write("/tumbler/series/C_mean", rec.Cmean, "-", "mean box concentration of species 1");
  out.write("/tumbler/series/dynamic_angle", rec.theta_s, "deg", "angle of the fitted free surface");
  out.write("/tumbler/series/boxes_used", rec.used_boxes, "-", "boxes holding enough solid to have a concentration");
  out.write("/tumbler/boxes/final_concentration", rec.box_c_last, "-", "species-1 volume fraction per box at the end");
  std::vector<double> bc_x, bc_y, bc_a;
  for (const auto& b : obs.grid().boxes()) {
    bc_x.push_back(b.cx);
    bc_y.push_back(b.cy);
    bc_a.push_back(b.area);
  }
  out.write("/tumbler/boxes/cx", bc_x, "m", "box square centre, surface frame");
  out.write("/tumbler/boxes/cy", bc_y, "m", "box square centre, surface frame");
  out.write("/tumbler/boxes/area", bc_a, "m^2", "exact box area");
  out.write("/tumbler/layer/depth", L.depth, "m", "depth below the free surface at its centre");
  out.write("/tumbler/layer/u", L.u, "m/s", "mean downstream velocity (strip of +-2 d about the chord centre)");
  write_phase_average(*rec.phase, "/tumbler/phase", out);
}

nlohmann::json summary(const Record& rec, const Observer& obs, const Layer& L, const Drum& dr, const Spec& s,
                       const Outcome& o) {
  const Plateau pl = detect_plateau(rec.ts, rec.IS);
  const Plateau pth = detect_plateau(rec.ts, rec.theta_s);
  const Engine& eng = *dr.eng;
  nlohmann::json j;
  j["fill"] = o.fill;
  j["phi_bed"] = o.phi_bed;
  j["boxes"] = static_cast<long>(obs.boxes());
  j["box_size"] = obs.box_size();
  j["froude"] = s.Fr;
  j["IS_initial"] = rec.IS.empty() ? kNaN : rec.IS.front();
  j["IS_final"] = rec.IS.empty() ? kNaN : rec.IS.back();
  j["IS_normalized_final"] = rec.ISn.empty() ? kNaN : rec.ISn.back();
  j["IS_steady"] = pl.found ? pl.mean : kNaN;
  j["IS_steady_sd"] = pl.found ? pl.stddev : kNaN;
  // Standard error of the plateau mean from 8 batch means (successive samples are correlated).
  j["IS_steady_se"] = pl.found ? steady_average(rec.ts, rec.IS, pl.t_start).se : kNaN;
  j["IS_steady_window"] = {pl.t_start, pl.t_end};
  j["IS_random_mixing"] = o.is_rand;
  j["IS_random_mixing_sd"] = o.is_rand_sd;
  j["dynamic_angle"] = pth.found ? pth.mean : kNaN;
  j["dynamic_angle_sd"] = pth.found ? pth.stddev : kNaN;
  j["dynamic_angle_se"] = pth.found ? steady_average(rec.ts, rec.theta_s, pth.t_start).se : kNaN;
  j["layer_thickness"] = L.delta;
  j["layer_shear_rate"] = L.gd;
  j["layer_shear_rate_se"] = L.gd_se;
  j["layer_shear_rate_fit"] = {{"status", L.status}, {"bins", L.fit_bins}, {"depth_from", L.fit_from},
                               {"depth_to", L.fit_to}, {"bin", kLayerBin * s.d}};
  // Two layer thicknesses, two references (validation/dem_scenes/NOTES.md, Session 9).
  j["layer_definitions"] = {
      {"layer_thickness",
       "depth below the chord (the fitted equivalent-filled-height line) of the first zero of the particle-count mean "
       "downstream velocity, 0.5 d bins over |xi| <= 2 d; particles above the chord not counted"},
      {"phase.layer_thickness_centre",
       "from the phi_bed/2 free surface (phase.surface_centre above the chord) to the first u <= 0 of the "
       "volume-weighted velocity, d/2 rows, the 1-d column centred at phase.centre_xi"},
      {"layer_shear_rate", "OLS slope -du/d(depth) of the layer_thickness record over its bins in [0.2, 0.8] of "
                           "layer_thickness (layer_shear_rate_fit); its SE is the residual SE of time-averaged bins, "
                           "not sampling noise"},
      {"surface_speed", "mean downstream velocity of the first bin below the chord (0 to 0.5 d), not at the free surface"}};
  j["surface_speed"] = L.u_surf;
  j["revolutions"] = o.t_end / o.T_rev;
  if (o.replayed > 0) j["replayed_states"] = o.replayed;
  j["IS_per_revolution"] = revolution_means(rec.ts, rec.IS, o.T_rev);
  j["phase"] = phase_summary(*rec.phase);
  j["dt"] = eng.dt();
  j["dt_rayleigh"] = eng.time_step_estimate().rayleigh;
  j["dt_hertz"] = eng.time_step_estimate().hertz;
  j["steps"] = eng.step_count();
  j["particles"] = s.N;
  j["wall_particles"] = static_cast<long>(dr.wall.size());
  j["wall_time"] = o.wall_s;
  j["stiffness_factor"] = s.factor;
  j["units"] = {{"box_size", "m"}, {"dynamic_angle", "deg"}, {"dynamic_angle_sd", "deg"}, {"dynamic_angle_se", "deg"}, {"layer_thickness", "m"},
                {"layer_shear_rate", "1/s"}, {"surface_speed", "m/s"}, {"dt", "s"}, {"wall_time", "s"}};
  j["warnings"] = o.warnings;
  if (L.status != "ok")
    j["warnings"].push_back("layer_shear_rate: " + L.status + " (layer_thickness " + std::to_string(L.delta * 1e3) +
                            " mm, " + std::to_string(L.fit_bins) + " bins fitted)");
  return j;
}

}  // namespace segflow::dem::scenes::tumbler
