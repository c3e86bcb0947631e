// Scene `tumbler`: a rotating drum in the rolling regime (thesis Ch. 3 §3.3.2; src/physics.md §2.2, §5,
// §6). The cross-section is the x-y plane (gravity -y), the drum axis is z and periodic (a thin
// slice of a long drum). The wall is a ring of particles (plus an analytic cylinder behind it so
// nothing leaks), rotating rigidly at the set RPM; an optional axial baffle is a radial row of
// wall particles in the same rigid body.
// Filling is reproducible: particles on a loose lattice in the lower drum, species by height
// ("segregated": the sinking species 2 below) or at random ("mixed"), settled at rest under
// gravity, then the drum starts turning.
// Measured every sample: IS on the continuum's boxes (measure/tumbler_boxes.hpp, same code), in
// the surface frame of the measured free surface; the normalised IS; the dynamic angle of repose;
// and, averaged over the steady part, the flowing-layer thickness and shear rate at the centre of
// the free surface. The steady IS is the MSER plateau of IS(t) (measure/intensity.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include "measure/intensity.hpp"
#include "measure/tumbler_boxes.hpp"
#include "dem/checkpoint.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "dem/scenes/probes.hpp"
#include "dem/scenes/scene_common.hpp"
#include "dem/scenes/tumbler_phase.hpp"
#include "io/progress.hpp"

