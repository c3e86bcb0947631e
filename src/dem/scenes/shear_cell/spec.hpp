// Scene shear_cell: everything the run reads from the case, checked, with the numbers derived
// from it (the first phase of a run; src/dem/scenes/shear_cell.cpp lists the phases).
#pragma once
#include <string>

#include "dem/dem_case.hpp"

namespace segflow::dem::scenes::shear_cell {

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
  bool mixture_force = false;      // intruder.force = "mixture" (f_intr above: its nominal value)
  double force_from_strain = 0.0;  // > 0: the intruder force starts at this strain (after the compaction)
  double fraction = 0.0;           // intruder.fraction (0 = the count was given)
  std::string place;    // "upper" | "lower"
};

// Reads and checks the case; a bad combination fails with the key that must change.
Spec read_spec(const Case& c);

}  // namespace segflow::dem::scenes::shear_cell
