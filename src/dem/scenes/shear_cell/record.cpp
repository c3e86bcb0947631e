#include "dem/scenes/shear_cell/record.hpp"

#include <cmath>
#include <iterator>

#include "dem/scenes/probes.hpp"

namespace segflow::dem::scenes::shear_cell {
namespace {

// Steady-window profiles of one sample (after the settle strain).
void accumulate_profiles(const Cell& cell, const Spec& sp, const Plan& g, const Profile& pr, Record& rec) {
  const Engine& eng = *cell.eng;
  const auto& x = eng.positions();
  const std::size_t N = eng.size();
  rec.acc_samples += 1;
  for (int k = 0; k < rec.n_bins; ++k) {
    const double lo = g.y_b + k * rec.bw, hi = lo + rec.bw;
    double v = 0;
    for (std::size_t i = 0; i < N; ++i) v += sphere_slab_volume(x[i].y, eng.radii()[i], lo, hi);
    rec.acc_vol[k] += v / (sp.A * rec.bw);
    const int kb = pr.bin_of(0.5 * (lo + hi));
    if (kb >= 0 && pr.count[kb] > 0) {
      rec.acc_count[k] += pr.count[kb];
      rec.acc_vx[k] += pr.count[kb] * pr.mean_v[kb].x;
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (!cell.is_bulk[i]) continue;
    const int k = static_cast<int>(std::floor((x[i].y - g.y_b) / rec.bw));
    const int kb = pr.bin_of(x[i].y);
    if (k < 0 || k >= rec.n_bins || kb < 0 || pr.count[kb] < 2) continue;
    const Vec3 dv = eng.velocities()[i] - pr.at(x[i].y);
    rec.acc_T[k] += dot(dv, dv) / 3.0 * pr.count[kb] / (pr.count[kb] - 1.0);
    rec.acc_Tn[k] += 1.0;
  }
}

}  // namespace

// One sample of every series: wall stresses, core solid fraction, coordination, velocity profile,
// shear rate, temperature, core stress (method of planes) and the intruder heights.
void sample(const Cell& cell, const Spec& sp, const Plan& g, double t, double t_settle, Record& rec,
            double lid_drive) {
  const Engine& eng = *cell.eng;
  const auto& x = eng.positions();
  const auto& f = eng.forces();
  const std::size_t N = eng.size();
  const double A = sp.A, y_b = g.y_b;
  const double yt = cell.top_surface(g);
  const double H = yt - y_b;
  const double a = y_b + sp.margin, b = yt - sp.margin;
  Vec3 Ft, Fb;
  for (int i : cell.lid) Ft += f[i];
  for (int i : cell.bottom) Fb += f[i];
  if (rec.replayed) Ft.y -= lid_drive;
  const double Pt = Ft.y / A, Pb = -Fb.y / A, taut = -Ft.x / A, taub = Fb.x / A;
  double vol = 0;
  for (std::size_t i = 0; i < N; ++i) vol += sphere_slab_volume(x[i].y, eng.radii()[i], a, b);
  const double phi = vol / (A * (b - a));
  const ContactGraph gr = contact_graph(eng);
  const auto rat = find_rattlers(eng, gr);
  std::vector<std::uint8_t> core_bulk(N, 0), core_intr(N, 0);
  for (std::size_t i = 0; i < N; ++i) {
    const bool in = x[i].y >= a && x[i].y <= b;
    core_bulk[i] = cell.is_bulk[i] && in;
    core_intr[i] = cell.is_intr[i] && in;
  }
  const Coordination zb = coordination(gr, rat, core_bulk), zi = coordination(gr, rat, core_intr);
  const Profile pr = velocity_profile(eng, cell.is_bulk, 1, y_b, yt, rec.bw);
  std::vector<double> yc, vx, wc;
  for (int k = 0; k < static_cast<int>(pr.count.size()); ++k)
    if (pr.centre(k) >= a && pr.centre(k) <= b && pr.count[k] >= 2) {
      yc.push_back(pr.centre(k));
      vx.push_back(pr.mean_v[k].x);
      wc.push_back(pr.count[k]);
    }
  const double gd = fit_line(yc, vx, wc).slope;
  const double T = granular_temperature(eng, core_bulk, pr);
  const SlabStress ss = rec.replayed ? SlabStress{} : slab_stress(eng, gr, cell.is_free, pr, a, b, A);
  const double Pmid = ss.sigma_yy, P_I = rec.replayed ? Pt : Pmid;
  double my = 0;
  int nin = 0;
  for (int i : cell.intr_ids) {
    my += x[i].y - y_b;
    rec.intr_y.push_back(x[i].y);
    nin += core_intr[i];
  }
  rec.core_lo.push_back(a);
  rec.core_hi.push_back(b);
  const double values[] = {t, t * sp.gamma_nom, H, Pt, Pb, taut, taub, Pt != 0 ? taut / Pt : kNaN,
                           phi, zb.z, zb.z_nonrattler, zb.rattler_fraction, zi.count > 0 ? zi.z : kNaN, T, gd, Pmid,
                           ss.tau_xy, ss.tau_xy / ss.sigma_yy,
                           P_I > 0 && gd > 0 ? gd * sp.d * std::sqrt(sp.bulk.rho / P_I) : kNaN,
                           sp.n_intr > 0 ? my / sp.n_intr : kNaN, static_cast<double>(nin)};
  static_assert(std::size(values) == 21);
  for (std::size_t k = 0; k < rec.S.size(); ++k) rec.S[k].v.push_back(values[k]);
  if (t >= t_settle) accumulate_profiles(cell, sp, g, pr, rec);
}

}  // namespace segflow::dem::scenes::shear_cell
