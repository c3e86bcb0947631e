// Scene `shear_cell`: the thesis' wall-driven plane shear cell (Ch. 4 §4.2, Ch. 6 §6.2, Ch. 7 §7.2;
// src/physics.md §6). y is the gradient (segregation) axis and points up; x (flow) and z are periodic.
//   - Bottom and top walls: layers of frozen / rigidly moving particles at 0.8 d spacing (no bulk
//     particle or r >= 0.13 d intruder fits through), jittered in y for roughness, with fins
//     (rows of wall particles along z) so that the shear is homogeneous (thesis §4.2).
//   - Constant pressure: the top wall is a driven rigid body (mass M, free along y only) pushed
//     by P*A; constant volume: it descends at a fixed speed to the set gap and stays there,
//     and P is measured.
//   - Modified gravity: only the intruders feel a body force, (rho_i - rho_bulk) V g for density
//     intruders or their weight rho_i V g for size intruders (thesis §4.2, §6.2); or full gravity.
//   - Eight intruders placed at random in the upper (sinking) or lower (rising) part of the bed.
// Every measurement is a time series in /shear_cell/series plus a steady-window mean with its
// batch-means standard error (attributes steady_mean / steady_se, and the JSON).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <tuple>
#include <utility>

#include "measure/intensity.hpp"
#include "dem/checkpoint.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "dem/scenes/probes.hpp"
#include "dem/scenes/scene_common.hpp"
#include "io/progress.hpp"

