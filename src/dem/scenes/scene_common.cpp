#include "dem/scenes/scene_common.hpp"

#include "io/atomic_file.hpp"

#include <cmath>

#include "dem/dem_case.hpp"

namespace segflow::dem::scenes {

double Rng::normal() {
  const double u1 = 1.0 - uniform(), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void declare_stiffness(Schema& s) {
  s.add_table_doc("stiffness", "speed vs accuracy: softer particles take bigger time steps");
  s.add(real_key("stiffness.factor", "-", 1.0, 0.0, 1.0,
                 "multiplies E of every particle (p_y by factor^0.8, keeping e(V) unchanged); "
                 "1 = the given material, 1e-3 = 1000x softer (dt ~ 30x larger)",
                 true));
}

Material apply_stiffness(Material m, double f) {
  m.E *= f;
  if (std::isfinite(m.yield_stress)) m.yield_stress *= std::pow(f, 0.8);
  return m;
}

void declare_material_table(Schema& s, const std::string& t, const std::string& what) {
  s.add_table_doc(t, what + " (unset keys: as [material])");
  s.add(real_key(t + ".E", "Pa", std::nullopt, 0.0, 1e13, "Young's modulus", true));
  s.add(real_key(t + ".nu", "-", std::nullopt, 0.0, 0.5, "Poisson's ratio"));
  s.add(real_key(t + ".rho", "kg/m^3", std::nullopt, 0.0, 1e5, "density", true));
  s.add(real_key(t + ".yield_stress", "Pa", std::nullopt, 0.0, 1e12, "Thornton limiting contact pressure (0: elastic)"));
  s.add(real_key(t + ".mu", "-", std::nullopt, 0.0, 10.0, "Coulomb sliding friction coefficient"));
  s.add(string_key(t + ".wet", std::string("inherit"), {"inherit", "true", "false"},
                   "carries liquid (liquid bridges; needs dem.bridge_law)"));
}

Material material_like(const Case& c, const std::string& t) {
  Material m = material_from(c, "material");
  m.name = t;
  if (c.has(t + ".E")) m.E = c.real(t + ".E");
  if (c.has(t + ".nu")) m.nu = c.real(t + ".nu");
  if (c.has(t + ".rho")) m.rho = c.real(t + ".rho");
  if (c.has(t + ".yield_stress")) {
    const double y = c.real(t + ".yield_stress");
    m.yield_stress = y > 0.0 ? y : std::numeric_limits<double>::infinity();
  }
  if (c.has(t + ".mu")) m.mu = c.real(t + ".mu");
  const std::string& w = c.str(t + ".wet");
  if (w != "inherit") m.wet = w == "true";
  if (m.wet && c.str("dem.bridge_law") == "none")
    c.fail(t + ".wet", "wet particles need a liquid-bridge law: set dem.bridge_law (e.g. \"mikami\")");
  return m;
}

SceneMaterials scene_materials(const Case& c, const std::string& second_table) {
  const double factor = c.real("stiffness.factor");
  SceneMaterials m;
  m.first = apply_stiffness(material_from(c, "material"), factor);
  m.second = apply_stiffness(material_like(c, second_table), factor);
  m.wall = m.first;
  m.wall.name = "wall";
  return m;
}

void check_output_key(const Case& c, const std::string& key) {
  if (c.str(key).empty()) return;
  try {
    check_destination(c.str(key), key);
  } catch (const InputError& e) {
    c.fail(key, e.what());
  }
}

}  // namespace segflow::dem::scenes
