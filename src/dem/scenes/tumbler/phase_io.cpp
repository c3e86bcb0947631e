#include <cmath>
#include <limits>

#include "dem/scenes/tumbler/phase.hpp"
#include "io/hdf5_file.hpp"
#include "io/json_number.hpp"

namespace segflow::dem::scenes {

namespace {
nlohmann::json nums(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(json_number(x));
  return a;
}
// The column whose centre is nearest the chord centre.
int centre_column(const PhaseAverage& pa) { return pa.layout().columns / 2; }
}  // namespace

void write_phase_average(const PhaseAverage& pa, const std::string& g, Hdf5File& out) {
  const PhaseLayout& l = pa.layout();
  const std::size_t P = l.phases, C = l.columns, R = l.rows;
  std::vector<double> xi, eta, n, is, ang, cut, surf, thick, flux, phi, u, w, baf;
  for (std::size_t i = 0; i < C; ++i) xi.push_back(pa.xi_centre(static_cast<int>(i)));
  for (std::size_t k = 0; k < R; ++k) eta.push_back(pa.eta_centre(static_cast<int>(k)));
  for (int p = 0; p < l.phases; ++p) {
    n.push_back(static_cast<double>(pa.samples(p)));
    is.push_back(pa.is_mean(p));
    ang.push_back(pa.angle_mean(p));
    const BaffleCut bc = pa.cut(p);
    cut.insert(cut.end(), {bc.xi_from, bc.xi_to, bc.depth_fraction});
    const PhaseLayer L = pa.layer(p);
    surf.insert(surf.end(), L.surface.begin(), L.surface.end());
    thick.insert(thick.end(), L.thickness.begin(), L.thickness.end());
    flux.insert(flux.end(), L.flux.begin(), L.flux.end());
    for (const auto& [dst, src] : {std::pair{&phi, pa.phi(p)}, std::pair{&u, pa.u(p)}, std::pair{&w, pa.w(p)}})
      dst->insert(dst->end(), src.begin(), src.end());
    const std::vector<double> b = pa.baffle(p);
    baf.insert(baf.end(), b.begin(), b.end());
  }
  out.write(g + "/xi", xi, "m", "column centres along the chord (surface frame, downstream)");
  out.write(g + "/eta", eta, "m", "row centres, up from the chord (the drum axis at eta = h)");
  out.write(g + "/samples", n, "-", "samples per phase bin (bin p: baffle angle in [p, p+1) 360/P deg from the bottom)");
  out.write(g + "/IS", is, "-", "mean IS of the phase's samples");
  out.write(g + "/dynamic_angle", ang, "deg", "mean fitted surface angle of the phase's samples");
  out.write(g + "/cut", cut, P, 3, "m, m, -",
            "baffle inside the flowing layer: xi from, xi to, share of the layer depth it spans (0: untouched)");
  out.write(g + "/baffle", baf, P, 4, "m", "mean baffle tip xi, tip eta, root xi, root eta per phase");
  out.write(g + "/surface", surf, P, C, "m", "eta of the free surface (phi = phi_bed/2) per phase and column");
  out.write(g + "/layer_thickness", thick, P, C, "m", "surface to the first u <= 0 below it, per phase and column");
  out.write(g + "/layer_flux", flux, P, C, "m^2/s", "downstream solid flux in the layer per unit axial length");
  out.write(g + "/phi", phi, P, C * R, "-", "solid fraction, per phase; column-major cells (column * rows + row)");
  out.write(g + "/u", u, P, C * R, "m/s", "solid velocity along the chord (downstream), cells as phi");
  out.write(g + "/w", w, P, C * R, "m/s", "solid velocity along eta, cells as phi");
}

nlohmann::json phase_summary(const PhaseAverage& pa) {
  const PhaseLayout& l = pa.layout();
  const int ic = centre_column(pa);
  std::vector<double> n, is, ang, thick, flux, surf;
  nlohmann::json cuts = nlohmann::json::array(), prof_s = cuts, prof_t = cuts, prof_q = cuts, baf = cuts, col_phi = cuts,
                 col_u = cuts;
  for (int p = 0; p < l.phases; ++p) {
    const PhaseLayer L = pa.layer(p);
    n.push_back(static_cast<double>(pa.samples(p)));
    is.push_back(pa.is_mean(p));
    ang.push_back(pa.angle_mean(p));
    const BaffleCut bc = pa.cut(p);
    cuts.push_back({{"xi_from", json_number(bc.xi_from)}, {"xi_to", json_number(bc.xi_to)}, {"depth_fraction", bc.depth_fraction}});
    thick.push_back(L.thickness[ic]);
    flux.push_back(L.flux[ic]);
    surf.push_back(L.surface[ic]);
    prof_s.push_back(nums(L.surface));
    prof_t.push_back(nums(L.thickness));
    prof_q.push_back(nums(L.flux));
    baf.push_back(nums(pa.baffle(p)));
    // The centre column's phi and u by row (empty for a phase with no samples): what the layer
    // thickness and flux at the centre are read from, kept so that the bed's rotation under the
    // layer can be checked from the JSON alone (validation/dem_scenes/NOTES.md, Session 9).
    std::vector<double> cu, cp;
    if (pa.samples(p) > 0) {
      const std::vector<double> ph = pa.phi(p), uu = pa.u(p);
      for (int k = 0; k < l.rows; ++k) {
        cp.push_back(ph[ic * l.rows + k]);
        cu.push_back(uu[ic * l.rows + k]);
      }
    }
    col_phi.push_back(nums(cp));
    col_u.push_back(nums(cu));
  }
  std::vector<double> xi;
  for (int i = 0; i < l.columns; ++i) xi.push_back(pa.xi_centre(i));
  const PeriodIS pi = pa.period_is();
  nlohmann::json j;
  j["bins"] = l.phases;
  j["samples"] = nums(n);
  j["IS"] = nums(is);
  j["dynamic_angle"] = nums(ang);
  j["cut"] = cuts;
  j["baffle_tip_root"] = baf;  // per phase: tip xi, tip eta, root xi, root eta (m)
  j["profiles"] = {{"xi", nums(xi)}, {"surface", prof_s}, {"layer_thickness", prof_t}, {"layer_flux", prof_q}};
  j["centre_xi"] = json_number(pa.xi_centre(ic));
  j["layer_thickness_centre"] = nums(thick);
  j["layer_flux_centre"] = nums(flux);
  j["surface_centre"] = nums(surf);
  std::vector<double> eta;
  for (int k = 0; k < l.rows; ++k) eta.push_back(pa.eta_centre(k));
  j["centre_column"] = {{"eta", nums(eta)}, {"phi", col_phi}, {"u", col_u}};
  j["IS_period_mean"] = json_number(pi.mean);
  j["IS_period_min"] = json_number(pi.min);
  j["IS_period_max"] = json_number(pi.max);
  j["phases_used"] = pi.phases_used;
  return j;
}

std::vector<double> revolution_means(const std::vector<double>& t, const std::vector<double>& x, double T) {
  std::vector<double> sum, cnt;
  if (!(T > 0) || t.empty()) return {};
  const long full = static_cast<long>(std::floor(t.back() / T * (1 + 1e-12)));
  sum.assign(full, 0.0);
  cnt.assign(full, 0.0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const long r = static_cast<long>(std::floor(t[k] / T));
    if (r < 0 || r >= full || !std::isfinite(x[k])) continue;
    sum[r] += x[k];
    cnt[r] += 1;
  }
  for (long r = 0; r < full; ++r) sum[r] = cnt[r] > 0 ? sum[r] / cnt[r] : std::numeric_limits<double>::quiet_NaN();
  return sum;
}

}  // namespace segflow::dem::scenes
