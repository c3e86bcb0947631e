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
#include <sstream>

#include "measure/intensity.hpp"
#include "measure/tumbler_boxes.hpp"
#include "dem/checkpoint.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "dem/scenes/probes.hpp"
#include "dem/scenes/scene_common.hpp"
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

struct Surface {
  double slope = kNaN, intercept = kNaN;  // lab y = intercept + slope x
  bool ok = false;
};

nlohmann::json run(const Case& c, const SceneContext& ctx, Hdf5File& out) {
  const auto wall_t0 = std::chrono::steady_clock::now();
  const double d = c.real("particle.d");
  const double factor = c.real("stiffness.factor");
  const Material m1 = apply_stiffness(material_from(c, "material"), factor);
  const Material m2 = apply_stiffness(material_like(c, "species2"), factor);
  Material mw = m1;
  mw.name = "wall";
  const double d2 = c.real("species2.d_ratio") * d;
  const double p = c.real("tumbler.polydispersity");
  const double R = c.real("tumbler.radius") * d;
  const double Lz = c.real("tumbler.depth") * d;
  const double omega = c.real("tumbler.rpm") * 2.0 * M_PI / 60.0;
  const double g = c.real("tumbler.g");
  const long N = c.integer("tumbler.particles");
  const double f2 = c.real("tumbler.species2_fraction");
  const double dmax = std::max(d, d2) * (1.0 + p);
  if (Lz < 2.0 * (dmax + 0.2 * dmax) + 0.01 * d)
    c.fail("tumbler.depth", "the periodic depth must exceed twice the interaction range (~2.4 d_max)");
  Rng rng(static_cast<std::uint64_t>(c.integer("tumbler.seed")) * 0x9E3779B97F4A7C15ull + 29);
  std::vector<std::string> warnings;
  const double Fr = omega * omega * R / g;
  if (Fr < 1e-4 || Fr > 1e-2)
    warnings.push_back("Froude number w^2 R/g = " + std::to_string(Fr) +
                       " is outside the rolling regime 1e-4..1e-2 (src/physics.md §2.2)");

  Domain dom;
  dom.lo = {-R - 2.0 * d, -R - 2.0 * d, 0.0};
  dom.hi = {R + 2.0 * d, R + 2.0 * d, Lz};
  dom.periodic = {false, false, true};
  EngineConfig cfg = engine_config_from(c);
  cfg.gravity = {0.0, -g, 0.0};
  cfg.v_char = std::max(std::sqrt(g * dmax) * 2.0, omega * R);
  Engine eng(dom, {m1, m2, mw}, cfg);

  // Wall ring: columns every ~0.8 d around the circle, staggered along z.
  const double dw = d, rw = 0.5 * dw, Rw = R + rw;
  const int nth = static_cast<int>(std::ceil(2.0 * M_PI * Rw / (0.8 * dw)));
  const int nzw = std::max(2, static_cast<int>(std::ceil(Lz / (0.8 * dw))));
  std::vector<int> wall;
  for (int a = 0; a < nth; ++a) {
    const double th = 2.0 * M_PI * a / nth;
    for (int k = 0; k < nzw; ++k)
      wall.push_back(eng.add_particle({Rw * std::cos(th), Rw * std::sin(th), (k + 0.5 * (a % 2) + 0.25) * Lz / nzw}, rw, 2));
  }
  if (c.boolean("tumbler.baffle")) {  // radial row at the bottom (angle -90 deg) at the start
    const double len = c.real("tumbler.baffle_length") * R;
    for (double r = R - rw; r > R - len; r -= 0.8 * dw)
      for (int k = 0; k < nzw; ++k) wall.push_back(eng.add_particle({0.0, -r, (k + 0.5) * Lz / nzw}, rw, 2));
  }
  MotionGroup rot;
  rot.axis = {0, 0, 1};
  rot.axis_point = {0, 0, 0};
  rot.omega = 0.0;  // at rest while settling
  const int grp = eng.add_motion_group(rot);
  for (int i : wall) eng.set_motion(i, Motion::Prescribed, grp);
  Wall cyl;
  cyl.kind = Wall::Kind::Cylinder;
  cyl.point = {0, 0, 0};
  cyl.normal = {0, 0, 1};
  cyl.radius = Rw;
  cyl.inside = true;
  cyl.material = 2;
  // The engine fixes analytic walls at build time, so this backstop spins at omega from the start;
  // nothing reaches it through the 0.8 d ring, so the settling phase never feels that.
  cyl.omega = omega;
  eng.add_wall(cyl);

  // Loose body-centred lattice inside R - d_max/2, bottom up.
  const double s = 1.08 * dmax;
  const double a_l = 2.0 * s / std::sqrt(3.0);
  // Along z only the same-layer spacing must stay >= s (the shifted layers are then still >= d_max
  // apart), so the thin periodic slice is not wasted.
  const int nzl = std::max(1, static_cast<int>(std::floor(Lz / s)));
  const double slz = Lz / nzl;
  std::vector<Vec3> sites;
  for (int l = 0; sites.size() < static_cast<std::size_t>(N); ++l) {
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
        if (sites.size() == static_cast<std::size_t>(N)) break;
      }
      if (sites.size() == static_cast<std::size_t>(N)) break;
    }
  }
  std::vector<std::uint8_t> sp(N, 0);  // 0: species 1, 1: species 2
  std::vector<double> dia(N);
  for (long q = 0; q < N; ++q) dia[q] = draw_diameter(rng, 1.0, p);
  {
    // Species 2 takes f2 of the volume: the lowest sites (segregated) or a random set (mixed).
    std::vector<long> order(N);
    for (long q = 0; q < N; ++q) order[q] = q;
    if (c.str("tumbler.initial") == "mixed")
      for (long q = N - 1; q > 0; --q) std::swap(order[q], order[rng.index(q + 1)]);
    double vt = 0;
    for (long q = 0; q < N; ++q) vt += std::pow(dia[q], 3);  // relative, sizes resolved below
    const double r2 = std::pow(d2 / d, 3);
    // Volume of species 2 if site q becomes species 2: dia^3 r2; fill until its share reaches f2.
    double v1 = vt, v2 = 0;
    for (long k = 0; k < N && v2 / (v1 + v2) < f2; ++k) {
      const long q = order[k];
      sp[q] = 1;
      v1 -= std::pow(dia[q], 3);
      v2 += std::pow(dia[q], 3) * r2;
    }
  }
  std::vector<int> ids(N);
  for (long q = 0; q < N; ++q) ids[q] = eng.add_particle(sites[q], 0.5 * dia[q] * (sp[q] ? d2 : d), sp[q] ? 1 : 0);
  auto more = eng.initialize();
  warnings.insert(warnings.end(), more.begin(), more.end());
  if (!ctx.restart_from.empty()) read_checkpoint(eng, ctx.restart_from);
  const double dt = eng.dt();

  ProgressBar bar("tumbler", ctx.progress);
  const long settle_steps = ctx.restart_from.empty() ? std::lround(c.real("tumbler.settle_time") / dt) : 0;
  const double T_rev = omega > 0 ? 2.0 * M_PI / omega : 0.0;
  const long rot_steps = std::lround(c.real("tumbler.revolutions") * T_rev / dt);
  const long total = settle_steps + rot_steps;
  for (long k = 0; k < settle_steps; ++k) {
    eng.step();
    if (k % 2000 == 0) bar.update(static_cast<double>(k) / std::max<long>(total, 1), "settling");
  }

  // Solid fraction of the settled bed and its fill: the flat surface is where the particle volume,
  // packed at phi_bed, fills the circular segment. phi_bed from the lower half, well below it.
  const auto& x0 = eng.positions();
  double vol_all = 0, vol_low = 0;
  double ymax = -R;
  for (long q = 0; q < N; ++q) {
    const double r = eng.radii()[ids[q]];
    const double v = 4.0 / 3.0 * M_PI * r * r * r;
    vol_all += v;
    ymax = std::max(ymax, x0[ids[q]].y);
  }
  // phi_bed over the segment y < y_ref, with y_ref two diameters below the highest particle.
  const double y_ref = ymax - 3.0 * d;
  for (long q = 0; q < N; ++q) {
    const double r = eng.radii()[ids[q]];
    vol_low += sphere_slab_volume(x0[ids[q]].y, r, -R - d, y_ref);
  }
  const double hseg = -y_ref;  // distance centre -> y_ref line (>0 if below the centre)
  const double Th_ref = 2.0 * std::acos(std::clamp(hseg / R, -1.0, 1.0));
  const double area_ref = 0.5 * R * R * (Th_ref - std::sin(Th_ref));
  const double phi_bed = vol_low / (area_ref * Lz);
  const double fill = std::clamp(vol_all / (phi_bed * M_PI * R * R * Lz), 0.01, 0.99);
  const DrumSection sec = DrumSection::from_fill(R, fill);
  const double a_box = c.real("tumbler.box_size") * d;
  std::unique_ptr<TumblerBoxGrid> grid;
  try {
    grid = std::make_unique<TumblerBoxGrid>(sec, a_box);
  } catch (const std::exception& e) {
    c.fail("tumbler.box_size", e.what());
  }
  const std::size_t nb = grid->size();

  // Free surface: equivalent filled height of 1-d columns over the middle of the chord.
  auto surface = [&]() {
    Surface sf;
    const double span = 0.6 * sec.L;
    const int ncol = std::max(3, static_cast<int>(std::floor(2.0 * span / d)));
    const double w = 2.0 * span / ncol;
    std::vector<double> vcol(ncol, 0.0);
    const auto& x = eng.positions();
    for (long q = 0; q < N; ++q) {
      const Vec3& xi = x[ids[q]];
      const int k = static_cast<int>(std::floor((xi.x + span) / w));
      if (k < 0 || k >= ncol) continue;
      const double r = eng.radii()[ids[q]];
      vcol[k] += 4.0 / 3.0 * M_PI * r * r * r;
    }
    std::vector<double> xc, ys;
    for (int k = 0; k < ncol; ++k) {
      const double xm = -span + (k + 0.5) * w;
      const double ybot = -std::sqrt(std::max(0.0, R * R - xm * xm));
      xc.push_back(xm);
      ys.push_back(ybot + vcol[k] / (phi_bed * w * Lz));
    }
    const LinearFit lf = fit_line(xc, ys);
    sf.slope = lf.slope;
    sf.intercept = lf.intercept;
    sf.ok = std::isfinite(lf.slope);
    return sf;
  };
  // Surface frame of tumbler_boxes.hpp: x downstream along the chord, y up; the chord is the
  // fitted surface direction at distance h from the drum axis.
  struct Frame {
    Vec3 o, ex, ey;
  };
  auto frame_of = [&](const Surface& sf) {
    Frame f;
    const double nrm = std::sqrt(1.0 + sf.slope * sf.slope);
    const double sg = omega >= 0 ? 1.0 : -1.0;  // CCW: the surface rises to +x, flows to -x
    f.ex = {-sg / nrm, -sg * sf.slope / nrm, 0.0};
    if (f.ex.y > 0) f.ex = -f.ex;  // downstream goes down
    f.ey = {-sf.slope / nrm, 1.0 / nrm, 0.0};
    f.o = Vec3{0, 0, 0} - sec.h * f.ey;
    return f;
  };

  std::vector<double> ts, IS, ISn, Cmean, theta_s, used_boxes;
  std::vector<double> box_c_last(nb, kNaN);
  // Layer profile at the centre of the surface: downstream velocity in depth bins below the chord.
  const double bin = 0.5 * d, strip = 2.0 * d;
  const int nlb = static_cast<int>(std::ceil(R / bin));
  std::vector<double> lay_u(nlb, 0.0), lay_n(nlb, 0.0);
  const double t_layer0 = c.real("tumbler.layer_from_revolution") * T_rev;
  auto box_conc = [&](const Frame& f, std::vector<double>& cb, std::vector<double>& vtot,
                      const std::vector<std::uint8_t>& label) {
    std::vector<double> v1(nb, 0.0);
    vtot.assign(nb, 0.0);
    const auto& x = eng.positions();
    for (long q = 0; q < N; ++q) {
      const Vec3 r = x[ids[q]] - f.o;
      const int b = grid->box_of(dot(r, f.ex), dot(r, f.ey));
      if (b < 0) continue;
      const double rr = eng.radii()[ids[q]];
      const double v = rr * rr * rr;
      vtot[b] += v;
      if (label[q] == 0) v1[b] += v;
    }
    cb.assign(nb, kNaN);
    for (std::size_t b = 0; b < nb; ++b)
      if (vtot[b] > 0) cb[b] = v1[b] / vtot[b];
  };
  // Boxes holding less solid than a tenth of a packed box are skipped (a rim or surface sliver
  // that happens to hold no particle centre would give an undefined concentration).
  const double v_box_min = 0.1 * a_box * a_box * Lz * phi_bed * 3.0 / (4.0 * M_PI);
  auto intensity_now = [&](const Frame& f, const std::vector<std::uint8_t>& label, std::vector<double>* keep) {
    std::vector<double> cb, vt;
    box_conc(f, cb, vt, label);
    std::vector<double> use;
    for (std::size_t b = 0; b < nb; ++b)
      if (vt[b] >= v_box_min && std::isfinite(cb[b])) use.push_back(cb[b]);
    if (keep) *keep = cb;
    Intensity in;
    if (use.size() >= 2) in = intensity_of_segregation(use);
    return std::make_pair(in, use.size());
  };

  MotionGroup& G = eng.motion_group(grp);
  G.omega = omega;
  const long spr = c.integer("tumbler.samples_per_revolution");
  const long sample_every = std::max<long>(1, std::lround(T_rev / spr / dt));
  const double t_rot0 = eng.time();
  long done = 0;
  Frame last_frame{};
  while (true) {
    const Surface sf = surface();
    if (sf.ok) {
      const Frame f = frame_of(sf);
      last_frame = f;
      auto [in, nused] = intensity_now(f, sp, &box_c_last);
      ts.push_back(eng.time() - t_rot0);
      IS.push_back(in.IS);
      ISn.push_back(in.normalized);
      Cmean.push_back(in.mean);
      theta_s.push_back(std::atan(std::abs(sf.slope)) * 180.0 / M_PI);
      used_boxes.push_back(static_cast<double>(nused));
      if (eng.time() - t_rot0 >= t_layer0) {
        const auto& x = eng.positions();
        const auto& v = eng.velocities();
        for (long q = 0; q < N; ++q) {
          const Vec3 r = x[ids[q]] - f.o;
          if (std::abs(dot(r, f.ex)) > strip) continue;
          const double depth = -dot(r, f.ey);
          const int k = static_cast<int>(std::floor(depth / bin));
          if (k < 0 || k >= nlb) continue;
          lay_u[k] += dot(v[ids[q]], f.ex);
          lay_n[k] += 1;
        }
      }
    }
    if (done >= rot_steps) break;
    const long todo = std::min(sample_every, rot_steps - done);
    eng.run(todo);
    done += todo;
    std::ostringstream det;
    det.precision(3);
    det << "rev " << (eng.time() - t_rot0) / T_rev << "/" << c.real("tumbler.revolutions");
    bar.update(static_cast<double>(settle_steps + done) / std::max<long>(total, 1), det.str());
  }
  bar.finish();
  if (!ctx.checkpoint_to.empty()) write_checkpoint(eng, ctx.checkpoint_to);

  // Random mixing on the same boxes: relabel the final particles at random, keeping the counts.
  double is_rand = kNaN, is_rand_sd = kNaN;
  {
    const int K = static_cast<int>(c.integer("tumbler.random_mixing_samples"));
    std::vector<double> vals;
    std::vector<std::uint8_t> lab = sp;
    for (int k = 0; k < K; ++k) {
      for (long q = N - 1; q > 0; --q) std::swap(lab[q], lab[rng.index(q + 1)]);
      vals.push_back(intensity_now(last_frame, lab, nullptr).first.IS);
    }
    double m = 0;
    for (double v : vals) m += v;
    m /= vals.size();
    double var = 0;
    for (double v : vals) var += (v - m) * (v - m);
    is_rand = m;
    is_rand_sd = vals.size() > 1 ? std::sqrt(var / (vals.size() - 1)) : kNaN;
  }
  const Plateau pl = detect_plateau(ts, IS);
  const Plateau pth = detect_plateau(ts, theta_s);

  // Layer: depth where the mean downstream speed first turns negative (the bed moves upstream
  // under the chord), and the slope du/dy over its middle 60 %.
  std::vector<double> ly, lu;
  for (int k = 0; k < nlb; ++k)
    if (lay_n[k] > 0) {
      ly.push_back((k + 0.5) * bin);
      lu.push_back(lay_u[k] / lay_n[k]);
    }
  double delta = kNaN, gd = kNaN, gd_se = kNaN, u_surf = kNaN;
  for (std::size_t k = 0; k + 1 < lu.size(); ++k) {
    if (k == 0) u_surf = lu[0];
    if (lu[k] > 0 && lu[k + 1] <= 0) {
      delta = ly[k] + (ly[k + 1] - ly[k]) * lu[k] / (lu[k] - lu[k + 1]);
      break;
    }
  }
  if (std::isfinite(delta)) {
    std::vector<double> yy, uu;
    for (std::size_t k = 0; k < ly.size(); ++k)
      if (ly[k] >= 0.2 * delta && ly[k] <= 0.8 * delta) {
        yy.push_back(-ly[k]);
        uu.push_back(lu[k]);
      }
    if (yy.size() >= 2) {
      const LinearFit lf = fit_line(yy, uu);
      gd = lf.slope;
      gd_se = lf.slope_se;
    }
  }

  out.write("/tumbler/series/t", ts, "s", "time since rotation started");
  out.write("/tumbler/series/IS", IS, "-", "intensity of segregation on the continuum boxes (Eq. 3-20)");
  out.write("/tumbler/series/IS_normalized", ISn, "-", "IS / sqrt(<C>(1-<C>))");
  out.write("/tumbler/series/C_mean", Cmean, "-", "mean box concentration of species 1");
  out.write("/tumbler/series/dynamic_angle", theta_s, "deg", "angle of the fitted free surface");
  out.write("/tumbler/series/boxes_used", used_boxes, "-", "boxes holding enough solid to have a concentration");
  out.write("/tumbler/boxes/final_concentration", box_c_last, "-", "species-1 volume fraction per box at the end");
  std::vector<double> bc_x, bc_y, bc_a;
  for (const auto& b : grid->boxes()) {
    bc_x.push_back(b.cx);
    bc_y.push_back(b.cy);
    bc_a.push_back(b.area);
  }
  out.write("/tumbler/boxes/cx", bc_x, "m", "box square centre, surface frame");
  out.write("/tumbler/boxes/cy", bc_y, "m", "box square centre, surface frame");
  out.write("/tumbler/boxes/area", bc_a, "m^2", "exact box area");
  out.write("/tumbler/layer/depth", ly, "m", "depth below the free surface at its centre");
  out.write("/tumbler/layer/u", lu, "m/s", "mean downstream velocity (strip of +-2 d about the chord centre)");

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  nlohmann::json j;
  j["fill"] = fill;
  j["phi_bed"] = phi_bed;
  j["boxes"] = static_cast<long>(nb);
  j["box_size"] = a_box;
  j["froude"] = Fr;
  j["IS_initial"] = IS.empty() ? kNaN : IS.front();
  j["IS_final"] = IS.empty() ? kNaN : IS.back();
  j["IS_normalized_final"] = ISn.empty() ? kNaN : ISn.back();
  j["IS_steady"] = pl.found ? pl.mean : kNaN;
  j["IS_steady_sd"] = pl.found ? pl.stddev : kNaN;
  j["IS_steady_window"] = {pl.t_start, pl.t_end};
  j["IS_random_mixing"] = is_rand;
  j["IS_random_mixing_sd"] = is_rand_sd;
  j["dynamic_angle"] = pth.found ? pth.mean : kNaN;
  j["dynamic_angle_sd"] = pth.found ? pth.stddev : kNaN;
  j["layer_thickness"] = delta;
  j["layer_shear_rate"] = gd;
  j["layer_shear_rate_se"] = gd_se;
  j["surface_speed"] = u_surf;
  j["revolutions"] = (eng.time() - t_rot0) / T_rev;
  j["dt"] = dt;
  j["dt_rayleigh"] = eng.time_step_estimate().rayleigh;
  j["dt_hertz"] = eng.time_step_estimate().hertz;
  j["steps"] = eng.step_count();
  j["particles"] = N;
  j["wall_particles"] = static_cast<long>(wall.size());
  j["wall_time"] = wall_s;
  j["stiffness_factor"] = factor;
  j["units"] = {{"box_size", "m"}, {"dynamic_angle", "deg"}, {"dynamic_angle_sd", "deg"}, {"layer_thickness", "m"},
                {"layer_shear_rate", "1/s"}, {"surface_speed", "m/s"}, {"dt", "s"}, {"wall_time", "s"}};
  j["warnings"] = warnings;
  return j;
}

const SceneRegistry::Registration reg({"tumbler",
                                        "rotating drum (rolling regime): particle wall, optional baffle; IS on the "
                                        "continuum boxes, dynamic angle, flowing layer",
                                        declare, run});

}  // namespace
}  // namespace segflow::dem::scenes
