#include "dem/scenes/shear_cell/build.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dem/scenes/scene_common.hpp"

namespace segflow::dem::scenes::shear_cell {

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

namespace {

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
  const bool mixed = sp.place == "mixed";
  const double band_lo = mixed ? 0.0 : sp.place == "upper" ? 0.58 : 0.22;
  const double band_hi = mixed ? 1.0 : sp.place == "upper" ? 0.78 : 0.42;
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
      cell.intr_ids.push_back(id);
    } else {
      cell.bulk_ids.push_back(cell.eng->add_particle(x, 0.5 * draw_diameter(rng, sp.d, sp.p), 0, v));
    }
  }
}

}  // namespace

void apply_intruder_force(Cell& cell, const Spec& sp) {
  Engine& eng = *cell.eng;
  if (!sp.mixture_force) {
    for (int id : cell.intr_ids) eng.set_external_force(id, {0.0, sp.f_intr, 0.0});
    return;
  }
  // (rho_i - rho_mean) V_i g with rho_mean the volume mean of these grains: the forces sum to zero.
  const auto vol = [&](int id) { return 4.0 / 3.0 * M_PI * std::pow(eng.radii()[id], 3); };
  double Vb = 0, Vi = 0;
  for (int id : cell.bulk_ids) Vb += vol(id);
  for (int id : cell.intr_ids) Vi += vol(id);
  const double rho_mean = (sp.bulk.rho * Vb + sp.intr.rho * Vi) / (Vb + Vi);
  for (int id : cell.intr_ids) eng.set_external_force(id, {0.0, -(sp.intr.rho - rho_mean) * vol(id) * sp.g, 0.0});
  for (int id : cell.bulk_ids) eng.set_external_force(id, {0.0, -(sp.bulk.rho - rho_mean) * vol(id) * sp.g, 0.0});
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
  if (!(sp.force_from_strain > 0.0)) apply_intruder_force(cell, sp);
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

}  // namespace segflow::dem::scenes::shear_cell
