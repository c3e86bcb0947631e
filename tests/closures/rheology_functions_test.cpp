// The shared rheology functions and the validity warnings of the closures.
#include <gtest/gtest.h>

#include <cmath>

#include "closure_test_support.hpp"
#include "models/closure_checks.hpp"
#include "models/rheology_functions.hpp"

namespace segflow::testing {
namespace {

bool any_contains(const std::vector<std::string>& v, const std::string& needle) {
  for (const auto& s : v)
    if (s.find(needle) != std::string::npos) return true;
  return false;
}

TEST(RheologyFunctions, BondNumberMatchesThesisValues) {
  // Bo_g = 3 gamma_lv / (2 R^2 rho g), water 0.072 N/m, glass 2700 kg/m^3 (Eq. 7-1):
  // 6 mm: 0.216 / (2 * 9e-6 * 2700 * 9.81) = 0.4531; 2 mm: 0.216 / (2 * 1e-6 * 2700 * 9.81) = 4.0775.
  // The thesis prints 0.45 and 4.08 (two/three significant digits).
  EXPECT_NEAR(granular_bond_number(0.072, 6e-3, 2700, 9.81), 0.45, 0.005);
  EXPECT_NEAR(granular_bond_number(0.072, 2e-3, 2700, 9.81), 4.08, 0.005);
  EXPECT_NEAR(granular_bond_number(0.072, 6e-3, 2700, 9.81), 0.4530524408, 1e-9);
  // Bo_g ~ 1/d^2: a factor 3 in d is a factor 9.
  EXPECT_NEAR(granular_bond_number(0.072, 2e-3, 2700, 9.81) / granular_bond_number(0.072, 6e-3, 2700, 9.81), 9.0,
              1e-12);
}

TEST(RheologyFunctions, CoordinationIsContinuousTwoRegimePowerLaw) {
  ParamValues p;
  p.set("z_c", 3.0);
  p.set("I_c", 0.4);
  p.set("a_low", 0.295);
  p.set("a_high", 1.164);
  const RheologyFunctions rf(p);
  EXPECT_DOUBLE_EQ(rf.z(0.4), 3.0);
  // Continuity at I_c: the two branches meet to O(eps).
  EXPECT_NEAR(rf.z(0.4 * (1 - 1e-12)), rf.z(0.4 * (1 + 1e-12)), 1e-10);
  // Exponents: log slope of each branch.
  EXPECT_NEAR(std::log(rf.z(0.2) / rf.z(0.1)) / std::log(2.0), -0.295, 1e-12);
  EXPECT_NEAR(std::log(rf.z(1.6) / rf.z(0.8)) / std::log(2.0), -1.164, 1e-12);
  EXPECT_NEAR(rf.z_times_I(0.2), rf.z(0.2) * 0.2, 1e-14);
  EXPECT_EQ(rf.z_times_I(0.0), 0.0);
  // Tracer coordination Z_s = r^2 Z_bulk.
  EXPECT_NEAR(rf.z_tracer(0.3, 0.5), 0.25 * rf.z(0.3), 1e-14);
}

TEST(RheologyFunctions, PackingTemperatureAndSeparation) {
  const RheologyFunctions rf(default_rheology());  // phi = 0.60 - 0.16 I, T_bar = I^-1/2
  EXPECT_NEAR(rf.phi(0.5), 0.52, 1e-15);  // Ch. 4: phi ~ 0.52 at the I = 0.5 transition
  EXPECT_NEAR(rf.phi(0.0), 0.60, 1e-15);
  EXPECT_EQ(rf.phi(100.0), RheologyFunctions::phi_floor());
  EXPECT_NEAR(rf.T_bar(0.25), 2.0, 1e-14);
  EXPECT_NEAR(rf.sqrt_T_bar_times_I(0.25), std::sqrt(2.0) * 0.25, 1e-15);
  // lambda = (phi0/phi)^(1/3) - 1: phi0/phi = 8 gives 1 (Eq. 6-6).
  EXPECT_NEAR(mean_radial_separation(0.0925, 0.74), 1.0, 1e-14);
  // Bad [rheology] values are rejected.
  ParamValues bad;
  bad.set("phi_max", 0.9);
  EXPECT_THROW(RheologyFunctions{bad}, InputError);
}

TEST(RheologyFunctions, CapillaryToCollisionAndAdjustedCoordination) {
  // F_c = pi d gamma, F_z = alpha pi d^2 P / 4: ratio 4 gamma/(alpha d P); 6 mm, 78 Pa: 0.288/4.68.
  EXPECT_NEAR(capillary_to_collision_ratio(0.072, 6e-3, 78, 10), 0.288 / 4.68, 1e-15);
  EXPECT_NEAR(capillary_force(0.072, 6e-3) / collision_force(10, 6e-3, 78), 0.288 / 4.68, 1e-15);
  EXPECT_NEAR(adjusted_coordination(4.0, 0.25), 3.0, 1e-15);
  EXPECT_EQ(adjusted_coordination(4.0, 1.5), 0.0);  // cohesion dominates: no driving contacts
  EXPECT_EQ(capillary_to_collision_ratio(0.0, 6e-3, 78, 10), 0.0);
}

TEST(ValidityWarnings, CapillaryAboveLimit) {
  // 2 mm wet glass at 17 Pa: F_c/F_z = 0.288 / (10 * 0.002 * 17) = 0.847 > 0.2.
  ClosureUnderTest t("rheology-wet", mixture_of(sphere("a", 2e-3, 1300), sphere("g", 2e-3, 2700), 0.072));
  EXPECT_TRUE(any_contains(t.closure->validity_warnings(state(0.5, 10, 17, 0.5)), "F_c/F_z"));
  // 160 Pa: 0.288 / 3.2 = 0.09: no warning.
  EXPECT_FALSE(any_contains(t.closure->validity_warnings(state(0.5, 10, 160, 0.5)), "F_c/F_z"));
  ClosureUnderTest family("rheology", mixture_of(sphere("a", 2e-3, 1300), sphere("g", 2e-3, 2700), 0.072));
  EXPECT_TRUE(any_contains(family.closure->validity_warnings(state(0.5, 10, 17, 0.5)), "F_c/F_z"));
}

TEST(ValidityWarnings, SpontaneousPercolationAndFittedSizeRange) {
  // r = 0.1 < 2/sqrt(3) - 1 = 0.1547: every size model warns of spontaneous percolation.
  const Mixture tiny = mixture_of(sphere("l", 10e-3, 1300), sphere("s", 1e-3, 1300));
  const Mixture fitted = size_mixture();  // r = 0.5
  const Mixture near_one = mixture_of(sphere("l", 10e-3, 1300), sphere("s", 9e-3, 1300));  // r = 0.9
  for (const char* name : {"size-linear", "size-log", "rheology-size", "rheology"}) {
    ClosureUnderTest a(name, tiny), b(name, fitted), c(name, near_one);
    const FlowState s = state(0.5, 10, 78, 0.3);
    EXPECT_TRUE(any_contains(a.closure->validity_warnings(s), "spontaneous")) << name;
    EXPECT_TRUE(b.closure->validity_warnings(s).empty()) << name;
    EXPECT_TRUE(any_contains(c.closure->validity_warnings(s), "outside the fitted range")) << name;
  }
  // At the range's end up to rounding of the diameters (r = 0.75 + 1e-12): inside, no warning.
  const Mixture at_end = mixture_of(sphere("l", 3e-3, 1300), sphere("s", 2.25e-3 * (1 + 1e-12), 1300));
  ClosureUnderTest e("rheology-size", at_end);
  EXPECT_FALSE(any_contains(e.closure->validity_warnings(state(0.5, 10, 78, 0.3)), "outside the fitted range"));
}

TEST(ValidityWarnings, InertiaOutsideFittedRange) {
  for (const char* name : {"rheology-density", "rheology-size", "rheology-wet", "rheology"}) {
    ClosureUnderTest t(name, std::string(name) == "rheology-size" ? size_mixture() : density_mixture());
    EXPECT_TRUE(any_contains(t.closure->validity_warnings(state(0.5, 10, 78, 0.02)), "inertia number")) << name;
    EXPECT_TRUE(any_contains(t.closure->validity_warnings(state(0.5, 10, 78, 3.0)), "inertia number")) << name;
    EXPECT_FALSE(any_contains(t.closure->validity_warnings(state(0.5, 10, 78, 0.7)), "inertia number")) << name;
  }
}

TEST(ValidityWarnings, ModelAppliedToTheWrongContrast) {
  ClosureUnderTest density_on_size("rheology-density", size_and_density_mixture());
  EXPECT_TRUE(any_contains(density_on_size.closure->validity_warnings(state(0.5, 10, 78, 0.3)), "different size"));
  ClosureUnderTest size_on_density("size-log", size_and_density_mixture());
  EXPECT_TRUE(any_contains(size_on_density.closure->validity_warnings(state(0.5, 10, 78, 0.3)), "different density"));
}

}  // namespace
}  // namespace segflow::testing