namespace segflow::dem::scenes {
namespace {

void declare(Schema& s) {
  s.add_table_doc("shear", "plane shear cell (thesis Ch. 4, 6, 7): geometry, boundary condition, run length");
  s.add(string_key("shear.boundary", std::string("pressure"), {"pressure", "volume"},
                   "pressure: the top wall is pushed by P*A (CP); volume: fixed gap, P measured (CV)"));
  s.add(real_key("shear.pressure", "Pa", 117.0, 0.0, 1e9, "confining pressure P on the top wall (CP)", true));
  s.add(real_key("shear.wall_velocity", "m/s", 1.0, 0.0, 100.0, "top-wall speed U along x (thesis 0.1-4 m/s)", true));
  s.add(real_key("shear.depth", "d", 15.0, 4.0, 200.0,
                 "nominal bed depth between the wall surfaces, in bulk diameters; sets the particle count with fill_phi"));
  s.add(real_key("shear.cv_depth", "d", 0.0, 0.0, 200.0, "CV only: the fixed gap in bulk diameters (0 = depth)"));
  s.add(real_key("shear.fill_phi", "-", 0.58, 0.3, 0.7, "packing fraction assumed to size the bed (N = fill_phi A depth / V)"));
  s.add(real_key("shear.length_x", "d", 8.0, 3.0, 200.0, "periodic length along the flow, in bulk diameters"));
  s.add(real_key("shear.length_z", "d", 6.0, 3.0, 200.0, "periodic length across the flow, in bulk diameters"));
  s.add(real_key("shear.polydispersity", "-", 0.1, 0.0, 0.5,
                 "bulk diameters uniform in d(1-p, 1+p), against crystallisation (thesis: 10-20 %)"));
  s.add(string_key("shear.gravity", std::string("modified"), {"modified", "full"},
                   "modified: only intruders feel a body force; full: every free particle feels g"));
  s.add(real_key("shear.g", "m/s^2", 9.81, 0.0, 1e3, "gravitational acceleration", true));
  s.add(int_key("shear.fins", 2, 0, 50, "fins per wall (rows of wall particles along z)"));
  s.add(real_key("shear.fin_height", "d", 1.5, 0.0, 10.0, "fin height above the wall surface, in bulk diameters"));
  s.add(real_key("shear.lid_mass", "kg", 0.0, 0.0, 1e6, "CP top-wall mass (0 = P A / g, a lid whose weight would give P)"));
  s.add(real_key("shear.lid_damping", "-", 1.0, 0.0, 1e3,
                 "CP: viscous damper on the top wall's vertical speed, c = value (M_lid + M_bed) U/H, against the slow "
                 "bounce of bed and lid; its mean force c <v_lid> vanishes once the gap is steady"));
  s.add(real_key("shear.strain", "-", 40.0, 0.0, 1e6, "total shear strain U t / H", true));
  s.add(real_key("shear.settle_strain", "-", 5.0, 0.0, 1e6, "strain before the steady window may start"));
  s.add(real_key("shear.compress_strain", "-", 4.0, 0.0, 1e3,
                 "strain over which the top wall is lowered at a fixed speed to the gap (CV) or until it carries P A (CP)", true));
  s.add(real_key("shear.sample_strain", "-", 0.05, 0.0, 10.0, "strain between samples of the time series", true));
  s.add(real_key("shear.core_margin", "d", 3.0, 0.0, 50.0,
                 "the homogeneously sheared core excludes this distance from each wall surface (fins, layering)"));
  s.add(real_key("shear.bin_width", "d", 1.0, 0.05, 10.0, "bin width of the velocity profile"));
  s.add(int_key("shear.seed", 1, 0, 2147483647, "random seed: bed, intruder placement, initial velocities"));
  s.add(real_key("shear.batches", "-", 8.0, 2.0, 100.0, "batches for the batch-means standard error"));
  s.add(string_key("shear.series_csv", std::string(""), {}, "also write the time series to this CSV file (\"\" = no)"));

  s.add_table_doc("intruder", "the intruders (thesis: eight, differing in density, size or wetness)");
  s.add(int_key("intruder.count", 8, 0, 10000, "number of intruders"));
  s.add(real_key("intruder.d_ratio", "-", 1.0, 0.2, 4.0, "intruder diameter / bulk diameter r (thesis 0.35-1)"));
  s.add(string_key("intruder.force", std::string("auto"), {"auto", "net", "weight", "none"},
                   "modified gravity: net = (rho_i - rho_bulk) V g, weight = rho_i V g, auto = net if the densities differ else weight"));
  s.add(string_key("intruder.placement", std::string("auto"), {"auto", "upper", "lower"},
                   "where they start: auto = upper part if they sink, lower part if they rise"));
  s.add(real_key("intruder.fit_from_strain", "-", 4.0, 0.0, 1e6, "strain before the segregation-velocity fit may start"));
  s.add(real_key("intruder.min_fit_strain", "-", 0.5, 0.0, 1e6,
                 "an intruder's in-core track must last this strain to enter the fit"));
  s.add(real_key("intruder.window_strain", "-", 10.0, 0.0, 1e6,
                 "second estimator: each intruder's slope of y(t) over this strain from fit_from_strain, in the core "
                 "or not (no selection of tracks, unbiased when diffusion dominates the drift); 0 = off"));
  declare_material_table(s, "intruder", "intruder material");
  declare_stiffness(s);
}

struct Series {
  std::string name, unit, doc;
  std::vector<double> v;
};

// Written at the end of a finished run only (no partial output).
void write_series_csv(const Case& c, const std::string& key, const std::vector<Series>& S) {
  const std::string path = c.str(key);
  const std::string tmp = path + ".tmp";
  std::ofstream f(tmp);
  if (!f) c.fail(key, "cannot write '" + path + "'");
  for (std::size_t k = 0; k < S.size(); ++k) f << (k ? "," : "") << S[k].name << "[" << S[k].unit << "]";
  f << "\n";
  f.precision(9);
  for (std::size_t r = 0; r < S[0].v.size(); ++r) {
    for (std::size_t k = 0; k < S.size(); ++k) f << (k ? "," : "") << S[k].v[r];
    f << "\n";
  }
  f.close();
  std::filesystem::rename(tmp, path);
}

// ---------------------------------------------------------------------------------------------
// Phases of a run: read the case (Spec), plan the lattices (Plan), build the cell (Cell), then
// drive it (compaction, then shear) while sampling into a Record, and report. A checkpoint keeps
// the Record and the lid control with the engine, so a restarted run continues every series.

// Everything the run reads from the case, checked, with the numbers derived from it.
struct Spec {
  double d = 0, p = 0, factor = 0;
  Material bulk, intr, wall;
  bool cp = true, modified = true;
  double g = 0, P_set = 0, U = 0, depth = 0, cv_depth = 0, Lx = 0, Lz = 0, margin = 0, fin_h = 0;
  int n_fins = 0, n_intr = 0, batches = 0;
  double r_ratio = 0, strain_total = 0, lid_mass = 0;
  double H_nom = 0, gamma_nom = 0, A = 0, di = 0, Vi = 0;
  long n_bulk = 0;
  double f_intr = 0.0;  // intruder body force along +y under modified gravity, N
  std::string place;    // "upper" | "lower"
};

void check_spec(const Case& c, const Spec& s) {
  if (2.0 * s.margin >= std::min(s.depth, s.cp ? s.depth : s.cv_depth) - s.d)
    c.fail("shear.core_margin", "the core must keep at least 1 d: 2 core_margin < depth - 1 (here depth = " +
                                    std::to_string(c.real("shear.depth")) + " d)");
  if (c.real("shear.settle_strain") >= s.strain_total)
    c.fail("shear.settle_strain", "must be below shear.strain (" + std::to_string(s.strain_total) + ")");
  if (s.fin_h >= 0.5 * s.depth) c.fail("shear.fin_height", "fins must stay below half the bed depth");
  if (c.real("shear.length_x") < 2.0 * (1 + s.p) * std::max(1.0, s.r_ratio) + 0.5)
    c.fail("shear.length_x", "too short for the periodic minimum image with these particle sizes");
  // The engine's minimum image needs each periodic length >= 2 (2 r_max + skin).
  const double r_max = 0.5 * std::max(s.d * (1 + s.p), s.r_ratio * s.d);
  const double r_min = 0.5 * std::min(s.d, s.r_ratio * s.d);  // an upper bound (the walls have d)
  const double skin = c.real("dem.skin") > 0 ? c.real("dem.skin") : 0.2 * r_min;
  const double need = 2.0 * (2.0 * r_max + skin);
  for (const char* k : {"shear.length_x", "shear.length_z"})
    if (c.real(k) * s.d < need)
      c.fail(k, "the periodic length must be at least twice the interaction range 2 r_max + skin, here " +
                    std::to_string(need / s.d) + " d");
}

Spec read_spec(const Case& c) {
  Spec s;
  s.d = c.real("particle.d");
  s.p = c.real("shear.polydispersity");
  s.factor = c.real("stiffness.factor");
  s.bulk = apply_stiffness(material_from(c, "material"), s.factor);
  s.intr = apply_stiffness(material_like(c, "intruder"), s.factor);
  s.wall = s.bulk;
  s.wall.name = "wall";
  s.cp = c.str("shear.boundary") == "pressure";
  s.modified = c.str("shear.gravity") == "modified";
  s.g = c.real("shear.g");
  s.P_set = c.real("shear.pressure");
  s.U = c.real("shear.wall_velocity");
  s.depth = c.real("shear.depth") * s.d;
  s.cv_depth = (c.real("shear.cv_depth") > 0 ? c.real("shear.cv_depth") : c.real("shear.depth")) * s.d;
  s.Lx = c.real("shear.length_x") * s.d;
  s.Lz = c.real("shear.length_z") * s.d;
  s.margin = c.real("shear.core_margin") * s.d;
  s.fin_h = c.real("shear.fin_height") * s.d;
  s.n_fins = static_cast<int>(c.integer("shear.fins"));
  s.n_intr = static_cast<int>(c.integer("intruder.count"));
  s.r_ratio = c.real("intruder.d_ratio");
  s.strain_total = c.real("shear.strain");
  s.lid_mass = c.real("shear.lid_mass");
  s.batches = static_cast<int>(c.real("shear.batches"));
  check_spec(c, s);
  s.H_nom = s.cp ? s.depth : s.cv_depth;
  s.gamma_nom = s.U / s.H_nom;  // 1/s
  s.A = s.Lx * s.Lz;
  const double Vbar = M_PI / 6.0 * s.d * s.d * s.d * (1.0 + s.p * s.p);  // <d^3> of uniform d(1 +- p)
  s.di = s.r_ratio * s.d;
  s.Vi = M_PI / 6.0 * s.di * s.di * s.di;
  s.n_bulk = std::max<long>(1, std::lround((c.real("shear.fill_phi") * s.A * s.depth - s.n_intr * s.Vi) / Vbar));
  // Intruder body force under modified gravity (thesis §4.2: net force on the heavy ones only);
  // under full gravity the engine applies m g to every free particle.
  std::string fmode = c.str("intruder.force");
  if (fmode == "auto") fmode = s.intr.rho != s.bulk.rho ? "net" : "weight";
  if (s.modified) {
    if (fmode == "net") s.f_intr = -(s.intr.rho - s.bulk.rho) * s.Vi * s.g;
    else if (fmode == "weight") s.f_intr = -s.intr.rho * s.Vi * s.g;
  }
  const bool rising = s.modified ? s.f_intr > 0.0 : (s.intr.rho < s.bulk.rho);
  s.place = c.str("intruder.placement");
  if (s.place == "auto") s.place = rising ? "lower" : "upper";
  return s;
}

// The wall lattices (spacing ~0.8 d) and the loose body-centred fill lattice (nearest neighbours
// 1.08 d_max apart, phi ~ 0.4) above the bottom fins: square layers of side a, a/2 apart, every
// other layer shifted by (a/2, a/2).
struct Plan {
  double dw = 0;
  int nwx = 0, nwz = 0;
  double ax = 0, az = 0, jitter = 0;
  int n_fin_layers = 0;
  double fin_step = 0, y_b = 0;  // y_b: bottom wall surface (centres at 0)
  double dmax = 0, s = 0;
  int nlx = 0, nlz = 0;          // half spacings (even, so that the shifted layers stay periodic)
  double slx = 0, slz = 0, layer_dy = 0;
  long n_total = 0, per_layer = 0, layers = 0;
  double y_fill0 = 0, y_fill1 = 0, y_t0 = 0, y_lid_c0 = 0, y_t_target = 0;
};

Plan plan_cell(const Spec& sp) {
  Plan g;
  g.dw = sp.d;
  g.nwx = std::max(3, static_cast<int>(std::ceil(sp.Lx / (0.8 * g.dw))));
  g.nwz = std::max(3, static_cast<int>(std::ceil(sp.Lz / (0.8 * g.dw))));
  g.ax = sp.Lx / g.nwx;
  g.az = sp.Lz / g.nwz;
  g.jitter = 0.15 * g.dw;
  g.n_fin_layers = sp.fin_h > 0 ? static_cast<int>(std::ceil(sp.fin_h / (0.8 * g.dw))) : 0;
  g.fin_step = g.n_fin_layers > 0 ? sp.fin_h / g.n_fin_layers : 0.0;
  g.y_b = 0.5 * g.dw;
  g.dmax = std::max(sp.d * (1 + sp.p), sp.di);
  g.s = 1.08 * g.dmax;
  const double a_l = 2.0 * g.s / std::sqrt(3.0);
  g.nlx = 2 * std::max(1, static_cast<int>(std::floor(sp.Lx / a_l)));
  g.nlz = 2 * std::max(1, static_cast<int>(std::floor(sp.Lz / a_l)));
  g.slx = sp.Lx / g.nlx;
  g.slz = sp.Lz / g.nlz;
  g.layer_dy = 0.5 * a_l;
  g.n_total = sp.n_bulk + sp.n_intr;
  g.per_layer = static_cast<long>(g.nlx / 2) * (g.nlz / 2);
  g.layers = (g.n_total + g.per_layer - 1) / g.per_layer;
  g.y_fill0 = g.y_b + sp.fin_h + 0.5 * g.s + 0.02 * sp.d;
  g.y_fill1 = g.y_fill0 + (g.layers - 1) * g.layer_dy;
  g.y_t0 = g.y_fill1 + 0.5 * g.s + sp.fin_h + 0.02 * sp.d;  // top wall surface at start
  g.y_lid_c0 = g.y_t0 + 0.5 * g.dw;
  g.y_t_target = g.y_b + sp.cv_depth;
  return g;
}

// The built cell. The lid is one motion group: lowered at a fixed speed first (a controlled
// compaction), then (CP) a driven body pushed by P A, or (CV) held at the set gap.
struct Cell {
  std::unique_ptr<Engine> eng;
  std::vector<int> bottom, lid, bulk_ids, intr_ids;
  int lid_group = -1, lid_ref = -1;
  double lid_y_start = 0, lid_ref_offset = 0, lid_mass = 0;
  std::vector<std::uint8_t> is_bulk, is_intr, is_free;
  std::vector<std::string> warnings;
  double top_surface(const Plan& g) const {
    return eng->positions()[lid_ref].y - lid_ref_offset - 0.5 * g.dw;
  }
};

// Bottom layer and fins (frozen), lid layer and fins (one motion group), and the floor behind.
void add_walls(Cell& cell, const Spec& sp, const Plan& g, Rng& rng) {
  Engine& eng = *cell.eng;
  for (int i = 0; i < g.nwx; ++i)
    for (int k = 0; k < g.nwz; ++k)
      cell.bottom.push_back(
          eng.add_particle({(i + 0.5) * g.ax, rng.uniform(-g.jitter, g.jitter), (k + 0.5) * g.az}, 0.5 * g.dw, 2));
  for (int f = 0; f < sp.n_fins; ++f) {
    const double xf = (f + 0.25) * sp.Lx / sp.n_fins;
    for (int k = 0; k < g.nwz; ++k)
      for (int j = 1; j <= g.n_fin_layers; ++j)
        cell.bottom.push_back(eng.add_particle({xf, j * g.fin_step, (k + 0.5) * g.az}, 0.5 * g.dw, 2));
  }
  // A CV gap larger than the loose fill: the lid starts at the gap directly.
  cell.lid_y_start = (!sp.cp && g.y_t_target > g.y_t0) ? g.y_t_target + 0.5 * g.dw : g.y_lid_c0;
  for (int i = 0; i < g.nwx; ++i)
    for (int k = 0; k < g.nwz; ++k)
      cell.lid.push_back(eng.add_particle(
          {(i + 0.5) * g.ax, cell.lid_y_start + rng.uniform(-g.jitter, g.jitter), (k + 0.5) * g.az}, 0.5 * g.dw, 2));
  for (int f = 0; f < sp.n_fins; ++f) {
    const double xf = (f + 0.75) * sp.Lx / sp.n_fins;
    for (int k = 0; k < g.nwz; ++k)
      for (int j = 1; j <= g.n_fin_layers; ++j)
        cell.lid.push_back(eng.add_particle({xf, cell.lid_y_start - j * g.fin_step, (k + 0.5) * g.az}, 0.5 * g.dw, 2));
  }
  for (int i : cell.bottom) eng.set_motion(i, Motion::Frozen);
  MotionGroup lg;
  lg.velocity = {sp.U, 0.0, 0.0};
  cell.lid_mass = sp.lid_mass > 0.0 ? sp.lid_mass : sp.P_set * sp.A / sp.g;
  lg.mass = cell.lid_mass;
  lg.dof = {0.0, 1.0, 0.0};
  lg.applied_force = {0.0, -sp.P_set * sp.A, 0.0};
  cell.lid_group = eng.add_motion_group(lg);
  for (int i : cell.lid) eng.set_motion(i, Motion::Prescribed, cell.lid_group);
  Wall floor;  // behind the bottom layer: nothing leaves through it
  floor.kind = Wall::Kind::Plane;
  floor.point = {0.0, -0.5 * g.dw - g.jitter - 0.01 * g.dw, 0.0};
  floor.normal = {0.0, 1.0, 0.0};
  floor.material = 2;
  eng.add_wall(floor);
}

// Lattice sites, bottom up; the intruders take random sites in their band of the fill.
std::vector<Vec3> fill_sites(const Plan& g, Rng& rng) {
  std::vector<Vec3> sites;
  for (long l = 0; l < g.layers; ++l)
    for (int i = 0; i < g.nlx / 2; ++i)
      for (int k = 0; k < g.nlz / 2; ++k) {
        const double sh = (l % 2) ? 1.0 : 0.0;  // body-centre shift of odd layers
        sites.push_back({(2 * i + 0.5 + sh) * g.slx + rng.uniform(-0.03, 0.03) * g.s, g.y_fill0 + l * g.layer_dy,
                         (2 * k + 0.5 + sh) * g.slz + rng.uniform(-0.03, 0.03) * g.s});
      }
  // The last layer is only partly filled: keep a random subset of it.
  const long first_last = (g.layers - 1) * g.per_layer;
  for (long q = g.per_layer - 1; q > 0; --q) std::swap(sites[first_last + q], sites[first_last + rng.index(q + 1)]);
  sites.resize(g.n_total);
  return sites;
}

void add_bed(Cell& cell, const Case& c, const Spec& sp, const Plan& g, Rng& rng) {
  const std::vector<Vec3> sites = fill_sites(g, rng);
  const double band_lo = sp.place == "upper" ? 0.58 : 0.22, band_hi = sp.place == "upper" ? 0.78 : 0.42;
  std::vector<long> band;
  for (long q = 0; q < g.n_total; ++q) {
    const double fr = (sites[q].y - g.y_b) / (g.y_fill1 + 0.5 * g.layer_dy - g.y_b);
    if (fr >= band_lo && fr <= band_hi) band.push_back(q);
  }
  if (static_cast<long>(band.size()) < sp.n_intr)
    c.fail("intruder.count", "more intruders than lattice sites in their starting band");
  for (long q = static_cast<long>(band.size()) - 1; q > 0; --q) std::swap(band[q], band[rng.index(q + 1)]);
  std::vector<std::uint8_t> is_intr_site(g.n_total, 0);
  for (int q = 0; q < sp.n_intr; ++q) is_intr_site[band[q]] = 1;
  const double h_fill = g.y_fill1 - g.y_fill0 + g.layer_dy;
  const double U = sp.U;
  for (long q = 0; q < g.n_total; ++q) {
    const Vec3 x = sites[q];
    const Vec3 v{U * std::clamp((x.y - g.y_b) / h_fill, 0.0, 1.0) + 0.05 * U * rng.normal(), 0.05 * U * rng.normal(),
                 0.05 * U * rng.normal()};
    if (is_intr_site[q]) {
      const int id = cell.eng->add_particle(x, 0.5 * sp.di, 1, v);
      cell.eng->set_external_force(id, {0.0, sp.f_intr, 0.0});
      cell.intr_ids.push_back(id);
    } else {
      cell.bulk_ids.push_back(cell.eng->add_particle(x, 0.5 * draw_diameter(rng, sp.d, sp.p), 0, v));
    }
  }
}

Cell build_cell(const Case& c, const Spec& sp, const Plan& g) {
  Rng rng(static_cast<std::uint64_t>(c.integer("shear.seed")) * 0x9E3779B97F4A7C15ull + 17);
  Domain dom;
  dom.lo = {0.0, -1.0 * sp.d, 0.0};
  dom.hi = {sp.Lx, std::max(g.y_lid_c0, g.y_t_target + 0.5 * g.dw) + 2.0 * sp.d, sp.Lz};
  dom.periodic = {true, false, true};
  EngineConfig cfg = engine_config_from(c);
  cfg.gravity = sp.modified ? Vec3{} : Vec3{0.0, -sp.g, 0.0};
  // Collision speeds in dense shear are ~ gamma_dot d (neighbours), not U: the Hertz-time
  // criterion uses twice that (or the free-fall speed, if larger).
  cfg.v_char = std::max(2.0 * sp.gamma_nom * g.dmax, std::sqrt(sp.g * sp.d));
  Cell cell;
  cell.eng = std::make_unique<Engine>(dom, std::vector<Material>{sp.bulk, sp.intr, sp.wall}, cfg);
  add_walls(cell, sp, g, rng);
  add_bed(cell, c, sp, g, rng);
  cell.warnings = cell.eng->initialize();
  const std::size_t N = cell.eng->size();
  cell.is_bulk.assign(N, 0);
  cell.is_intr.assign(N, 0);
  cell.is_free.assign(N, 0);
  for (int i : cell.bulk_ids) cell.is_bulk[i] = cell.is_free[i] = 1;
  for (int i : cell.intr_ids) cell.is_intr[i] = cell.is_free[i] = 1;
  cell.lid_ref = cell.lid.front();
  cell.lid_ref_offset = cell.eng->positions()[cell.lid_ref].y - cell.lid_y_start;  // its jitter
  return cell;
}

// What the run accumulates: the time series, the intruder heights with the core edges of each
// sample, and the steady-window profile sums over fixed bins from the bottom surface up.
struct Record {
  std::vector<Series> S = {
      {"t", "s", "time", {}},
      {"strain", "-", "U t / H_nominal", {}},
      {"gap", "m", "distance between the wall surfaces H", {}},
      {"pressure_top", "Pa", "normal stress on the top wall, F_y/A", {}},
      {"pressure_bottom", "Pa", "normal stress on the bottom wall, -F_y/A", {}},
      {"shear_stress_top", "Pa", "shear stress on the top wall, -F_x/A", {}},
      {"shear_stress_bottom", "Pa", "shear stress on the bottom wall, F_x/A", {}},
      {"mu_eff", "-", "tau/P on the top wall (src/physics.md §6)", {}},
      {"phi", "-", "solid fraction of the core slab (exact sphere-slab volumes)", {}},
      {"z", "-", "mean contacts per bulk particle in the core (rattlers included)", {}},
      {"z_nonrattler", "-", "mean contacts per non-rattler bulk particle in the core, rattler contacts removed", {}},
      {"rattler_fraction", "-", "fraction of core bulk particles that are rattlers (< 2 contacts, iterated)", {}},
      {"z_intruder", "-", "mean contacts per intruder in the core", {}},
      {"temperature", "m^2/s^2", "granular temperature 1/3 <|v - v_mean(y)|^2> of core bulk particles", {}},
      {"shear_rate", "1/s", "local shear rate: slope of the binned v_x(y) over the core", {}},
      {"pressure_core", "Pa", "normal stress sigma_yy in the core (method of planes, contact + kinetic)", {}},
      {"shear_stress_core", "Pa", "shear stress tau_xy in the core (method of planes, contact + kinetic)", {}},
      {"mu_core", "-", "tau_xy / sigma_yy in the core", {}},
      {"inertia_number", "-", "I = gamma_dot d sqrt(rho/P) from the sample's local values", {}},
      {"intruder_mean_y", "m", "mean intruder height above the bottom wall surface", {}},
      {"intruders_in_core", "-", "number of intruders in the core", {}},
  };
  std::vector<double> intr_y;  // samples x n_intr
  std::vector<double> core_lo, core_hi;
  double bw = 0;
  int n_bins = 0;
  std::vector<double> acc_count, acc_vx, acc_vol, acc_T, acc_Tn;
  double acc_samples = 0;

