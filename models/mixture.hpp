// The binary mixture of a continuum case. Species 1 is the *rising* one (larger or lighter),
// species 2 the sinking one (src/physics.md §0); `c` is the volume fraction of species 1.
#pragma once
#include <string>
#include <vector>

namespace segflow {

class Case;
class Schema;

struct Species {
  std::string name;
  double d = 0.0;       // m, sphere diameter, or cylinder diameter when shape = "cylinder"
  double rho = 0.0;     // kg/m^3
  std::string shape;    // "sphere" | "cylinder"
  double length = 0.0;  // m, cylinder length (0 for spheres)
  double d_eff = 0.0;   // m, effective sphere diameter used by the size closures
  std::string shape_method = "2d-flowing";  // Ch. 8 method giving d_eff of a cylinder
};

struct Mixture {
  Species s1, s2;
  double c0 = 0.5;               // initial / mean volume fraction of species 1
  double surface_tension = 0.0;  // N/m; 0 means dry
  double g = 9.81;               // m/s^2

  double d_mean(double c) const { return c * s1.d_eff + (1.0 - c) * s2.d_eff; }
  double rho_mean(double c) const { return c * s1.rho + (1.0 - c) * s2.rho; }
  double rho_light() const { return s1.rho < s2.rho ? s1.rho : s2.rho; }
  double rho_heavy() const { return s1.rho < s2.rho ? s2.rho : s1.rho; }
  double d_large() const { return s1.d_eff > s2.d_eff ? s1.d_eff : s2.d_eff; }
  double d_small() const { return s1.d_eff > s2.d_eff ? s2.d_eff : s1.d_eff; }
  bool differs_in_density() const;  // relative difference above 1e-9
  bool differs_in_size() const;     // in effective diameter
  bool wet() const { return surface_tension > 0.0; }
  // Size ratio r = d_small/d_large <= 1 (src/physics.md §0), from effective diameters.
  double size_ratio() const { return d_small() / d_large(); }
  bool s1_lighter() const { return differs_in_density() && s1.rho < s2.rho; }
  bool s1_larger() const { return differs_in_size() && s1.d_eff > s2.d_eff; }
};

// d_eff of a species from its shape: d for a sphere, the Ch. 8 method for a cylinder.
double effective_diameter(const Species& s);

// Declares [mixture], [species1], [species2], [liquid] keys.
void declare_mixture_keys(Schema& schema);
// Builds and checks the mixture; warns (into `warnings`) about doubtful input.
Mixture mixture_from_case(const Case& c, std::vector<std::string>& warnings);
// The thesis default mixture for `segflow closure` with no case: acetate and glass at 9 mm.
Mixture thesis_default_mixture();

}  // namespace segflow
