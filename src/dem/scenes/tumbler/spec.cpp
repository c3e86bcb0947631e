#include "dem/scenes/tumbler/spec.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/scenes/scene_common.hpp"

namespace segflow::dem::scenes::tumbler {

Spec read_spec(const Case& c) {
  Spec s;
  s.d = c.real("particle.d");
  s.factor = c.real("stiffness.factor");
  const SceneMaterials m = scene_materials(c, "species2");
  s.m1 = m.first;
  s.m2 = m.second;
  s.mw = m.wall;
  s.d2 = c.real("species2.d_ratio") * s.d;
  s.p = c.real("tumbler.polydispersity");
  s.R = c.real("tumbler.radius") * s.d;
  s.Lz = c.real("tumbler.depth") * s.d;
  s.omega = c.real("tumbler.rpm") * 2.0 * M_PI / 60.0;
  s.g = c.real("tumbler.g");
  s.N = c.integer("tumbler.particles");
  s.f2 = c.real("tumbler.species2_fraction");
  s.dmax = std::max(s.d, s.d2) * (1.0 + s.p);
  if (s.Lz < 2.0 * (s.dmax + 0.2 * s.dmax) + 0.01 * s.d)
    c.fail("tumbler.depth", "the periodic depth must exceed twice the interaction range (~2.4 d_max)");
  if (c.boolean("tumbler.baffle")) {
    s.baffle_len = c.real("tumbler.baffle_length") * s.R;
    s.phases = static_cast<int>(c.integer("tumbler.phase_bins"));
  }
  s.Fr = s.omega * s.omega * s.R / s.g;
  if (s.Fr < 1e-4 || s.Fr > 1e-2)
    s.warnings.push_back("Froude number w^2 R/g = " + std::to_string(s.Fr) +
                         " is outside the rolling regime 1e-4..1e-2 (src/physics.md §2.2)");
  return s;
}

}  // namespace segflow::dem::scenes::tumbler
