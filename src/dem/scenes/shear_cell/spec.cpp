#include "dem/scenes/shear_cell/spec.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/scenes/scene_common.hpp"

namespace segflow::dem::scenes::shear_cell {
namespace {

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

}  // namespace

Spec read_spec(const Case& c) {
  Spec s;
  s.d = c.real("particle.d");
  s.p = c.real("shear.polydispersity");
  s.factor = c.real("stiffness.factor");
  const SceneMaterials m = scene_materials(c, "intruder");
  s.bulk = m.first;
  s.intr = m.second;
  s.wall = m.wall;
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
  s.fraction = c.real("intruder.fraction");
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
  const double V_solid = c.real("shear.fill_phi") * s.A * s.depth;
  if (s.fraction > 0.0) s.n_intr = static_cast<int>(std::lround(s.fraction * V_solid / s.Vi));
  s.n_bulk = std::max<long>(1, std::lround((V_solid - s.n_intr * s.Vi) / Vbar));
  // Intruder body force under modified gravity (thesis §4.2: net force on the heavy ones only);
  // under full gravity the engine applies m g to every free particle.
  std::string fmode = c.str("intruder.force");
  if (fmode == "auto") fmode = s.intr.rho != s.bulk.rho ? "net" : "weight";
  if (s.modified) {
    if (fmode == "net") s.f_intr = -(s.intr.rho - s.bulk.rho) * s.Vi * s.g;
    else if (fmode == "weight") s.f_intr = -s.intr.rho * s.Vi * s.g;
    else if (fmode == "mixture") {
      // (rho_i - rho_mean) V_i g on every free grain; rho_mean, the volume mean over the drawn grains,
      // is set with the forces (apply_intruder_force), so they sum to zero. Here the nominal value.
      s.mixture_force = true;
      const double Vb = s.n_bulk * Vbar, Vt = Vb + s.n_intr * s.Vi;
      const double rho_mean = (s.bulk.rho * Vb + s.intr.rho * s.n_intr * s.Vi) / Vt;
      s.f_intr = -(s.intr.rho - rho_mean) * s.Vi * s.g;
    }
  } else if (fmode == "mixture") {
    c.fail("intruder.force", "\"mixture\" needs shear.gravity = \"modified\"");
  }
  s.force_from_strain = c.real("intruder.force_from_strain");
  if (s.force_from_strain > 0.0 && !s.modified)
    c.fail("intruder.force_from_strain", "needs shear.gravity = \"modified\" (full gravity acts on every grain from the start)");
  if (s.force_from_strain >= s.strain_total)
    c.fail("intruder.force_from_strain", "must be below shear.strain (" + std::to_string(s.strain_total) + ")");
  const bool rising = s.modified ? s.f_intr > 0.0 : (s.intr.rho < s.bulk.rho);
  s.place = c.str("intruder.placement");
  if (s.place == "auto") s.place = s.fraction > 0.0 ? "mixed" : rising ? "lower" : "upper";
  return s;
}

}  // namespace segflow::dem::scenes::shear_cell
