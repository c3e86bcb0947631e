// Pieces shared by the shear-cell and tumbler scenes: a portable random stream, the stiffness
// scale factor (speed vs accuracy), extra material tables, and the rough particle walls.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "dem/engine.hpp"

namespace segflow::dem::scenes {

// Uniform [0,1) from the raw mt19937_64 bits: the std distributions are implementation-defined,
// so a seed would not reproduce the same bed on another standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(uniform() * n) % n; }
  double normal();  // Box-Muller on uniform()

 private:
  std::mt19937_64 g_;
};

// `stiffness.factor` multiplies every particle's Young's modulus. The Thornton yield pressure is
// scaled by factor^(4/5) so that the yield velocity V_y ~ (p_y^5 R^3 / (E^4 m))^(1/2), and with it
// the whole restitution curve e(V_y/V_i), is unchanged: softening only buys a bigger time step
// (dt ~ E^(-1/2)) at the price of larger overlaps.
void declare_stiffness(Schema& s);
Material apply_stiffness(Material m, double factor);

// A material table with the same keys as [material] (E, nu, rho, yield_stress, mu, wet) whose
// unset keys fall back to [material]; read with material_like().
void declare_material_table(Schema& s, const std::string& table, const std::string& what);
Material material_like(const Case& c, const std::string& table);

// A scene's materials with stiffness.factor applied: [material], a second table whose unset keys
// fall back to it (material_like), and the particle walls (as [material], named "wall").
struct SceneMaterials {
  Material first, second, wall;
};
SceneMaterials scene_materials(const Case& c, const std::string& second_table);

// A scene's optional output file named by a case key ("" = none), checked before any work: a
// directory, a missing or unwritable folder is refused at the key's position (exit 2).
void check_output_key(const Case& c, const std::string& key);

// Polydisperse diameter: uniform in d (1 - p, 1 + p).
inline double draw_diameter(Rng& rng, double d, double p) { return d * (1.0 + p * (2.0 * rng.uniform() - 1.0)); }

}  // namespace segflow::dem::scenes