  Record(const Case& c, const Spec& sp, const Plan& g) {
    bw = c.real("shear.bin_width") * sp.d;
    n_bins = std::max(2, static_cast<int>(std::ceil((std::max(g.y_t0, g.y_t_target) - g.y_b) / bw)));
    for (auto* v : {&acc_count, &acc_vx, &acc_vol, &acc_T, &acc_Tn}) v->assign(n_bins, 0.0);
  }
  std::vector<double>& col(const std::string& n) {
    for (auto& x : S)
      if (x.name == n) return x.v;
    throw std::logic_error("series " + n);
  }
  void save(SceneState& st) const {
    for (const auto& x : S) st["series." + x.name] = x.v;
    st["intruder_y"] = intr_y;
    st["core_lo"] = core_lo;
    st["core_hi"] = core_hi;
    st["acc_count"] = acc_count;
    st["acc_vx"] = acc_vx;
    st["acc_vol"] = acc_vol;
    st["acc_T"] = acc_T;
    st["acc_Tn"] = acc_Tn;
    st["acc_samples"] = {acc_samples};
  }
  void load(const SceneState& st) {
    auto get = [&](const std::string& k) {
      auto it = st.find(k);
      return it == st.end() ? std::vector<double>{} : it->second;
    };
    for (auto& x : S) x.v = get("series." + x.name);
    intr_y = get("intruder_y");
    core_lo = get("core_lo");
    core_hi = get("core_hi");
    for (auto [v, k] : {std::pair{&acc_count, "acc_count"}, {&acc_vx, "acc_vx"}, {&acc_vol, "acc_vol"},
                        {&acc_T, "acc_T"}, {&acc_Tn, "acc_Tn"}}) {
      *v = get(k);
      if (static_cast<int>(v->size()) != n_bins) throw InputError(std::string("checkpoint: shear_cell state ") + k + " does not match the case");
    }
    acc_samples = get("acc_samples").at(0);
  }
};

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

// One sample of every series: wall stresses, core solid fraction, coordination, velocity profile,
// shear rate, temperature, core stress (method of planes) and the intruder heights.
void sample(const Cell& cell, const Spec& sp, const Plan& g, double t_settle, Record& rec) {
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
  const SlabStress ss = slab_stress(eng, gr, cell.is_free, pr, a, b, A);
  const double Pmid = ss.sigma_yy;
  double my = 0;
  int nin = 0;
  for (int i : cell.intr_ids) {
    my += x[i].y - y_b;
    rec.intr_y.push_back(x[i].y);
    nin += core_intr[i];
  }
  rec.core_lo.push_back(a);
  rec.core_hi.push_back(b);
  const double values[] = {eng.time(), eng.time() * sp.gamma_nom, H, Pt, Pb, taut, taub, Pt != 0 ? taut / Pt : kNaN,
                           phi, zb.z, zb.z_nonrattler, zb.rattler_fraction, zi.count > 0 ? zi.z : kNaN, T, gd, Pmid,
                           ss.tau_xy, ss.tau_xy / ss.sigma_yy,
                           Pmid > 0 && gd > 0 ? gd * sp.d * std::sqrt(sp.bulk.rho / Pmid) : kNaN,
                           sp.n_intr > 0 ? my / sp.n_intr : kNaN, static_cast<double>(nin)};
  static_assert(std::size(values) == 21);
  for (std::size_t k = 0; k < rec.S.size(); ++k) rec.S[k].v.push_back(values[k]);
  if (eng.time() >= t_settle) accumulate_profiles(cell, sp, g, pr, rec);
}

// The lid's control state: lowered at a fixed speed until the bed carries P A (CP, then driven)
// or the gap is reached (CV); a viscous damper on a driven lid.
struct LidControl {
  bool descending = false;
  double load_ema = 0.0, t_handover = kNaN, lid_c = 0.0;
  void save(SceneState& st) const { st["lid"] = {descending ? 1.0 : 0.0, load_ema, t_handover}; }
  void load(const SceneState& st, Cell& cell, const Spec& sp) {
    auto it = st.find("lid");
    if (it == st.end() || it->second.size() != 3) throw InputError("checkpoint: no shear_cell lid state");
    descending = it->second[0] != 0.0;
    load_ema = it->second[1];
    t_handover = it->second[2];
    cell.eng->motion_group(cell.lid_group).driven = sp.cp && !descending;
  }
};

LidControl start_lid(Cell& cell, const Spec& sp, const Plan& g, double t_compress) {
  LidControl lc;
  const double y_aim = sp.cp ? g.y_b + sp.depth : g.y_t_target;
  const double v_descend = g.y_t0 > y_aim ? (g.y_t0 - y_aim) / t_compress : 0.0;
  Engine& eng = *cell.eng;
  lc.descending = v_descend > 0;
  if (lc.descending) eng.motion_group(cell.lid_group).velocity = {sp.U, -v_descend, 0.0};
  if (sp.cp && !lc.descending) eng.motion_group(cell.lid_group).driven = true;
  lc.t_handover = lc.descending ? kNaN : eng.time();
  return lc;
}

double lid_damping(const Case& c, const Cell& cell, const Spec& sp) {
  const Engine& eng = *cell.eng;
  double bed_mass = 0;
  for (std::size_t i = 0; i < eng.size(); ++i)
    if (cell.is_free[i]) bed_mass += eng.masses()[i];
  return c.real("shear.lid_damping") * (cell.lid_mass + bed_mass) * sp.gamma_nom;  // kg/s
}

// One step with the lid control: the damper on a driven lid, and during compaction the check
// for the hand-over (CP: the bed carries P A; CV: the gap is reached).
void lid_step(Cell& cell, const Spec& sp, const Plan& g, LidControl& lc) {
  Engine& eng = *cell.eng;
  MotionGroup& G = eng.motion_group(cell.lid_group);
  // The damper stays on: without it this small cell's light lid and the bed enter a slow
  // large bounce at I > ~0.5 (README). It adds c <v_lid> to the mean load, zero once the gap
  // is steady; I and mu always use the stress measured in the core, not the set P.
  if (G.driven) G.applied_force.y = -sp.P_set * sp.A - lc.lid_c * G.velocity.y;
  eng.step();
  if (!lc.descending) return;
  Vec3 F, Fb;
  for (int i : cell.lid) F += eng.forces()[i];
  for (int i : cell.bottom) Fb += eng.forces()[i];
  // Load carried through the whole bed (the smaller of the two wall loads), smoothed over a
  // quarter strain so that collisions with the still-loose bed do not count (with stiff
  // particles a few steps are far shorter than a collision sequence).
  lc.load_ema += (std::min(F.y, -Fb.y) - lc.load_ema) * std::min(1.0, eng.dt() * sp.gamma_nom / 0.25);
  const double gap = cell.top_surface(g) - g.y_b;
  if (sp.cp && (lc.load_ema >= sp.P_set * sp.A || gap <= 0.5 * sp.depth)) {  // hand over, at rest in y
    lc.descending = false;
    G.driven = true;
    G.velocity = {sp.U, 0.0, 0.0};
    G.force = G.applied_force + F;
    lc.t_handover = eng.time();
  } else if (!sp.cp && cell.top_surface(g) <= g.y_t_target) {  // CV: stop at the set gap
    lc.descending = false;
    G.velocity = {sp.U, 0.0, 0.0};
    lc.t_handover = eng.time();
  }
}

// The run's step counts, from the case (a restart may extend shear.strain).
struct Schedule {
  long total_steps = 0, sample_steps = 0;
  double t_settle = 0, t_compress = 0;
};

Schedule schedule(const Case& c, const Spec& sp, double dt) {
  Schedule s;
  s.total_steps = std::max<long>(1, std::lround(sp.strain_total / sp.gamma_nom / dt));
  s.sample_steps = std::max<long>(1, std::lround(c.real("shear.sample_strain") / sp.gamma_nom / dt));
  s.t_settle = c.real("shear.settle_strain") / sp.gamma_nom;
  s.t_compress = c.real("shear.compress_strain") / sp.gamma_nom;
  return s;
}

// Compaction and shear up to the last step, sampling every sample_steps and at the end. Returns
// the record as it stood at the last regular sample, which is what a checkpoint keeps: a run
// restarted from it samples at the same steps as one that never stopped.
Record drive(Cell& cell, const Spec& sp, const Plan& g, const Schedule& sc, LidControl& lc, Record& rec,
             const SceneContext& ctx) {
  Engine& eng = *cell.eng;
  ProgressBar bar("shear cell", ctx.progress);
  Record regular = rec;
  while (eng.step_count() < sc.total_steps) {
    const long todo =
        std::min(sc.sample_steps - eng.step_count() % sc.sample_steps, sc.total_steps - eng.step_count());
    for (long k = 0; k < todo; ++k) lid_step(cell, sp, g, lc);
    const bool on_grid = eng.step_count() % sc.sample_steps == 0;
    if (!on_grid && !ctx.checkpoint_to.empty()) regular = rec;
    sample(cell, sp, g, sc.t_settle, rec);
    if (on_grid && !ctx.checkpoint_to.empty() && eng.step_count() >= sc.total_steps) regular = rec;
    std::ostringstream det;
    det.precision(3);
    det << "strain " << eng.time() * sp.gamma_nom << "/" << sp.strain_total;
    bar.update(static_cast<double>(eng.step_count()) / sc.total_steps, det.str());
  }
  bar.finish();
  return regular;
}

// --- report ---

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

struct IntruderFit {
  std::vector<double> slopes, slope_se, track_t0, track_t1, win_slopes;
  double ws = kNaN, ws_se = kNaN, ww = kNaN, ww_se = kNaN;
};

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
  const double I = gd.mean * sp.d * std::sqrt(sp.bulk.rho / Pc.mean);
  const double I_se = I * std::hypot(gd.se / gd.mean, 0.5 * Pc.se / Pc.mean);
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
    if (cell.is_free[i]) body += sp.modified ? (cell.is_intr[i] ? -sp.f_intr : 0.0) : eng.masses()[i] * sp.g;
  j["pressure_bottom_expected"] = Pt.mean + body / sp.A;
  j["pressure_core"] = Pc.mean;
  j["pressure_core_se"] = Pc.se;
  j["mu_core"] = steady["mu_core"]["mean"];
  j["mu_core_se"] = steady["mu_core"]["se"];
  j["gap"] = steady["gap"]["mean"];
  j["gap_se"] = steady["gap"]["se"];
  j["mu_eff"] = mu;
  j["mu_eff_se"] = mu_se;
  for (const char* k : {"phi", "z", "z_intruder", "temperature"}) {
    j[k] = steady[k]["mean"];
    j[std::string(k) + "_se"] = steady[k]["se"];
  }
  j["z_nonrattler"] = steady["z_nonrattler"]["mean"];
  j["rattler_fraction"] = steady["rattler_fraction"]["mean"];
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
  auto num_or_null = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  j["segregation_velocity"] = r.ws;  // signed dy/dt, m/s (< 0: sinking)
  j["segregation_velocity_se"] = r.ws_se;
  j["intruders_fitted"] = static_cast<long>(r.slopes.size());
  j["segregation_velocity_window"] = num_or_null(r.ww);
  j["segregation_velocity_window_se"] = num_or_null(r.ww_se);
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

nlohmann::json run(const Case& c, const SceneContext& ctx, Hdf5File& out) {
  const auto wall_t0 = std::chrono::steady_clock::now();
  const Spec sp = read_spec(c);
  const Plan g = plan_cell(sp);
  Cell cell = build_cell(c, sp, g);
  Record rec(c, sp, g);
  const Schedule sc = schedule(c, sp, cell.eng->dt());
  LidControl lc = start_lid(cell, sp, g, sc.t_compress);
  lc.lid_c = lid_damping(c, cell, sp);
  // The LAMMPS export (src/dem/lammps) reads the built cell and the numbers of its drive here.
  if (ctx.built && ctx.built(*cell.eng, {{"y_bottom", g.y_b}, {"y_top", cell.top_surface(g)},
                                         {"y_aim", sp.cp ? g.y_b + sp.depth : g.y_t_target},
                                         {"v_descend", lc.descending ? -cell.eng->motion_group(cell.lid_group).velocity.y : 0.0},
                                         {"lid_group", cell.lid_group}, {"lid_damping", lc.lid_c}, {"pressure", sp.P_set},
                                         {"area", sp.A}, {"gamma_nominal", sp.gamma_nom}, {"total_steps", sc.total_steps},
                                         {"sample_steps", sc.sample_steps}, {"t_settle", sc.t_settle},
                                         {"intruder_force", sp.f_intr}, {"core_margin", sp.margin}, {"bin_width", rec.bw},
                                         {"wall_diameter", g.dw}}))
    return {};
  if (!ctx.restart_from.empty()) {  // continue the run (and its series) where the checkpoint left it
    const SceneState st = read_checkpoint(*cell.eng, ctx.restart_from);
    if (!st.count("shear_cell"))
      throw InputError("checkpoint '" + ctx.restart_from + "' holds no shear_cell scene state");
    rec.load(st);
    lc.load(st, cell, sp);
  } else {
    sample(cell, sp, g, sc.t_settle, rec);
  }
  const Record regular = drive(cell, sp, g, sc, lc, rec, ctx);
  if (!ctx.checkpoint_to.empty()) {
    SceneState st{{"shear_cell", {1.0}}};
    regular.save(st);
    lc.save(st);
    write_checkpoint(*cell.eng, ctx.checkpoint_to, st);
  }

  const double t_steady = steady_start(rec, sp, sc, lc);
  nlohmann::json steady = write_series(rec, t_steady, sp.batches, out);
  const IntruderFit fit = fit_intruders(c, sp, rec);
  write_intruders(fit, rec, sp.n_intr, out);
  write_profiles(rec, out);
  out.attr("/shear_cell", "steady_window_start", t_steady);
  out.attr("/shear_cell", "compaction_end", lc.t_handover);
  out.attr("/shear_cell", "dt", cell.eng->dt());
  out.attr("/shear_cell", "particles_free", static_cast<long>(cell.bulk_ids.size() + cell.intr_ids.size()));
  out.attr("/shear_cell", "particles_wall", static_cast<long>(cell.bottom.size() + cell.lid.size()));
  if (!c.str("shear.series_csv").empty()) write_series_csv(c, "shear.series_csv", rec.S);

  nlohmann::json j;
  summary_rheology(j, rec, cell, sp, t_steady, steady);
  summary_segregation(j, c, sp, fit);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  summary_run(j, cell, sp, fit, t_steady, rec, lc, wall_s);
  return j;
}

const SceneRegistry::Registration reg({"shear_cell",
                                        "plane shear cell: CP/CV, rough finned walls, modified or full gravity, "
                                        "intruders; phi, z, T, mu_eff, I, segregation velocity",
                                        declare, run, true, [](const Case& c) { read_spec(c); }});

}  // namespace
}  // namespace segflow::dem::scenes
