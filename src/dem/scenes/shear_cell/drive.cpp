#include "dem/scenes/shear_cell/drive.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/progress.hpp"

namespace segflow::dem::scenes::shear_cell {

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

namespace {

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

}  // namespace

Schedule schedule(const Case& c, const Spec& sp, double dt) {
  Schedule s;
  s.total_steps = std::max<long>(1, std::lround(sp.strain_total / sp.gamma_nom / dt));
  s.sample_steps = std::max<long>(1, std::lround(c.real("shear.sample_strain") / sp.gamma_nom / dt));
  s.t_settle = c.real("shear.settle_strain") / sp.gamma_nom;
  s.t_compress = c.real("shear.compress_strain") / sp.gamma_nom;
  return s;
}

Record drive(Cell& cell, const Spec& sp, const Plan& g, const Schedule& sc, LidControl& lc, Record& rec,
             const SceneContext& ctx) {
  Engine& eng = *cell.eng;
  ProgressBar bar("shear cell", ctx.progress);
  Record regular = rec;
  // intruder.force_from_strain: the body forces start at the first sample at or after that strain
  // with the compaction over (and again, idempotently, at every later one: a restart needs no state).
  const auto force_on = [&] {
    if (sp.force_from_strain > 0.0 && !lc.descending && eng.time() * sp.gamma_nom >= sp.force_from_strain)
      apply_intruder_force(cell, sp);
  };
  force_on();
  while (eng.step_count() < sc.total_steps) {
    const long todo =
        std::min(sc.sample_steps - eng.step_count() % sc.sample_steps, sc.total_steps - eng.step_count());
    for (long k = 0; k < todo; ++k) lid_step(cell, sp, g, lc);
    const bool on_grid = eng.step_count() % sc.sample_steps == 0;
    if (!on_grid && !ctx.checkpoint_to.empty()) regular = rec;
    sample(cell, sp, g, eng.time(), sc.t_settle, rec);
    force_on();
    if (on_grid && !ctx.checkpoint_to.empty() && eng.step_count() >= sc.total_steps) regular = rec;
    std::ostringstream det;
    det.precision(3);
    det << "strain " << eng.time() * sp.gamma_nom << "/" << sp.strain_total;
    bar.update(static_cast<double>(eng.step_count()) / sc.total_steps, det.str());
  }
  bar.finish();
  return regular;
}

long replay(Cell& cell, const Spec& sp, const Plan& g, const Schedule& sc, LidControl& lc, Record& rec,
            const SceneContext& ctx) {
  Engine& eng = *cell.eng;
  const double vd = lc.descending ? -eng.motion_group(cell.lid_group).velocity.y : 0.0;
  rec.replayed = true;
  for (auto& se : rec.S)
    if (se.name == "inertia_number")
      se.doc = "I = gamma_dot d sqrt(rho/P_top) (top-wall pressure: replayed states hold no contact history)";
    else if (se.name == "pressure_core" || se.name == "shear_stress_core" || se.name == "mu_core")
      se.doc += " (NaN: replayed states hold no contact history)";
  lc.t_handover = kNaN;
  long n = 0;
  double t = 0;
  while (ctx.replay(eng, t)) {
    double vy = 0;
    for (int i : cell.lid) vy += eng.velocities()[i].y;
    vy /= static_cast<double>(cell.lid.size());
    // At t = 0 the lid holds its exported velocity; the fixed-speed descent sets it from then on.
    lc.descending = vd > 0 && (t == 0.0 || std::abs(vy + vd) <= 1e-9 * vd);
    if (!lc.descending && std::isnan(lc.t_handover)) lc.t_handover = t;
    sample(cell, sp, g, t, sc.t_settle, rec, sp.cp && !lc.descending ? -sp.P_set * sp.A - lc.lid_c * vy : 0.0);
    ++n;
  }
  return n;
}

}  // namespace segflow::dem::scenes::shear_cell