namespace segflow::dem::scenes {
namespace {

void declare(Schema& s) {
  s.add_table_doc("tumbler", "rotating drum, rolling regime (thesis Ch. 3): geometry, fill, rotation, run length");
  s.add(real_key("tumbler.radius", "d", 14.0, 4.0, 500.0, "drum radius R (inner wall surface) in species-1 diameters"));
  s.add(real_key("tumbler.depth", "d", 4.0, 2.5, 100.0, "periodic axial length in species-1 diameters"));
  s.add(real_key("tumbler.rpm", "1/min", 16.0, 0.0, 1e4, "rotation rate (counter-clockwise seen from +z)", true));
  s.add(int_key("tumbler.particles", 1400, 10, 100000000, "number of particles (sets the fill)"));
  s.add(real_key("tumbler.species2_fraction", "-", 0.5, 0.0, 1.0, "volume fraction of species 2 (the sinking one)"));
  s.add(string_key("tumbler.initial", std::string("segregated"), {"segregated", "mixed"},
                   "segregated: species 2 in the lowest sites; mixed: species at random"));
  s.add(real_key("tumbler.polydispersity", "-", 0.1, 0.0, 0.5, "diameters uniform in d(1 +- p) (both species)"));
  s.add(bool_key("tumbler.baffle", false, "one axial baffle (a radial row of wall particles)"));
  s.add(real_key("tumbler.baffle_length", "-", 0.5, 0.05, 1.0, "baffle length as a fraction of R"));
  s.add(int_key("tumbler.phase_bins", 12, 1, 360,
                "bins of the baffle angle over one revolution for the phase averages (one bin without a baffle)"));
  s.add(real_key("tumbler.settle_time", "s", 0.5, 0.0, 1e4, "settling at rest under gravity before rotating"));
  s.add(real_key("tumbler.revolutions", "-", 5.0, 0.0, 1e5, "revolutions to run after settling", true));
  s.add(int_key("tumbler.samples_per_revolution", 40, 4, 100000, "samples of IS, angle and layer per revolution"));
  s.add(real_key("tumbler.box_size", "d", 3.0, 0.5, 100.0, "side of the square IS boxes (continuum tumbler_boxes.hpp)"));
  s.add(real_key("tumbler.layer_from_revolution", "-", 1.0, 0.0, 1e5,
                 "the layer profile is averaged from this revolution on"));
  s.add(real_key("tumbler.g", "m/s^2", 9.81, 0.0, 1e3, "gravitational acceleration", true));
  s.add(int_key("tumbler.seed", 1, 0, 2147483647, "random seed: sizes, lattice jitter, mixed species"));
  s.add(int_key("tumbler.random_mixing_samples", 40, 1, 100000,
                "random relabellings of the final state that give the random-mixing IS on the same boxes"));
  s.add_table_doc("species2", "species 2, the sinking one (heavier or smaller); unset keys as [material]/[particle]");
  s.add(real_key("species2.d_ratio", "-", 1.0, 0.1, 10.0, "diameter of species 2 / diameter of species 1"));
  declare_material_table(s, "species2", "species-2 material");
  declare_stiffness(s);
}

// ---------------------------------------------------------------------------------------------
// Phases of a run: read the case (Spec), build the drum and its fill (Drum), settle, measure the
// settled bed (Bed: fill and the IS boxes), rotate while sampling into a Record, and report. A
// checkpoint keeps the Bed and the Record with the engine, so a restarted run continues them.

struct Spec {
  double d = 0, factor = 0, d2 = 0, p = 0, R = 0, Lz = 0, omega = 0, g = 0, f2 = 0, dmax = 0, Fr = 0;
  double baffle_len = 0;  // m, 0 without a baffle
  int phases = 1;         // phase bins of the averages
  long N = 0;
  Material m1, m2, mw;
  std::vector<std::string> warnings;
};

Spec read_spec(const Case& c) {
  Spec s;
  s.d = c.real("particle.d");
  s.factor = c.real("stiffness.factor");
  s.m1 = apply_stiffness(material_from(c, "material"), s.factor);
  s.m2 = apply_stiffness(material_like(c, "species2"), s.factor);
  s.mw = s.m1;
  s.mw.name = "wall";
  s.d2 = c.real("species2.d_ratio") * s.d;
  s.p = c.real("tumbler.polydispersity");
  s.R = c.real("tumbler.radius") * s.d;
  s.Lz = c.real("tumbler.depth") * s.d;
  s.omega = c.real("tumbler.rpm") * 2.0 * M_PI / 60.0;
  s.g = c.real("tumbler.g");
  s.N = c.integer("tumbler.particles");
  s.f2 = c.real("tumbler.species2_fraction");
  s.dmax = std::max(s.d, s.d2) * (1.0 + s.p);
  if (s.Lz < 2.0 * (s.dmax + 0.2 * s.dmax) + 0.01 * s.d)
    c.fail("tumbler.depth", "the periodic depth must exceed twice the interaction range (~2.4 d_max)");
  if (c.boolean("tumbler.baffle")) {
    s.baffle_len = c.real("tumbler.baffle_length") * s.R;
    s.phases = static_cast<int>(c.integer("tumbler.phase_bins"));
  }
  s.Fr = s.omega * s.omega * s.R / s.g;
  if (s.Fr < 1e-4 || s.Fr > 1e-2)
    s.warnings.push_back("Froude number w^2 R/g = " + std::to_string(s.Fr) +
                         " is outside the rolling regime 1e-4..1e-2 (src/physics.md §2.2)");
  return s;
}

struct Drum {
  std::unique_ptr<Engine> eng;
  std::vector<int> wall, ids, baffle;  // baffle: its particles (also in wall)
  std::vector<std::uint8_t> sp;  // per bed particle: 0 species 1, 1 species 2
  int grp = -1;
};

// Wall ring: columns every ~0.8 d around the circle, staggered along z; an optional baffle; an
// analytic cylinder behind the ring.
void add_drum_wall(Drum& dr, const Case& c, const Spec& s) {
  Engine& eng = *dr.eng;
  const double dw = s.d, rw = 0.5 * dw, Rw = s.R + rw;
  const int nth = static_cast<int>(std::ceil(2.0 * M_PI * Rw / (0.8 * dw)));
  const int nzw = std::max(2, static_cast<int>(std::ceil(s.Lz / (0.8 * dw))));
  for (int a = 0; a < nth; ++a) {
    const double th = 2.0 * M_PI * a / nth;
    for (int k = 0; k < nzw; ++k)
      dr.wall.push_back(
          eng.add_particle({Rw * std::cos(th), Rw * std::sin(th), (k + 0.5 * (a % 2) + 0.25) * s.Lz / nzw}, rw, 2));
  }
  if (c.boolean("tumbler.baffle")) {  // radial row at the bottom (angle -90 deg) at the start
    const double len = c.real("tumbler.baffle_length") * s.R;
    for (double r = s.R - rw; r > s.R - len; r -= 0.8 * dw)
      for (int k = 0; k < nzw; ++k) dr.baffle.push_back(eng.add_particle({0.0, -r, (k + 0.5) * s.Lz / nzw}, rw, 2));
    dr.wall.insert(dr.wall.end(), dr.baffle.begin(), dr.baffle.end());
  }
  MotionGroup rot;
  rot.axis = {0, 0, 1};
  rot.axis_point = {0, 0, 0};
  rot.omega = 0.0;  // at rest while settling
  dr.grp = eng.add_motion_group(rot);
  for (int i : dr.wall) eng.set_motion(i, Motion::Prescribed, dr.grp);
  Wall cyl;
  cyl.kind = Wall::Kind::Cylinder;
  cyl.point = {0, 0, 0};
  cyl.normal = {0, 0, 1};
  cyl.radius = Rw;
  cyl.inside = true;
  cyl.material = 2;
  // The engine fixes analytic walls at build time, so this backstop spins at omega from the start;
  // nothing reaches it through the 0.8 d ring, so the settling phase never feels that.
  cyl.omega = s.omega;
  eng.add_wall(cyl);
}

// Loose body-centred lattice inside R - d_max/2, bottom up. Along z only the same-layer spacing
// must stay >= s (the shifted layers are then still >= d_max apart), so the thin slice is used.
std::vector<Vec3> fill_sites(const Case& c, const Spec& sp) {
  const double R = sp.R, dmax = sp.dmax, d = sp.d;
  const std::size_t N = static_cast<std::size_t>(sp.N);
  const double s = 1.08 * dmax;
  const double a_l = 2.0 * s / std::sqrt(3.0);
  const int nzl = std::max(1, static_cast<int>(std::floor(sp.Lz / s)));
  const double slz = sp.Lz / nzl;
  std::vector<Vec3> sites;
  for (int l = 0; sites.size() < N; ++l) {
    const double y = -R + 0.6 * dmax + 0.02 * d + l * 0.5 * a_l;
    if (y > R - 0.6 * dmax)
      c.fail("tumbler.particles", "too many particles for the drum: at most " + std::to_string(sites.size()) +
                                      " fit the loose filling lattice (raise tumbler.radius or tumbler.depth)");
    const double sh = (l % 2) ? 0.5 : 0.0;
    const double half = std::sqrt(std::max(0.0, std::pow(R - 0.6 * dmax, 2) - y * y));
    const int nx = static_cast<int>(std::floor(2.0 * half / a_l));
    for (int i = 0; i < nx + 1; ++i) {
      const double x = -half + (i + sh + 0.25) * a_l;
      if (std::abs(x) > half) continue;
      for (int k = 0; k < nzl; ++k) {
        sites.push_back({x, y, (k + 0.5 + sh) * slz});
        if (sites.size() == N) break;
      }
      if (sites.size() == N) break;
    }
  }
  return sites;
}

// Species 2 takes f2 of the volume: the lowest sites (segregated) or a random set (mixed).
std::vector<std::uint8_t> assign_species(const Case& c, const Spec& s, const std::vector<double>& dia, Rng& rng) {
  const long N = s.N;
  std::vector<std::uint8_t> sp(N, 0);
  std::vector<long> order(N);
  for (long q = 0; q < N; ++q) order[q] = q;
  if (c.str("tumbler.initial") == "mixed")
    for (long q = N - 1; q > 0; --q) std::swap(order[q], order[rng.index(q + 1)]);
  double vt = 0;
  for (long q = 0; q < N; ++q) vt += std::pow(dia[q], 3);  // relative, sizes resolved below
  const double r2 = std::pow(s.d2 / s.d, 3);
  // Volume of species 2 if site q becomes species 2: dia^3 r2; fill until its share reaches f2.
  double v1 = vt, v2 = 0;
  for (long k = 0; k < N && v2 / (v1 + v2) < s.f2; ++k) {
    const long q = order[k];
    sp[q] = 1;
    v1 -= std::pow(dia[q], 3);
    v2 += std::pow(dia[q], 3) * r2;
  }
  return sp;
}

Drum build_drum(const Case& c, const Spec& s, Rng& rng, std::vector<std::string>& warnings) {
  Domain dom;
  dom.lo = {-s.R - 2.0 * s.d, -s.R - 2.0 * s.d, 0.0};
  dom.hi = {s.R + 2.0 * s.d, s.R + 2.0 * s.d, s.Lz};
  dom.periodic = {false, false, true};
  EngineConfig cfg = engine_config_from(c);
  cfg.gravity = {0.0, -s.g, 0.0};
  cfg.v_char = std::max(std::sqrt(s.g * s.dmax) * 2.0, s.omega * s.R);
  Drum dr;
  dr.eng = std::make_unique<Engine>(dom, std::vector<Material>{s.m1, s.m2, s.mw}, cfg);
  add_drum_wall(dr, c, s);
  const std::vector<Vec3> sites = fill_sites(c, s);
  std::vector<double> dia(s.N);
  for (long q = 0; q < s.N; ++q) dia[q] = draw_diameter(rng, 1.0, s.p);
  dr.sp = assign_species(c, s, dia, rng);
  dr.ids.resize(s.N);
  for (long q = 0; q < s.N; ++q)
    dr.ids[q] = dr.eng->add_particle(sites[q], 0.5 * dia[q] * (dr.sp[q] ? s.d2 : s.d), dr.sp[q] ? 1 : 0);
  auto more = dr.eng->initialize();
  warnings.insert(warnings.end(), more.begin(), more.end());
  return dr;
}

// Solid fraction of the settled bed and its fill: the flat surface is where the particle volume,
// packed at phi_bed, fills the circular segment; phi_bed over the segment below y_ref, three
// diameters below the highest particle.
std::pair<double, double> settled_bed(const Drum& dr, const Spec& s) {
  const Engine& eng = *dr.eng;
  const auto& x0 = eng.positions();
  const double R = s.R;
  double vol_all = 0, vol_low = 0;
  double ymax = -R;
  for (long q = 0; q < s.N; ++q) {
    const double r = eng.radii()[dr.ids[q]];
    vol_all += 4.0 / 3.0 * M_PI * r * r * r;
    ymax = std::max(ymax, x0[dr.ids[q]].y);
  }
  const double y_ref = ymax - 3.0 * s.d;
  for (long q = 0; q < s.N; ++q) vol_low += sphere_slab_volume(x0[dr.ids[q]].y, eng.radii()[dr.ids[q]], -R - s.d, y_ref);
  const double hseg = -y_ref;  // distance centre -> y_ref line (>0 if below the centre)
  const double Th_ref = 2.0 * std::acos(std::clamp(hseg / R, -1.0, 1.0));
  const double area_ref = 0.5 * R * R * (Th_ref - std::sin(Th_ref));
  const double phi_bed = vol_low / (area_ref * s.Lz);
  const double fill = std::clamp(vol_all / (phi_bed * M_PI * R * R * s.Lz), 0.01, 0.99);
  return {phi_bed, fill};
}

struct Surface {
  double slope = kNaN, intercept = kNaN;  // lab y = intercept + slope x
  bool ok = false;
};
// Surface frame of measure/tumbler_boxes.hpp: x downstream along the chord, y up.
struct Frame {
  Vec3 o, ex, ey;
};

// What is measured on the bed: the free surface, its frame, and IS on the continuum's boxes.
class Observer {
 public:
  Observer(const Case& c, const Drum& dr, const Spec& s, double phi_bed, double fill)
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
  std::size_t boxes() const { return grid_->size(); }
  // The phase-average grid: 1 d columns over the drum's width, d/2 rows over its height, in the
  // surface frame (the drum axis at eta = h).
  PhaseLayout phase_layout() const {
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
  const TumblerBoxGrid& grid() const { return *grid_; }
  double box_size() const { return a_box_; }

  // Equivalent filled height of 1-d columns over the middle of the chord, fitted by a line.
  Surface surface() const {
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

  // The chord is the fitted surface direction at distance h from the drum axis.
  Frame frame_of(const Surface& sf) const {
    Frame f;
    const double nrm = std::sqrt(1.0 + sf.slope * sf.slope);
    const double sg = s_.omega >= 0 ? 1.0 : -1.0;  // CCW: the surface rises to +x, flows to -x
    f.ex = {-sg / nrm, -sg * sf.slope / nrm, 0.0};
    if (f.ex.y > 0) f.ex = -f.ex;  // downstream goes down
    f.ey = {-sf.slope / nrm, 1.0 / nrm, 0.0};
    f.o = Vec3{0, 0, 0} - sec_.h * f.ey;
    return f;
  }

  // IS of the labelled bed on the boxes of frame f, and the number of boxes used; the box
  // concentrations go to *keep.
  std::pair<Intensity, std::size_t> intensity(const Frame& f, const std::vector<std::uint8_t>& label,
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

 private:
  const Drum& dr_;
  const Spec& s_;
  double phi_bed_;
  DrumSection sec_;
  double a_box_ = 0, v_box_min_ = 0;
  std::unique_ptr<TumblerBoxGrid> grid_;
};

// What the rotation accumulates: the IS / angle series, the last box concentrations and frame,
// the layer-profile sums at the centre of the surface, and where the rotation stands.
struct Record {
  std::vector<double> ts, IS, ISn, Cmean, theta_s, used_boxes, box_c_last;
  std::vector<double> lay_u, lay_n;
  Frame last_frame{};
  double t_rot0 = 0.0;
  long done = 0;  // rotation steps taken
  std::optional<PhaseAverage> phase;  // from the layer-averaging start on

  void save(SceneState& st) const {
    const std::pair<const char*, const std::vector<double>*> v[] = {
        {"ts", &ts}, {"IS", &IS}, {"ISn", &ISn}, {"Cmean", &Cmean}, {"theta_s", &theta_s},
        {"used_boxes", &used_boxes}, {"box_c_last", &box_c_last}, {"lay_u", &lay_u}, {"lay_n", &lay_n}};
    for (const auto& [k, p] : v) st[k] = *p;
    const Frame& f = last_frame;
    st["frame"] = {f.o.x, f.o.y, f.o.z, f.ex.x, f.ex.y, f.ex.z, f.ey.x, f.ey.y, f.ey.z};
    st["rotation"] = {t_rot0, static_cast<double>(done)};
    st["phase"] = phase->save();
  }
  void load(const SceneState& st) {
    auto get = [&](const char* k) {
      auto it = st.find(k);
      return it == st.end() ? std::vector<double>{} : it->second;
    };
    const std::pair<const char*, std::vector<double>*> v[] = {
        {"ts", &ts}, {"IS", &IS}, {"ISn", &ISn}, {"Cmean", &Cmean}, {"theta_s", &theta_s},
        {"used_boxes", &used_boxes}, {"box_c_last", &box_c_last}, {"lay_u", &lay_u}, {"lay_n", &lay_n}};
    const std::size_t nlb = lay_u.size(), nb = box_c_last.size();
    for (const auto& [k, p] : v) *p = get(k);
    const std::vector<double> f = get("frame"), r = get("rotation");
    if (lay_u.size() != nlb || lay_n.size() != nlb || box_c_last.size() != nb || f.size() != 9 || r.size() != 2)
      throw InputError("checkpoint: the tumbler state does not match the case");
    last_frame = {{f[0], f[1], f[2]}, {f[3], f[4], f[5]}, {f[6], f[7], f[8]}};
    t_rot0 = r[0];
    done = static_cast<long>(r[1]);
    try {
      phase->load(get("phase"));
    } catch (const std::invalid_argument&) {
      throw InputError("checkpoint: the tumbler's phase averages do not match the case (tumbler.phase_bins, size)");
    }
  }
};

// Layer profile at the centre of the surface: downstream velocity in depth bins below the chord.
constexpr double kLayerBin = 0.5, kLayerStrip = 2.0;  // in d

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

// t: time since the rotation started.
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

// Rotation up to rot_steps, sampling every sample_every steps and at the end. Returns the record
// as it stood at the last regular sample (what a checkpoint keeps; see the shear cell).
Record rotate(Drum& dr, const Spec& s, const Observer& obs, long rot_steps, long sample_every, double t_layer0,
              Record& rec, ProgressBar& bar, long settle_steps, double revolutions, bool keep_regular) {
  Engine& eng = *dr.eng;
  const double T_rev = s.omega > 0 ? 2.0 * M_PI / s.omega : 0.0;
  const long total = settle_steps + rot_steps;
  Record regular = rec;
  while (rec.done < rot_steps) {
    const long todo = std::min(sample_every - rec.done % sample_every, rot_steps - rec.done);
    eng.run(todo);
    rec.done += todo;
    const bool on_grid = rec.done % sample_every == 0;
    if (keep_regular && !on_grid) regular = rec;
    sample(dr, s, obs, eng.time() - rec.t_rot0, t_layer0, rec);
    if (keep_regular && on_grid && rec.done >= rot_steps) regular = rec;
    std::ostringstream det;
    det.precision(3);
    det << "rev " << (eng.time() - rec.t_rot0) / T_rev << "/" << revolutions;
    bar.update(static_cast<double>(settle_steps + rec.done) / std::max<long>(total, 1), det.str());
  }
  return regular;
}

// Random mixing on the same boxes: the final particles relabelled at random, keeping the counts.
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

// Flowing layer: depth where the mean downstream speed first turns negative (the bed moves
// upstream under the chord), and the slope du/dy over its middle 60 %.
struct Layer {
  std::vector<double> depth, u;
  double delta = kNaN, gd = kNaN, gd_se = kNaN, u_surf = kNaN;
};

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
  std::vector<double> yy, uu;
  for (std::size_t k = 0; k < ly.size(); ++k)
    if (ly[k] >= 0.2 * L.delta && ly[k] <= 0.8 * L.delta) {
      yy.push_back(-ly[k]);
      uu.push_back(lu[k]);
    }
  if (yy.size() >= 2) {
    const LinearFit lf = fit_line(yy, uu);
    L.gd = lf.slope;
    L.gd_se = lf.slope_se;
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

struct Outcome {
  double fill = 0, phi_bed = 0, is_rand = kNaN, is_rand_sd = kNaN, T_rev = 0, wall_s = 0;
  double t_end = 0;   // time since the rotation started at the last state
  long replayed = 0;  // states measured in replay mode (0: the scene stepped itself)
  std::vector<std::string> warnings;
};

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
  return j;
}

// Replay mode (SceneContext::replay): the states after the first come from the frame source.
void replay_rotation(const SceneContext& ctx, Drum& dr, const Spec& s, const Observer& obs, double t_layer0,
                     Record& rec, Outcome& o) {
  double t = 0;
  while (ctx.replay(*dr.eng, t)) {
    sample(dr, s, obs, t, t_layer0, rec);
    ++o.replayed;
    o.t_end = t;
  }
}

nlohmann::json run(const Case& c, const SceneContext& ctx, Hdf5File& out) {
  const auto wall_t0 = std::chrono::steady_clock::now();
  const Spec s = read_spec(c);
  Rng rng(static_cast<std::uint64_t>(c.integer("tumbler.seed")) * 0x9E3779B97F4A7C15ull + 29);
  Outcome o;
  o.warnings = s.warnings;
  Drum dr = build_drum(c, s, rng, o.warnings);
  Engine& eng = *dr.eng;
  const double dt = eng.dt();
  SceneState st;
  if (!ctx.restart_from.empty()) {
    if (ctx.replay) throw std::logic_error("tumbler: replay and restart exclude each other");
    st = read_checkpoint(eng, ctx.restart_from);
    if (!st.count("tumbler") || st["tumbler"].size() != 2)
      throw InputError("checkpoint '" + ctx.restart_from + "' holds no tumbler scene state");
  }
  ProgressBar bar("tumbler", ctx.progress);
  const long settle_steps = ctx.restart_from.empty() ? std::lround(c.real("tumbler.settle_time") / dt) : 0;
  o.T_rev = s.omega > 0 ? 2.0 * M_PI / s.omega : 0.0;
  const long rot_steps = std::lround(c.real("tumbler.revolutions") * o.T_rev / dt);
  const long sample_every = std::max<long>(1, std::lround(o.T_rev / c.integer("tumbler.samples_per_revolution") / dt));
  // The LAMMPS export (src/dem/lammps) reads the built drum and the numbers of its drive here.
  if (ctx.built && ctx.built(eng, {{"settle_steps", settle_steps}, {"rot_steps", rot_steps}, {"omega", s.omega},
                                   {"wall_group", dr.grp}, {"radius", s.R}, {"g", s.g}, {"sample_every", sample_every}}))
    return {};
  double t_first = 0;  // replay: the settled bed is the first state
  if (ctx.replay) {
    if (!ctx.replay(eng, t_first)) throw InputError("tumbler replay: no state to measure");
    o.replayed = 1;
  }
  for (long k = 0; !ctx.replay && k < settle_steps; ++k) {
    eng.step();
    if (k % 2000 == 0) bar.update(static_cast<double>(k) / std::max<long>(settle_steps + rot_steps, 1), "settling");
  }
  std::tie(o.phi_bed, o.fill) = ctx.restart_from.empty() ? settled_bed(dr, s) : std::pair{st["tumbler"][0], st["tumbler"][1]};
  const Observer obs(c, dr, s, o.phi_bed, o.fill);
  Record rec;
  rec.box_c_last.assign(obs.boxes(), kNaN);
  const int nlb = static_cast<int>(std::ceil(s.R / (kLayerBin * s.d)));
  rec.lay_u.assign(nlb, 0.0);
  rec.lay_n.assign(nlb, 0.0);
  rec.phase.emplace(obs.phase_layout());
  const double t_layer0 = c.real("tumbler.layer_from_revolution") * o.T_rev;
  eng.motion_group(dr.grp).omega = s.omega;
  if (ctx.restart_from.empty()) {
    rec.t_rot0 = eng.time();
    sample(dr, s, obs, t_first, t_layer0, rec);
  } else {
    rec.load(st);
  }
  if (ctx.replay) {
    replay_rotation(ctx, dr, s, obs, t_layer0, rec, o);
  } else {
    const Record regular = rotate(dr, s, obs, rot_steps, sample_every, t_layer0, rec, bar, settle_steps,
                                  c.real("tumbler.revolutions"), !ctx.checkpoint_to.empty());
    o.t_end = eng.time() - rec.t_rot0;
    if (!ctx.checkpoint_to.empty()) {
      SceneState cs{{"tumbler", {o.phi_bed, o.fill}}};
      regular.save(cs);
      write_checkpoint(eng, ctx.checkpoint_to, cs);
    }
  }
  bar.finish();
  std::tie(o.is_rand, o.is_rand_sd) = random_mixing_is(c, dr, obs, rec.last_frame, rng);
  const Layer L = flowing_layer(rec, s.d);
  write_outputs(rec, obs, L, out);
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  return summary(rec, obs, L, dr, s, o);
}

const SceneRegistry::Registration reg({"tumbler",
                                        "rotating drum (rolling regime): particle wall, optional baffle; IS on the "
                                        "continuum boxes, dynamic angle, flowing layer",
                                        declare, run, true,
                                        [](const Case& c) { fill_sites(c, read_spec(c)); }});

}  // namespace
}  // namespace segflow::dem::scenes
