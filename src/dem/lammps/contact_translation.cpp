#include "dem/lammps/contact_translation.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "dem/contact/hertz_damped.hpp"
#include "dem/impact.hpp"

namespace segflow::dem::lammps {

void equivalent_material(double E_star, double G_star, double& E, double& nu) {
  // One material: E* = E / (2(1 - nu^2)), G* = G / (2(2 - nu)) with G = E / (2(1 + nu)), so
  // G*/E* = (1 - nu) / (2 (2 - nu)) =: q and nu = (4q - 1) / (2q - 1).
  const double q = G_star / E_star;
  nu = (4.0 * q - 1.0) / (2.0 * q - 1.0);
  E = 2.0 * (1.0 - nu * nu) * E_star;
}

GranularModel ContactTranslation::pair(const Material& a, const Material& b) const {
  const PairMaterial pm = combine(a, b);
  double E = 0, nu = 0;
  equivalent_material(pm.E_star, pm.G_star, E, nu);
  GranularModel g;
  g.restitution = restitution;
  if (g.restitution < 0) {
    if (normal_law == "thornton" && std::isfinite(pm.yield_stress)) {
      // Thornton's restitution of two equal spheres of the lighter material at v_char.
      const double R = 1.0, m = 4.0 / 3.0 * M_PI * std::min(a.rho, b.rho) * R * R * R;  // V_y needs R^3/m only
      const double Vy = thornton_yield_velocity(pm.E_star, pm.yield_stress, 0.5 * R, 0.5 * m);
      g.restitution = thornton_restitution(Vy / v_char);
    } else {
      g.restitution = 1.0;  // elastic Hertz (or Thornton without yield)
    }
  }
  std::ostringstream os;
  os.precision(10);
  // Tsuji damping with e = 1 is no damping; LAMMPS needs e > 0.
  os << "hertz/material " << E << " " << std::max(g.restitution, 1e-3) << " " << nu << " tangential mindlin/force NULL " << tangential_damping << " "
     << pm.mu << " damping tsuji";
  g.args = os.str();
  return g;
}

ContactTranslation translate_contact(const Case& c, double v_char) {
  ContactTranslation t;
  t.normal_law = c.str("dem.normal_law");
  t.tangential_law = c.str("dem.tangential_law");
  t.bridge_law = c.str("dem.bridge_law");
  t.v_char = v_char;
  if (t.normal_law == "hertz") {
    t.notes.push_back("normal law hertz: LAMMPS hertz/material with Tsuji damping at e = 1 (no damping), exact");
  } else if (t.normal_law == "thornton") {
    std::ostringstream os;
    os.precision(3);
    os << "normal law thornton: LAMMPS has no elastic-perfectly-plastic (Thornton 1997) contact; substituted by "
          "Hertz with Tsuji viscous damping at the restitution Thornton's law gives for a head-on impact at v_char = "
       << v_char << " m/s (slower impacts dissipate less than Thornton, faster ones more)";
    t.notes.push_back(os.str());
  } else if (t.normal_law == "hertz_damped") {
    // The same Tsuji form; LAMMPS 20220106 computes A(e) from Tsuji's polynomial, so the e it is
    // given is the one whose polynomial A equals the A this run uses (hertz_damped.hpp).
    const double e = c.real("contact.restitution");
    t.restitution = c.real("contact.alpha_from") == 0.0 ? lammps_restitution_for(e) : e;
    t.tangential_damping = c.real("contact.tangential_damping");
    std::ostringstream os;
    os.precision(6);
    os << "normal law hertz_damped (e = " << e << "): LAMMPS hertz/material ... damping tsuji, the same law; LAMMPS is given e = "
       << t.restitution << " so that its polynomial A(e) is the A segflow runs";
    t.notes.push_back(os.str());
  } else {
    c.fail("dem.normal_law", "no LAMMPS counterpart for normal law '" + t.normal_law + "'; exportable: hertz, hertz_damped, thornton");
  }
  if (t.tangential_law == "walton_braun")
    t.notes.push_back("tangential law walton_braun (incremental force history, k_t = 8 G* a, Coulomb cap): LAMMPS "
                      "tangential mindlin/force (the force-history form) with k_t = NULL (8 G* a) and x_gamma,t = the "
                      "normal law's tangential damping (0 unless hertz_damped sets it), the same law");
  else
    c.fail("dem.tangential_law", "no LAMMPS counterpart for tangential law '" + t.tangential_law + "'; exportable: walton_braun");
  if (t.bridge_law != "none")
    t.notes.push_back("liquid bridge " + t.bridge_law + ": LAMMPS pair granular has no capillary bridge or lubrication "
                      "force; the export is DRY (its cohesion and viscous forces are missing)");
  return t;
}

}  // namespace segflow::dem::lammps
