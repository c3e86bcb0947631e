// segflow's contact laws in LAMMPS terms (`pair_style granular`, LAMMPS 2022 syntax):
//   hertz/material E e nu tangential mindlin/force NULL x_gt mu damping tsuji
// E and nu are chosen per pair of materials so that LAMMPS' effective moduli equal segflow's E*
// and G* (combine() in contact_law.hpp). What LAMMPS lacks is substituted and said in `notes`:
// Thornton's elastic-perfectly-plastic law becomes Hertz with Tsuji damping at the restitution
// Thornton gives at the scene's characteristic impact speed; a liquid bridge becomes a dry contact.
#pragma once
#include <string>
#include <vector>

#include "core/case.hpp"
#include "dem/contact_law.hpp"

namespace segflow::dem::lammps {

struct GranularModel {
  std::string args;  // everything after `pair_coeff i j` (or after `fix ID group wall/gran granular`)
  double restitution = 1.0;
};

struct ContactTranslation {
  std::vector<std::string> notes;  // substitutions, one sentence each (written into the deck)
  // The model for a pair of materials; v_char (m/s) is the impact speed at which a substituted
  // restitution is evaluated.
  GranularModel pair(const Material& a, const Material& b) const;
  std::string normal_law, tangential_law, bridge_law;
  double v_char = 1.0, restitution = -1.0;  // restitution < 0: from the normal law
  double tangential_damping = 0.0;          // LAMMPS x_gamma,t (eta_t / eta_n)
};

// Reads [dem] of a DEM case; throws InputError for a law with no LAMMPS counterpart or substitute.
ContactTranslation translate_contact(const Case& c, double v_char);

// E, nu of a single material whose same-material pair has the given E*, G* (inverse of combine()).
void equivalent_material(double E_star, double G_star, double& E, double& nu);

}  // namespace segflow::dem::lammps
