#include "dem/scenes/tumbler/record.hpp"

#include <algorithm>
#include <cmath>

namespace segflow::dem::scenes::tumbler {

Observer::Observer(const Case& c, const Drum& dr, const Spec& s, double phi_bed, double fill)
    : dr_(dr), s_(s), phi_bed_(phi_bed), sec_(DrumSection::from_fill(s.R, fill)) {
  a_box_ = c.real("tumbler.box_size") * s.d;
  try {
    grid_ = std::make_unique<TumblerBoxGrid>(sec_, a_box_);
  } catch (const std::exception& e) {
    c.fail("tumbler.box_size", e.what());
  }
  // Boxes holding less solid than a tenth of a packed box are skipped (a rim or surface sliver
  // that happens to hold no particle centre would give an undefined concentration).
  v_box_min_ = 0.1 * a_box_ * a_box_ * s.Lz * phi_bed * 3.0 / (4.0 * M_PI);
}

PhaseLayout Observer::phase_layout() const {
  PhaseLayout l;
  l.phases = s_.phases;
  l.columns = static_cast<int>(std::ceil(2.0 * s_.R / s_.d));
  l.xi_half = 0.5 * l.columns * s_.d;
  l.rows = static_cast<int>(std::ceil(2.0 * s_.R / (0.5 * s_.d)));
  l.eta_lo = sec_.h - 0.25 * l.rows * s_.d;
  l.eta_hi = sec_.h + 0.25 * l.rows * s_.d;
  l.slice = s_.Lz;
  l.phi_ref = phi_bed_;
  return l;
}

Surface Observer::surface() const {
  Surface sf;
  const double span = 0.6 * sec_.L, d = s_.d;
  const int ncol = std::max(3, static_cast<int>(std::floor(2.0 * span / d)));
  const double w = 2.0 * span / ncol;
  std::vector<double> vcol(ncol, 0.0);
  const auto& x = dr_.eng->positions();
  for (long q = 0; q < s_.N; ++q) {
    const Vec3& xi = x[dr_.ids[q]];
    const int k = static_cast<int>(std::floor((xi.x + span) / w));
    if (k < 0 || k >= ncol) continue;
    const double r = dr_.eng->radii()[dr_.ids[q]];
    vcol[k] += 4.0 / 3.0 * M_PI * r * r * r;
  }
  std::vector<double> xc, ys;
  for (int k = 0; k < ncol; ++k) {
    const double xm = -span + (k + 0.5) * w;
    const double ybot = -std::sqrt(std::max(0.0, s_.R * s_.R - xm * xm));
    xc.push_back(xm);
    ys.push_back(ybot + vcol[k] / (phi_bed_ * w * s_.Lz));
  }
  const LinearFit lf = fit_line(xc, ys);
  sf.slope = lf.slope;
  sf.intercept = lf.intercept;
  sf.ok = std::isfinite(lf.slope);
  return sf;
}

Frame Observer::frame_of(const Surface& sf) const {
  Frame f;
  const double nrm = std::sqrt(1.0 + sf.slope * sf.slope);
  const double sg = s_.omega >= 0 ? 1.0 : -1.0;  // CCW: the surface rises to +x, flows to -x
  f.ex = {-sg / nrm, -sg * sf.slope / nrm, 0.0};
  if (f.ex.y > 0) f.ex = -f.ex;  // downstream goes down
  f.ey = {-sf.slope / nrm, 1.0 / nrm, 0.0};
  f.o = Vec3{0, 0, 0} - sec_.h * f.ey;
  return f;
}

std::pair<Intensity, std::size_t> Observer::intensity(const Frame& f, const std::vector<std::uint8_t>& label,
                                                      std::vector<double>* keep) const {
  const std::size_t nb = grid_->size();
  std::vector<double> v1(nb, 0.0), vt(nb, 0.0), cb(nb, kNaN);
  const auto& x = dr_.eng->positions();
  for (long q = 0; q < s_.N; ++q) {
    const Vec3 r = x[dr_.ids[q]] - f.o;
    const int b = grid_->box_of(dot(r, f.ex), dot(r, f.ey));
    if (b < 0) continue;
    const double rr = dr_.eng->radii()[dr_.ids[q]];
    const double v = rr * rr * rr;
    vt[b] += v;
    if (label[q] == 0) v1[b] += v;
  }
  for (std::size_t b = 0; b < nb; ++b)
    if (vt[b] > 0) cb[b] = v1[b] / vt[b];
  std::vector<double> use;
  for (std::size_t b = 0; b < nb; ++b)
    if (vt[b] >= v_box_min_ && std::isfinite(cb[b])) use.push_back(cb[b]);
  if (keep) *keep = cb;
  Intensity in;
  if (use.size() >= 2) in = intensity_of_segregation(use);
  return {in, use.size()};
}

namespace {

// The phase of the drum is the baffle's measured angle (the centroid of its particles, so a replayed
// LAMMPS frame is phased by its own baffle), counted from its start at the bottom.
void sample_phase(const Drum& dr, const Spec& s, const Frame& f, double IS, double angle, PhaseAverage& pa) {
  const Engine& eng = *dr.eng;
  const auto& x = eng.positions();
  const auto& v = eng.velocities();
  int p = 0;
  double tip[2] = {kNaN, kNaN}, root[2] = {kNaN, kNaN};
  if (!dr.baffle.empty()) {
    Vec3 m{};
    for (int i : dr.baffle) m += x[i];
    const double th = std::atan2(m.y, m.x);
    p = phase_bin(th + 0.5 * M_PI, s.phases);
    const Vec3 dir{std::cos(th), std::sin(th), 0.0};
    const Vec3 t = (s.R - s.baffle_len) * dir - f.o, r = s.R * dir - f.o;
    tip[0] = dot(t, f.ex);
    tip[1] = dot(t, f.ey);
    root[0] = dot(r, f.ex);
    root[1] = dot(r, f.ey);
  }
  pa.add_sample(p, IS, angle, tip[0], tip[1], root[0], root[1]);
  for (long q = 0; q < s.N; ++q) {
    const int i = dr.ids[q];
    const Vec3 r = x[i] - f.o;
    const double rr = eng.radii()[i];
    pa.add_particle(p, dot(r, f.ex), dot(r, f.ey), dot(v[i], f.ex), dot(v[i], f.ey), 4.0 / 3.0 * M_PI * rr * rr * rr);
  }
}

}  // namespace

void sample(const Drum& dr, const Spec& s, const Observer& obs, double t, double t_layer0, Record& rec) {
  const Surface sf = obs.surface();
  if (!sf.ok) return;
  const Frame f = obs.frame_of(sf);
  rec.last_frame = f;
  auto [in, nused] = obs.intensity(f, dr.sp, &rec.box_c_last);
  const Engine& eng = *dr.eng;
  rec.ts.push_back(t);
  rec.IS.push_back(in.IS);
  rec.ISn.push_back(in.normalized);
  rec.Cmean.push_back(in.mean);
  rec.theta_s.push_back(std::atan(std::abs(sf.slope)) * 180.0 / M_PI);
  rec.used_boxes.push_back(static_cast<double>(nused));
  if (t < t_layer0) return;
  const double bin = kLayerBin * s.d, strip = kLayerStrip * s.d;
  const int nlb = static_cast<int>(rec.lay_u.size());
  const auto& x = eng.positions();
  const auto& v = eng.velocities();
  for (long q = 0; q < s.N; ++q) {
    const Vec3 r = x[dr.ids[q]] - f.o;
    if (std::abs(dot(r, f.ex)) > strip) continue;
    const double depth = -dot(r, f.ey);
    const int k = static_cast<int>(std::floor(depth / bin));
    if (k < 0 || k >= nlb) continue;
    rec.lay_u[k] += dot(v[dr.ids[q]], f.ex);
    rec.lay_n[k] += 1;
  }
  sample_phase(dr, s, f, in.IS, rec.theta_s.back(), *rec.phase);
}

}  // namespace segflow::dem::scenes::tumbler
