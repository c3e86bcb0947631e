#include "dem/scenes/tumbler/build.hpp"

#include <algorithm>
#include <cmath>

#include "dem/scenes/probes.hpp"

namespace segflow::dem::scenes::tumbler {
namespace {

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

}  // namespace

namespace {

// Sites of the loose body-centred lattice inside R - d_max/2 from height y0 up, at most `want`
// (fewer when the drum is full). Along z only the same-layer spacing must stay >= s (the shifted
// layers are then still >= d_max apart), so the thin slice is used.
std::vector<Vec3> lattice_sites(const Spec& sp, double y0, std::size_t want) {
  const double R = sp.R, dmax = sp.dmax;
  const double s = 1.08 * dmax;
  const double a_l = 2.0 * s / std::sqrt(3.0);
  const int nzl = std::max(1, static_cast<int>(std::floor(sp.Lz / s)));
  const double slz = sp.Lz / nzl;
  std::vector<Vec3> sites;
  for (int l = 0; sites.size() < want; ++l) {
    const double y = y0 + l * 0.5 * a_l;
    if (y > R - 0.6 * dmax) break;
    const double sh = (l % 2) ? 0.5 : 0.0;
    const double half = std::sqrt(std::max(0.0, std::pow(R - 0.6 * dmax, 2) - y * y));
    const int nx = static_cast<int>(std::floor(2.0 * half / a_l));
    for (int i = 0; i < nx + 1 && sites.size() < want; ++i) {
      const double x = -half + (i + sh + 0.25) * a_l;
      if (std::abs(x) > half) continue;
      for (int k = 0; k < nzl && sites.size() < want; ++k) sites.push_back({x, y, (k + 0.5 + sh) * slz});
    }
  }
  return sites;
}

double lattice_bottom(const Spec& s) { return -s.R + 0.6 * s.dmax + 0.02 * s.d; }

// An engine with the drum's wall and the first x.size() bed particles, initialised.
Drum drum_with(const Case& c, const Spec& s, const std::vector<Vec3>& x, const std::vector<double>& dia,
               const std::vector<std::uint8_t>& sp, std::vector<std::string>& warnings) {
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
  dr.sp.assign(sp.begin(), sp.begin() + static_cast<long>(x.size()));
  dr.ids.resize(x.size());
  for (std::size_t q = 0; q < x.size(); ++q)
    dr.ids[q] = dr.eng->add_particle(x[q], 0.5 * dia[q] * (sp[q] ? s.d2 : s.d), sp[q] ? 1 : 0);
  auto more = dr.eng->initialize();
  warnings.insert(warnings.end(), more.begin(), more.end());
  return dr;
}

// tumbler.filling = "poured": the lattice holds about fill 0.52 of the drum at most (582 sites at
// R = 10 d, a 3 d slice), so the bed is poured in batches. Each batch takes the lattice sites from
// one d_max above the highest settled particle; the drum so far settles at rest for
// tumbler.settle_time, and the next batch goes above it; the last batch settles in the run's own
// settling phase. Particles keep their order (batch by batch, bottom up): a restart rebuilds the
// same ones and its checkpoint then sets their state. Fails naming tumbler.particles when no site
// is left above the settled bed.
std::vector<Vec3> poured_sites(const Case& c, const Spec& s, const std::vector<double>& dia,
                               const std::vector<std::uint8_t>& sp) {
  const std::size_t N = static_cast<std::size_t>(s.N);
  std::vector<Vec3> x = lattice_sites(s, lattice_bottom(s), N);
  for (int batch = 1; x.size() < N; ++batch) {
    std::vector<std::string> ignored;  // the final drum reports the engine's warnings
    Drum tmp = drum_with(c, s, x, dia, sp, ignored);
    tmp.eng->run(std::lround(c.real("tumbler.settle_time") / tmp.eng->dt()));
    double ymax = -s.R;
    for (std::size_t q = 0; q < x.size(); ++q) {
      x[q] = tmp.eng->positions()[tmp.ids[q]];
      ymax = std::max(ymax, x[q].y);
    }
    const std::vector<Vec3> more = lattice_sites(s, ymax + s.dmax, N - x.size());
    if (more.empty())
      c.fail("tumbler.particles", "poured fill: after batch " + std::to_string(batch) + " no lattice site is left above the "
                                      "settled bed; about " + std::to_string(x.size()) + " particles fit the drum");
    x.insert(x.end(), more.begin(), more.end());
  }
  return x;
}

}  // namespace

std::vector<Vec3> fill_sites(const Case& c, const Spec& sp) {
  const std::size_t N = static_cast<std::size_t>(sp.N);
  if (c.str("tumbler.filling") == "poured") {
    // Checked before building: the solid volume must fit the drum at random close packing.
    const double v = M_PI / 6.0 * std::pow(sp.dmax / (1.0 + sp.p), 3);  // the larger species' mean volume: a bound
    const double room = 0.64 * M_PI * std::pow(sp.R - 0.5 * sp.dmax, 2) * sp.Lz;
    if (static_cast<double>(N) * v > room)
      c.fail("tumbler.particles", "poured fill: " + std::to_string(N) + " particles exceed the drum's volume at random close "
                                      "packing (about " + std::to_string(static_cast<long>(room / v)) + ")");
    return lattice_sites(sp, lattice_bottom(sp), N);  // the first batch
  }
  std::vector<Vec3> sites = lattice_sites(sp, lattice_bottom(sp), N);
  if (sites.size() < N)
    c.fail("tumbler.particles", "too many particles for the drum: at most " + std::to_string(sites.size()) +
                                    " fit the loose filling lattice (raise tumbler.radius or tumbler.depth, or pour: "
                                    "tumbler.filling = \"poured\")");
  return sites;
}

Drum build_drum(const Case& c, const Spec& s, Rng& rng, std::vector<std::string>& warnings) {
  std::vector<double> dia(s.N);
  for (long q = 0; q < s.N; ++q) dia[q] = draw_diameter(rng, 1.0, s.p);
  const std::vector<std::uint8_t> sp = assign_species(c, s, dia, rng);
  const std::vector<Vec3> sites = c.str("tumbler.filling") == "poured" ? poured_sites(c, s, dia, sp) : fill_sites(c, s);
  return drum_with(c, s, sites, dia, sp, warnings);
}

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

}  // namespace segflow::dem::scenes::tumbler
