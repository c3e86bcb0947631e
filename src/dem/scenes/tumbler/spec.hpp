// Scene tumbler: everything the run reads from the case, checked, with the numbers derived from
// it (the first phase of a run; src/dem/scenes/tumbler.cpp lists the phases).
#pragma once
#include <string>
#include <vector>

#include "dem/dem_case.hpp"

namespace segflow::dem::scenes::tumbler {

struct Spec {
  double d = 0, factor = 0, d2 = 0, p = 0, R = 0, Lz = 0, omega = 0, g = 0, f2 = 0, dmax = 0, Fr = 0;
  double baffle_len = 0;  // m, 0 without a baffle
  int phases = 1;         // phase bins of the averages
  long N = 0;
  Material m1, m2, mw;
  std::vector<std::string> warnings;
};

// Reads and checks the case; a bad combination fails with the key that must change.
Spec read_spec(const Case& c);

}  // namespace segflow::dem::scenes::tumbler
