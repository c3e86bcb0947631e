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
#include <sstream>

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

nlohmann::json run(const Case& c, const SceneContext& ctx, Hdf5File& out) {
  const auto wall_t0 = std::chrono::steady_clock::now();
  const double d = c.real("particle.d");
  const double p = c.real("shear.polydispersity");
  const double factor = c.real("stiffness.factor");
  const Material bulk_mat = apply_stiffness(material_from(c, "material"), factor);
  Material intr_mat = apply_stiffness(material_like(c, "intruder"), factor);
  Material wall_mat = bulk_mat;
  wall_mat.name = "wall";
  const bool cp = c.str("shear.boundary") == "pressure";
  const bool modified = c.str("shear.gravity") == "modified";
  const double g = c.real("shear.g");
  const double P_set = c.real("shear.pressure");
  const double U = c.real("shear.wall_velocity");
  const double depth = c.real("shear.depth") * d;
  const double cv_depth = (c.real("shear.cv_depth") > 0 ? c.real("shear.cv_depth") : c.real("shear.depth")) * d;
  const double Lx = c.real("shear.length_x") * d, Lz = c.real("shear.length_z") * d;
  const double margin = c.real("shear.core_margin") * d;
  const double fin_h = c.real("shear.fin_height") * d;
  const int n_fins = static_cast<int>(c.integer("shear.fins"));
  const int n_intr = static_cast<int>(c.integer("intruder.count"));
  const double r_ratio = c.real("intruder.d_ratio");
  const double strain_total = c.real("shear.strain");
  const int batches = static_cast<int>(c.real("shear.batches"));
  if (2.0 * margin >= std::min(depth, cp ? depth : cv_depth) - d)
    c.fail("shear.core_margin", "the core must keep at least 1 d: 2 core_margin < depth - 1 (here depth = " +
                                    std::to_string(c.real("shear.depth")) + " d)");
  if (c.real("shear.settle_strain") >= strain_total)
    c.fail("shear.settle_strain", "must be below shear.strain (" + std::to_string(strain_total) + ")");
  if (fin_h >= 0.5 * depth) c.fail("shear.fin_height", "fins must stay below half the bed depth");
  if (c.real("shear.length_x") < 2.0 * (1 + p) * std::max(1.0, r_ratio) + 0.5)
    c.fail("shear.length_x", "too short for the periodic minimum image with these particle sizes");

  const double H_nom = cp ? depth : cv_depth;
  const double gamma_nom = U / H_nom;  // 1/s
  const double A = Lx * Lz;
  const double Vbar = M_PI / 6.0 * d * d * d * (1.0 + p * p);  // <d^3> of uniform d(1 +- p)
  const double di = r_ratio * d;
  const double Vi = M_PI / 6.0 * di * di * di;
  const long n_bulk = std::max<long>(1, std::lround((c.real("shear.fill_phi") * A * depth - n_intr * Vi) / Vbar));

  // Intruder body force under modified gravity (thesis §4.2: net force on the heavy ones only).
  std::string fmode = c.str("intruder.force");
  if (fmode == "auto") fmode = intr_mat.rho != bulk_mat.rho ? "net" : "weight";
  double f_intr = 0.0;  // along +y, N
  if (modified) {
    if (fmode == "net") f_intr = -(intr_mat.rho - bulk_mat.rho) * Vi * g;
    else if (fmode == "weight") f_intr = -intr_mat.rho * Vi * g;
  } else {
    // Full gravity: the engine applies m g to every free particle.
  }
  const bool rising = modified ? f_intr > 0.0 : (intr_mat.rho < bulk_mat.rho);
  std::string place = c.str("intruder.placement");
  if (place == "auto") place = rising ? "lower" : "upper";

  Rng rng(static_cast<std::uint64_t>(c.integer("shear.seed")) * 0x9E3779B97F4A7C15ull + 17);

  // --- walls: lattice at spacing ~0.8 d ---
  const double dw = d;
  const int nwx = std::max(3, static_cast<int>(std::ceil(Lx / (0.8 * dw))));
  const int nwz = std::max(3, static_cast<int>(std::ceil(Lz / (0.8 * dw))));
  const double ax = Lx / nwx, az = Lz / nwz;
  const double jitter = 0.15 * dw;
  const int n_fin_layers = fin_h > 0 ? static_cast<int>(std::ceil(fin_h / (0.8 * dw))) : 0;
  const double fin_step = n_fin_layers > 0 ? fin_h / n_fin_layers : 0.0;
  const double y_b = 0.5 * dw;  // bottom wall surface (centres at 0)

  // --- bed: a loose body-centred lattice (nearest neighbours 1.08 d_max apart, phi ~ 0.4) above
  // the bottom fins: square layers of side a, a/2 apart, every other layer shifted by (a/2, a/2) ---
  const double dmax = std::max(d * (1 + p), di);
  const double s = 1.08 * dmax;
  const double a_l = 2.0 * s / std::sqrt(3.0);
  // nlx, nlz count half spacings (even, so that the shifted layers stay periodic).
  const int nlx = 2 * std::max(1, static_cast<int>(std::floor(Lx / a_l)));
  const int nlz = 2 * std::max(1, static_cast<int>(std::floor(Lz / a_l)));
  const double slx = Lx / nlx, slz = Lz / nlz;
  const double layer_dy = 0.5 * a_l;
  const long n_total = n_bulk + n_intr;
  const long per_layer = static_cast<long>(nlx / 2) * (nlz / 2);  // sites per layer
  const long layers = (n_total + per_layer - 1) / per_layer;
  const double y_fill0 = y_b + fin_h + 0.5 * s + 0.02 * d;
  const double y_fill1 = y_fill0 + (layers - 1) * layer_dy;
  const double y_t0 = y_fill1 + 0.5 * s + fin_h + 0.02 * d;  // top wall surface at start
  const double y_lid_c0 = y_t0 + 0.5 * dw;
  const double y_t_target = y_b + cv_depth;
  if (!cp && y_t_target > y_t0) {
    // CV gap larger than the loose fill: the lid starts at the gap directly.
  }

  Domain dom;
  dom.lo = {0.0, -1.0 * d, 0.0};
  dom.hi = {Lx, std::max(y_lid_c0, y_t_target + 0.5 * dw) + 2.0 * d, Lz};
  dom.periodic = {true, false, true};
  EngineConfig cfg = engine_config_from(c);
  cfg.gravity = modified ? Vec3{} : Vec3{0.0, -g, 0.0};
  // Collision speeds in dense shear are ~ gamma_dot d (neighbours), not U: the Hertz-time
  // criterion uses twice that (or the free-fall speed, if larger).
  cfg.v_char = std::max(2.0 * gamma_nom * dmax, std::sqrt(g * d));
  Engine eng(dom, {bulk_mat, intr_mat, wall_mat}, cfg);

  std::vector<int> bottom, lid;
  for (int i = 0; i < nwx; ++i)
    for (int k = 0; k < nwz; ++k)
      bottom.push_back(eng.add_particle({(i + 0.5) * ax, rng.uniform(-jitter, jitter), (k + 0.5) * az}, 0.5 * dw, 2));
  for (int f = 0; f < n_fins; ++f) {
    const double xf = (f + 0.25) * Lx / n_fins;
    for (int k = 0; k < nwz; ++k)
      for (int j = 1; j <= n_fin_layers; ++j)
        bottom.push_back(eng.add_particle({xf, j * fin_step, (k + 0.5) * az}, 0.5 * dw, 2));
  }
  const double lid_y_start = (!cp && y_t_target > y_t0) ? y_t_target + 0.5 * dw : y_lid_c0;
  for (int i = 0; i < nwx; ++i)
    for (int k = 0; k < nwz; ++k)
      lid.push_back(eng.add_particle({(i + 0.5) * ax, lid_y_start + rng.uniform(-jitter, jitter), (k + 0.5) * az}, 0.5 * dw, 2));
  for (int f = 0; f < n_fins; ++f) {
    const double xf = (f + 0.75) * Lx / n_fins;
    for (int k = 0; k < nwz; ++k)
      for (int j = 1; j <= n_fin_layers; ++j)
        lid.push_back(eng.add_particle({xf, lid_y_start - j * fin_step, (k + 0.5) * az}, 0.5 * dw, 2));
  }
  for (int i : bottom) eng.set_motion(i, Motion::Frozen);
  MotionGroup lg;
  lg.velocity = {U, 0.0, 0.0};
  double lid_mass = c.real("shear.lid_mass");
  if (lid_mass <= 0.0) lid_mass = P_set * A / g;
  // Both CP and CV start by lowering the top wall at a fixed speed (a controlled compaction, no
  // free fall and bounce); CP hands over to the driven body once the bed carries P A.
  lg.mass = lid_mass;
  lg.dof = {0.0, 1.0, 0.0};
  lg.applied_force = {0.0, -P_set * A, 0.0};
  const int lid_group = eng.add_motion_group(lg);
  for (int i : lid) eng.set_motion(i, Motion::Prescribed, lid_group);
  Wall floor;  // behind the bottom layer: nothing leaves through it
  floor.kind = Wall::Kind::Plane;
  floor.point = {0.0, -0.5 * dw - jitter - 0.01 * dw, 0.0};
  floor.normal = {0.0, 1.0, 0.0};
  floor.material = 2;
  eng.add_wall(floor);

  // Lattice sites, bottom up; intruders take random sites in their band of the fill.
  std::vector<Vec3> sites;
  for (long l = 0; l < layers; ++l)
    for (int i = 0; i < nlx / 2; ++i)
      for (int k = 0; k < nlz / 2; ++k) {
        const double sh = (l % 2) ? 1.0 : 0.0;  // body-centre shift of odd layers
        sites.push_back({(2 * i + 0.5 + sh) * slx + rng.uniform(-0.03, 0.03) * s, y_fill0 + l * layer_dy,
                         (2 * k + 0.5 + sh) * slz + rng.uniform(-0.03, 0.03) * s});
      }
  // The last layer is only partly filled: keep a random subset of it.
  const long first_last = (layers - 1) * per_layer;
  for (long q = per_layer - 1; q > 0; --q) std::swap(sites[first_last + q], sites[first_last + rng.index(q + 1)]);
  sites.resize(n_total);
  const double band_lo = place == "upper" ? 0.58 : 0.22, band_hi = place == "upper" ? 0.78 : 0.42;
  std::vector<long> band;
  for (long q = 0; q < n_total; ++q) {
    const double fr = (sites[q].y - y_b) / (y_fill1 + 0.5 * layer_dy - y_b);
    if (fr >= band_lo && fr <= band_hi) band.push_back(q);
  }
  if (static_cast<long>(band.size()) < n_intr) c.fail("intruder.count", "more intruders than lattice sites in their starting band");
  for (long q = static_cast<long>(band.size()) - 1; q > 0; --q) std::swap(band[q], band[rng.index(q + 1)]);
  std::vector<std::uint8_t> is_intr_site(n_total, 0);
  for (int q = 0; q < n_intr; ++q) is_intr_site[band[q]] = 1;
  std::vector<int> bulk_ids, intr_ids;
  const double h_fill = y_fill1 - y_fill0 + layer_dy;
  for (long q = 0; q < n_total; ++q) {
    const Vec3 x = sites[q];
    const Vec3 v{U * std::clamp((x.y - y_b) / h_fill, 0.0, 1.0) + 0.05 * U * rng.normal(), 0.05 * U * rng.normal(),
                 0.05 * U * rng.normal()};
    if (is_intr_site[q]) {
      const int id = eng.add_particle(x, 0.5 * di, 1, v);
      eng.set_external_force(id, {0.0, f_intr, 0.0});
      intr_ids.push_back(id);
    } else {
      bulk_ids.push_back(eng.add_particle(x, 0.5 * draw_diameter(rng, d, p), 0, v));
    }
  }
  std::vector<std::string> warnings = eng.initialize();
  if (!ctx.restart_from.empty()) read_checkpoint(eng, ctx.restart_from);

  const std::size_t N = eng.size();
  std::vector<std::uint8_t> is_bulk(N, 0), is_intr(N, 0), is_free(N, 0);
  for (int i : bulk_ids) is_bulk[i] = is_free[i] = 1;
  for (int i : intr_ids) is_intr[i] = is_free[i] = 1;
  const int lid_ref = lid.front();
  const double lid_ref_offset = eng.positions()[lid_ref].y - lid_y_start;  // its jitter
  auto top_surface = [&]() { return eng.positions()[lid_ref].y - lid_ref_offset - 0.5 * dw; };

  const double dt = eng.dt();
  const double t_end = strain_total / gamma_nom;
  const long total_steps = std::max<long>(1, std::lround(t_end / dt));
  const long sample_steps = std::max<long>(1, std::lround(c.real("shear.sample_strain") / gamma_nom / dt));
  const double t_settle = c.real("shear.settle_strain") / gamma_nom;
  const double t_compress = c.real("shear.compress_strain") / gamma_nom;
  const double y_aim = cp ? y_b + depth : y_t_target;
  const double v_descend = y_t0 > y_aim ? (y_t0 - y_aim) / t_compress : 0.0;
  bool descending = ctx.restart_from.empty() && v_descend > 0;
  if (descending) eng.motion_group(lid_group).velocity = {U, -v_descend, 0.0};
  if (cp && !descending) eng.motion_group(lid_group).driven = true;
  double t_handover = descending ? kNaN : eng.time();

  // Fixed profile bins from the bottom surface up to the highest top-surface position.
  const double bw = c.real("shear.bin_width") * d;
  const int n_bins = std::max(2, static_cast<int>(std::ceil((std::max(y_t0, y_t_target) - y_b) / bw)));
  std::vector<double> acc_count(n_bins, 0.0), acc_vx(n_bins, 0.0), acc_vol(n_bins, 0.0), acc_T(n_bins, 0.0),
      acc_Tn(n_bins, 0.0);
  long acc_samples = 0;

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
  auto col = [&](const std::string& n) -> std::vector<double>& {
    for (auto& x : S)
      if (x.name == n) return x.v;
    throw std::logic_error("series " + n);
  };
  std::vector<double> intr_y;  // samples x n_intr
  std::vector<double> core_lo_s, core_hi_s;

  auto sample = [&]() {
    const auto& x = eng.positions();
    const auto& f = eng.forces();
    const double yt = top_surface();
    const double H = yt - y_b;
    const double a = y_b + margin, b = yt - margin;
    Vec3 Ft, Fb;
    for (int i : lid) Ft += f[i];
    for (int i : bottom) Fb += f[i];
    const double Pt = Ft.y / A, Pb = -Fb.y / A, taut = -Ft.x / A, taub = Fb.x / A;
    double vol = 0;
    for (std::size_t i = 0; i < N; ++i) vol += sphere_slab_volume(x[i].y, eng.radii()[i], a, b);
    const double phi = vol / (A * (b - a));
    const ContactGraph gr = contact_graph(eng);
    const auto rat = find_rattlers(eng, gr);
    std::vector<std::uint8_t> core_bulk(N, 0), core_intr(N, 0);
    for (std::size_t i = 0; i < N; ++i) {
      const bool in = x[i].y >= a && x[i].y <= b;
      core_bulk[i] = is_bulk[i] && in;
      core_intr[i] = is_intr[i] && in;
    }
    const Coordination zb = coordination(gr, rat, core_bulk), zi = coordination(gr, rat, core_intr);
    const Profile pr = velocity_profile(eng, is_bulk, 1, y_b, yt, bw);
    std::vector<double> yc, vx, wc;
    for (int k = 0; k < static_cast<int>(pr.count.size()); ++k)
      if (pr.centre(k) >= a && pr.centre(k) <= b && pr.count[k] >= 2) {
        yc.push_back(pr.centre(k));
        vx.push_back(pr.mean_v[k].x);
        wc.push_back(pr.count[k]);
      }
    const double gd = fit_line(yc, vx, wc).slope;
    const double T = granular_temperature(eng, core_bulk, pr);
    const double ymid = 0.5 * (a + b);
    (void)ymid;
    const SlabStress ss = slab_stress(eng, gr, is_free, pr, a, b, A);
    const double Pmid = ss.sigma_yy;
    double my = 0;
    int nin = 0;
    for (int i : intr_ids) {
      my += x[i].y - y_b;
      intr_y.push_back(x[i].y);
      nin += core_intr[i];
    }
    core_lo_s.push_back(a);
    core_hi_s.push_back(b);
    col("t").push_back(eng.time());
    col("strain").push_back(eng.time() * gamma_nom);
    col("gap").push_back(H);
    col("pressure_top").push_back(Pt);
    col("pressure_bottom").push_back(Pb);
    col("shear_stress_top").push_back(taut);
    col("shear_stress_bottom").push_back(taub);
    col("mu_eff").push_back(Pt != 0 ? taut / Pt : kNaN);
    col("phi").push_back(phi);
    col("z").push_back(zb.z);
    col("z_nonrattler").push_back(zb.z_nonrattler);
    col("rattler_fraction").push_back(zb.rattler_fraction);
    col("z_intruder").push_back(zi.count > 0 ? zi.z : kNaN);
    col("temperature").push_back(T);
    col("shear_rate").push_back(gd);
    col("pressure_core").push_back(Pmid);
    col("shear_stress_core").push_back(ss.tau_xy);
    col("mu_core").push_back(ss.tau_xy / ss.sigma_yy);
    col("inertia_number").push_back(Pmid > 0 && gd > 0 ? gd * d * std::sqrt(bulk_mat.rho / Pmid) : kNaN);
    col("intruder_mean_y").push_back(n_intr > 0 ? my / n_intr : kNaN);
    col("intruders_in_core").push_back(nin);
    if (eng.time() >= t_settle) {  // steady-window profiles
      ++acc_samples;
      for (int k = 0; k < n_bins; ++k) {
        const double lo = y_b + k * bw, hi = lo + bw;
        double v = 0;
        for (std::size_t i = 0; i < N; ++i) v += sphere_slab_volume(x[i].y, eng.radii()[i], lo, hi);
        acc_vol[k] += v / (A * bw);
        const int kb = pr.bin_of(0.5 * (lo + hi));
        if (kb >= 0 && pr.count[kb] > 0) {
          acc_count[k] += pr.count[kb];
          acc_vx[k] += pr.count[kb] * pr.mean_v[kb].x;
        }
      }
      for (std::size_t i = 0; i < N; ++i) {
        if (!is_bulk[i]) continue;
        const int k = static_cast<int>(std::floor((x[i].y - y_b) / bw));
        const int kb = pr.bin_of(x[i].y);
        if (k < 0 || k >= n_bins || kb < 0 || pr.count[kb] < 2) continue;
        const Vec3 dv = eng.velocities()[i] - pr.at(x[i].y);
        acc_T[k] += dot(dv, dv) / 3.0 * pr.count[kb] / (pr.count[kb] - 1.0);
        acc_Tn[k] += 1.0;
      }
    }
  };

  double bed_mass = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (is_free[i]) bed_mass += eng.masses()[i];
  const double lid_c = c.real("shear.lid_damping") * (lid_mass + bed_mass) * gamma_nom;  // kg/s
  ProgressBar bar("shear cell", ctx.progress);
  double load_ema = 0.0;
  sample();
  while (eng.step_count() < total_steps) {
    const long todo = std::min(sample_steps - eng.step_count() % sample_steps, total_steps - eng.step_count());
    for (long k = 0; k < todo; ++k) {
      MotionGroup& G = eng.motion_group(lid_group);
      // The damper stays on: without it this small cell's light lid and the bed enter a slow
      // large bounce at I > ~0.5 (README). It adds c <v_lid> to the mean load, zero once the gap
      // is steady; I and mu always use the stress measured in the core, not the set P.
      if (G.driven) G.applied_force.y = -P_set * A - lid_c * G.velocity.y;
      eng.step();
      if (!descending) continue;
      Vec3 F, Fb;
      for (int i : lid) F += eng.forces()[i];
      for (int i : bottom) Fb += eng.forces()[i];
      // Load carried through the whole bed (the smaller of the two wall loads), smoothed over a
      // quarter strain so that collisions with the still-loose bed do not count (with stiff
      // particles a few steps are far shorter than a collision sequence).
      load_ema += (std::min(F.y, -Fb.y) - load_ema) * std::min(1.0, dt * gamma_nom / 0.25);
      const double gap = top_surface() - y_b;
      if (cp && (load_ema >= P_set * A || gap <= 0.5 * depth)) {  // hand over to the driven lid, at rest in y
        descending = false;
        G.driven = true;
        G.velocity = {U, 0.0, 0.0};
        G.force = G.applied_force + F;
        t_handover = eng.time();
      } else if (!cp && top_surface() <= y_t_target) {  // CV: stop at the set gap
        descending = false;
        G.velocity = {U, 0.0, 0.0};
        t_handover = eng.time();
      }
    }
    sample();
    std::ostringstream det;
    det.precision(3);
    det << "strain " << eng.time() * gamma_nom << "/" << strain_total;
    bar.update(static_cast<double>(eng.step_count()) / total_steps, det.str());
  }
  bar.finish();
  if (!ctx.checkpoint_to.empty()) write_checkpoint(eng, ctx.checkpoint_to);

  // --- steady window: after the settle strain and after the warm-up that MSER finds in the
  // boundary-controlled variable (the gap in CP, the pressure in CV) ---
  const auto& t = col("t");
  const Plateau pl = detect_plateau(t, cp ? col("gap") : col("pressure_top"));
  double t_steady = t_settle;
  if (std::isfinite(t_handover)) t_steady = std::max(t_steady, t_handover);
  if (pl.found) t_steady = std::max(t_steady, std::min(pl.t_start, 0.5 * (t_settle + t.back())));
  nlohmann::json j, steady;
  for (auto& se : S) {
    const std::string path = "/shear_cell/series/" + se.name;
    out.write(path, se.v, se.unit, se.doc);
    if (se.name == "t" || se.name == "strain") continue;
    const SteadyStat st = steady_average(t, se.v, t_steady, batches);
    out.attr(path, "steady_mean", st.mean);
    out.attr(path, "steady_se", st.se);
    steady[se.name] = {{"mean", st.mean}, {"se", st.se}, {"unit", se.unit}};
  }
  const SteadyStat Pt = steady_average(t, col("pressure_top"), t_steady, batches);
  const SteadyStat Pc = steady_average(t, col("pressure_core"), t_steady, batches);
  const SteadyStat gd = steady_average(t, col("shear_rate"), t_steady, batches);
  const SteadyStat mu_t = steady_average(t, col("shear_stress_top"), t_steady, batches);
  // I and mu_eff from the window means (ratios of means are less biased than means of noisy ratios).
  const double I = gd.mean * d * std::sqrt(bulk_mat.rho / Pc.mean);
  const double I_se = I * std::hypot(gd.se / gd.mean, 0.5 * Pc.se / Pc.mean);
  const double mu = mu_t.mean / Pt.mean;
  const double mu_se = std::abs(mu) * std::hypot(mu_t.se / mu_t.mean, Pt.se / Pt.mean);

  // --- intruder segregation velocity: per-intruder slopes of y(t) over their first in-core track
  // after fit_from_strain; the spread over the (independent) intruders gives the uncertainty ---
  const double t_fit0 = c.real("intruder.fit_from_strain") / gamma_nom;
  const double min_track = c.real("intruder.min_fit_strain") / gamma_nom;
  const std::size_t ns = t.size();
  std::vector<double> slopes, slope_se, track_t0(n_intr, kNaN), track_t1(n_intr, kNaN);
  for (int q = 0; q < n_intr; ++q) {
    std::vector<double> tt, yy;
    bool started = false;
    for (std::size_t k = 0; k < ns; ++k) {
      if (t[k] < t_fit0) continue;
      const double y = intr_y[k * n_intr + q];
      const bool in = y >= core_lo_s[k] && y <= core_hi_s[k];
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
    slopes.push_back(lf.slope);
    slope_se.push_back(lf.slope_se);
    track_t0[q] = tt.front();
    track_t1[q] = tt.back();
  }
  // Mean over the (independent) intruders and its standard error from their spread.
  auto mean_se = [](const std::vector<double>& v) {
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
  };
  auto [ws, ws_se] = mean_se(slopes);
  if (slopes.size() == 1) ws_se = slope_se[0];
  // Fixed-window estimator: the first one keeps only tracks that stay in the core, which favours
  // intruders that wander towards the nearer core edge early (+0.009 m/s for an r = 1 control
  // under full gravity, validation/fit/size_intruder_check.md); this one keeps every intruder.
  const double t_win = c.real("intruder.window_strain") / gamma_nom;
  std::vector<double> win_slopes;
  if (t_win > 0.0)
    for (int q = 0; q < n_intr; ++q) {
      std::vector<double> tt, yy;
      for (std::size_t k = 0; k < ns; ++k)
        if (t[k] >= t_fit0 && t[k] <= t_fit0 + t_win) {
          tt.push_back(t[k]);
          yy.push_back(intr_y[k * n_intr + q]);
        }
      if (tt.size() >= 5) win_slopes.push_back(fit_line(tt, yy).slope);
    }
  auto [ww, ww_se] = win_slopes.size() >= 2 ? mean_se(win_slopes) : std::pair<double, double>{kNaN, kNaN};
  if (n_intr > 0) {
    out.write("/shear_cell/intruders/y", intr_y, ns, n_intr, "m", "intruder heights per sample");
    out.write("/shear_cell/intruders/core_bottom", core_lo_s, "m", "lower edge of the core per sample");
    out.write("/shear_cell/intruders/core_top", core_hi_s, "m", "upper edge of the core per sample");
    out.write("/shear_cell/intruders/slopes", slopes, "m/s", "fitted dy/dt of each intruder's in-core track");
    out.write("/shear_cell/intruders/track_start", track_t0, "s", "start of each fitted track (NaN: not fitted)");
    out.write("/shear_cell/intruders/track_end", track_t1, "s", "end of each fitted track");
    out.attr("/shear_cell/intruders/slopes", "mean", ws);
    out.attr("/shear_cell/intruders/slopes", "se", ws_se);
    if (!win_slopes.empty()) {
      out.write("/shear_cell/intruders/window_slopes", win_slopes, "m/s",
                "dy/dt of each intruder over the fixed window (intruder.window_strain from fit_from_strain)");
      out.attr("/shear_cell/intruders/window_slopes", "mean", ww);
      out.attr("/shear_cell/intruders/window_slopes", "se", ww_se);
    }
  }
  // Steady-window profiles.
  std::vector<double> py(n_bins), pvx(n_bins, kNaN), pphi(n_bins, kNaN), pT(n_bins, kNaN);
  for (int k = 0; k < n_bins; ++k) {
    py[k] = (k + 0.5) * bw;
    if (acc_count[k] > 0) pvx[k] = acc_vx[k] / acc_count[k];
    if (acc_samples > 0) pphi[k] = acc_vol[k] / acc_samples;
    if (acc_Tn[k] > 0) pT[k] = acc_T[k] / acc_Tn[k];
  }
  out.write("/shear_cell/profile/y", py, "m", "bin centre above the bottom wall surface");
  out.write("/shear_cell/profile/vx", pvx, "m/s", "steady-window mean streamwise velocity of bulk particles");
  out.write("/shear_cell/profile/phi", pphi, "-", "steady-window solid fraction (bins above the top wall read low)");
  out.write("/shear_cell/profile/temperature", pT, "m^2/s^2", "steady-window granular temperature");
  out.attr("/shear_cell", "steady_window_start", t_steady);
  out.attr("/shear_cell", "compaction_end", t_handover);
  out.attr("/shear_cell", "dt", dt);
  out.attr("/shear_cell", "particles_free", static_cast<long>(bulk_ids.size() + intr_ids.size()));
  out.attr("/shear_cell", "particles_wall", static_cast<long>(bottom.size() + lid.size()));

  if (!c.str("shear.series_csv").empty()) write_series_csv(c, "shear.series_csv", S);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  const double sqrt_gd = std::sqrt(g * d);
  const double rho_ratio = intr_mat.rho / bulk_mat.rho;
  j["boundary"] = cp ? "pressure" : "volume";
  j["pressure_set"] = cp ? nlohmann::json(P_set) : nlohmann::json(nullptr);
  j["pressure"] = Pt.mean;
  j["pressure_se"] = Pt.se;
  j["pressure_bottom"] = steady["pressure_bottom"]["mean"];
  j["pressure_bottom_se"] = steady["pressure_bottom"]["se"];
  // What the bottom wall must carry in a steady state: the top stress plus every body force.
  double body = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (is_free[i]) body += modified ? (is_intr[i] ? -f_intr : 0.0) : eng.masses()[i] * g;
  j["pressure_bottom_expected"] = Pt.mean + body / A;
  j["pressure_core"] = Pc.mean;
  j["pressure_core_se"] = Pc.se;
  j["mu_core"] = steady["mu_core"]["mean"];
  j["mu_core_se"] = steady["mu_core"]["se"];
  j["gap"] = steady["gap"]["mean"];
  j["gap_se"] = steady["gap"]["se"];
  j["mu_eff"] = mu;
  j["mu_eff_se"] = mu_se;
  j["phi"] = steady["phi"]["mean"];
  j["phi_se"] = steady["phi"]["se"];
  j["z"] = steady["z"]["mean"];
  j["z_se"] = steady["z"]["se"];
  j["z_nonrattler"] = steady["z_nonrattler"]["mean"];
  j["rattler_fraction"] = steady["rattler_fraction"]["mean"];
  j["z_intruder"] = steady["z_intruder"]["mean"];
  j["z_intruder_se"] = steady["z_intruder"]["se"];
  j["temperature"] = steady["temperature"]["mean"];
  j["temperature_se"] = steady["temperature"]["se"];
  j["temperature_scaled"] = steady["temperature"]["mean"].get<double>() / std::pow(d * gd.mean, 2);
  j["shear_rate"] = gd.mean;
  j["shear_rate_se"] = gd.se;
  j["shear_rate_nominal"] = U / steady["gap"]["mean"].get<double>();
  j["inertia_number"] = I;
  j["inertia_number_se"] = I_se;
  j["segregation_velocity"] = ws;  // signed dy/dt, m/s (< 0: sinking)
  j["segregation_velocity_se"] = ws_se;
  j["intruders_fitted"] = static_cast<long>(slopes.size());
  j["segregation_velocity_window"] = std::isnan(ww) ? nlohmann::json(nullptr) : nlohmann::json(ww);
  j["segregation_velocity_window_se"] = std::isnan(ww_se) ? nlohmann::json(nullptr) : nlohmann::json(ww_se);
  j["window_strain"] = c.real("intruder.window_strain");
  j["segregation_velocity_scaled"] = std::abs(ws) / sqrt_gd;
  // Fig. 4.5(b): |v_s|/sqrt(g d) rescaled by the density scaling of Eq. 4-7, sqrt(rho)/(rho - 1).
  j["segregation_velocity_rescaled"] =
      rho_ratio != 1.0 ? nlohmann::json(std::abs(ws) / sqrt_gd * std::sqrt(std::max(rho_ratio, 1 / rho_ratio)) /
                                        (std::max(rho_ratio, 1 / rho_ratio) - 1.0))
                       : nlohmann::json(nullptr);
  j["density_ratio"] = rho_ratio;
  j["size_ratio"] = r_ratio;
  j["steady_window"] = {t_steady, t.back()};
  j["compaction_end"] = t_handover;
  j["dt"] = dt;
  j["steps"] = eng.step_count();
  j["particles"] = static_cast<long>(bulk_ids.size() + intr_ids.size());
  j["wall_particles"] = static_cast<long>(bottom.size() + lid.size());
  j["wall_time"] = wall_s;
  j["stiffness_factor"] = factor;
  j["units"] = {{"pressure", "Pa"}, {"pressure_se", "Pa"}, {"pressure_bottom", "Pa"}, {"pressure_core", "Pa"},
                {"gap", "m"}, {"temperature", "m^2/s^2"}, {"shear_rate", "1/s"}, {"shear_rate_nominal", "1/s"},
                {"segregation_velocity", "m/s"}, {"segregation_velocity_se", "m/s"}, {"segregation_velocity_window", "m/s"},
                {"segregation_velocity_window_se", "m/s"}, {"dt", "s"},
                {"wall_time", "s"}, {"pressure_set", "Pa"}, {"pressure_bottom_expected", "Pa"}};
  j["warnings"] = warnings;
  if (!std::isnan(ww) && !std::isnan(ws) && std::abs(ww - ws) > 3.0 * std::hypot(ww_se, ws_se)) {
    std::ostringstream os;
    os.precision(3);
    os << "the in-core-track estimate (" << ws << " m/s) and the fixed-window one (" << ww << " +- " << ww_se
       << " m/s) differ by more than 3 SE: when diffusion dominates the drift, tracks that leave the core early are "
          "selected; prefer segregation_velocity_window";
    j["warnings"].push_back(os.str());
  }
  if (!slopes.empty() && slopes.size() < 3)
    j["warnings"].push_back("only " + std::to_string(slopes.size()) +
                            " intruder tracks were long enough to fit: run longer or lower intruder.min_fit_strain");
  return j;
}

const SceneRegistry::Registration reg({"shear_cell",
                                        "plane shear cell: CP/CV, rough finned walls, modified or full gravity, "
                                        "intruders; phi, z, T, mu_eff, I, segregation velocity",
                                        declare, run});

}  // namespace
}  // namespace segflow::dem::scenes
