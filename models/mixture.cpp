#include "models/mixture.hpp"

#include <cmath>
#include <limits>

#include "core/case.hpp"
#include "models/shape.hpp"

namespace segflow {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool rel_differ(double a, double b) { return std::abs(a - b) > 1e-9 * std::max(std::abs(a), std::abs(b)); }

void declare_species(Schema& s, const std::string& t, const std::string& name, double d, double rho) {
  s.add(string_key(t + ".name", name, {}, "label used in output"));
  s.add(real_key(t + ".d", "m", d, 0.0, 1.0, "particle diameter (cylinder: its diameter)", true));
  s.add(real_key(t + ".rho", "kg/m^3", rho, 0.0, 25000.0, "particle (solid) density", true));
  s.add(string_key(t + ".shape", std::string("sphere"), {"sphere", "cylinder"}, "particle shape"));
  s.add(real_key(t + ".length", "m", 0.0, 0.0, 1.0, "cylinder length (shape = cylinder only)"));
  std::string methods;
  for (const auto& n : shape_method_names()) methods += (methods.empty() ? "" : "; ") + n + ": " + shape_method_doc(n);
  s.add(string_key(t + ".shape_method", default_shape_method(), shape_method_names(),
                   "effective sphere diameter of a cylinder (Ch. 8; shape = cylinder only): " + methods));
}
}  // namespace

bool Mixture::differs_in_density() const { return rel_differ(s1.rho, s2.rho); }
bool Mixture::differs_in_size() const { return rel_differ(s1.d_eff, s2.d_eff); }

double effective_diameter(const Species& s) {
  if (s.shape == "cylinder") return effective_sphere_diameter(s.d, s.length, s.shape_method);
  return s.d;
}

void declare_mixture_keys(Schema& s) {
  s.add_table_doc("mixture", "Binary mixture; species 1 is the rising one (larger or lighter).");
  s.add(real_key("mixture.c0", "-", 0.5, 0.0, 1.0, "mean volume fraction of species 1", false));
  s.add_table_doc("species1", "The rising species (larger or lighter).");
  declare_species(s, "species1", "acetate", 9e-3, 1300.0);
  s.add_table_doc("species2", "The sinking species (smaller or heavier).");
  declare_species(s, "species2", "glass", 9e-3, 2700.0);
  s.add_table_doc("liquid", "Interstitial liquid (Ch. 7); surface_tension = 0 means dry.");
  s.add(real_key("liquid.surface_tension", "N/m", 0.0, 0.0, 1.0, "liquid-vapour surface tension gamma_lv"));
  s.add(real_key("gravity.g", "m/s^2", 9.81, 0.0, 1000.0, "gravitational acceleration", true));
}

Mixture mixture_from_case(const Case& c, std::vector<std::string>& warnings) {
  Mixture m;
  m.c0 = c.real("mixture.c0");
  if (m.c0 <= 0.0 || m.c0 >= 1.0)
    c.fail("mixture.c0", "expected a number in (0, 1): a pure species has nothing to segregate");
  auto read = [&](const std::string& t) {
    Species s;
    s.name = c.str(t + ".name");
    s.d = c.real(t + ".d");
    s.rho = c.real(t + ".rho");
    s.shape = c.str(t + ".shape");
    s.length = c.real(t + ".length");
    if (s.shape == "cylinder" && !(s.length > 0.0))
      c.fail(t + ".length", "a cylinder needs length > 0 m");
    if (s.shape == "sphere" && s.length != 0.0)
      c.fail(t + ".length", "length is only used when shape = \"cylinder\"");
    s.shape_method = c.str(t + ".shape_method");
    // A resolved case states every default, so only a non-default method on a sphere is an error.
    if (s.shape == "sphere" && c.given(t + ".shape_method") && s.shape_method != default_shape_method())
      c.fail(t + ".shape_method", "shape_method is only used when shape = \"cylinder\"");
    s.d_eff = effective_diameter(s);  // Ch. 8: a cylinder segregates as a sphere of d_eff
    return s;
  };
  m.s1 = read("species1");
  m.s2 = read("species2");
  m.surface_tension = c.real("liquid.surface_tension");
  m.g = c.real("gravity.g");
  const bool s1_lighter = m.s1.rho < m.s2.rho && std::abs(m.s1.rho - m.s2.rho) > 1e-9 * m.s2.rho;
  const bool s1_heavier = m.s1.rho > m.s2.rho && std::abs(m.s1.rho - m.s2.rho) > 1e-9 * m.s1.rho;
  const bool s1_larger = m.s1.d_eff > m.s2.d_eff * (1 + 1e-9);
  const bool s1_smaller = m.s1.d_eff < m.s2.d_eff * (1 - 1e-9);
  if ((s1_heavier && !s1_larger) || (s1_smaller && !s1_lighter))
    c.fail(s1_heavier ? "species1.rho" : "species1.d",
           "species 1 must be the rising species (larger or lighter); swap [species1] and "
           "[species2] and use mixture.c0 -> 1 - c0");
  if ((s1_heavier && s1_larger) || (s1_lighter && s1_smaller))
    warnings.push_back("species 1 is larger and heavier (or smaller and lighter): size and density effects compete, "
                       "so w_s may change sign");
  return m;
}

Mixture thesis_default_mixture() {
  Mixture m;
  m.s1 = {"acetate", 9e-3, 1300.0, "sphere", 0.0, 9e-3, "2d-flowing"};
  m.s2 = {"glass", 9e-3, 2700.0, "sphere", 0.0, 9e-3, "2d-flowing"};
  m.c0 = 0.5;
  return m;
}

}  // namespace segflow
