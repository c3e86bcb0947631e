// Consistency over every registered closure, found by name in the registry (no list kept here).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "closure_test_support.hpp"

namespace segflow::testing {
namespace {

std::vector<std::string> registered() { return ClosureRegistry::instance().names(); }

struct NamedMixture {
  const char* label;
  Mixture mixture;
};
// Mixtures in which species 1 rises by every effect it has (no competition): w_s >= 0.
std::vector<NamedMixture> rising_mixtures() {
  return {{"density", density_mixture()},
          {"size", size_mixture()},
          {"size and density", size_and_density_mixture()},
          {"wet density", wet_density_mixture()},
          {"identical", identical_mixture()}};
}

std::vector<FlowState> states() {
  std::vector<FlowState> out;
  for (double c : {0.0, 0.3, 0.7, 1.0})
    for (double shear : {5.0, 40.0})
      for (double P : {78.0, 600.0})
        for (double I : {0.05, 0.3, 0.5, 0.9, 1.6})
          for (double tan_theta : {0.0, 0.6}) out.push_back(state(c, shear, P, I, 9.81, tan_theta));
  return out;
}

// Parameters moved off their defaults but kept in range, so that optional terms (K_c...) are live.
ParamValues perturbed_params(const std::string& model) {
  ParamValues p;
  for (const auto& spec : ClosureRegistry::instance().get(model).params) {
    double v = std::isfinite(spec.max) ? spec.default_value + 0.25 * (spec.max - spec.default_value)
                                       : 1.5 * spec.default_value + 0.1;
    if (!spec.in_range(v)) v = spec.default_value;
    p.set(spec.name, v);
  }
  return p;
}

TEST(RegistryConsistency, ClosuresAreRegistered) {
  // The thesis models of src/physics.md §3 must all be reachable by name.
  for (const char* name : {"constant", "buoyancy", "drag", "size-linear", "size-log", "rheology-density",
                           "rheology-size", "rheology-wet", "rheology"})
    EXPECT_TRUE(ClosureRegistry::instance().contains(name)) << name;
}

TEST(RegistryConsistency, EveryModelHasAHandComputedTest) {
  for (const auto& name : registered())
    EXPECT_TRUE(hand_computed_models().count(name))
        << "closure '" << name << "' is registered but has no HAND_COMPUTED_TEST in tests/closures";
}

TEST(RegistryConsistency, EveryModelDescribesItself) {
  for (const auto& [name, e] : ClosureRegistry::instance().entries()) {
    EXPECT_FALSE(e.description.empty()) << name;
    EXPECT_FALSE(e.equation.empty()) << name;
    EXPECT_NE(e.reference.find("Eq."), std::string::npos) << name << ": reference cites no thesis equation";
    EXPECT_FALSE(e.regime.empty()) << name;
    for (const auto& p : e.params) {
      EXPECT_FALSE(p.unit.empty()) << name << "." << p.name;
      EXPECT_FALSE(p.doc.empty()) << name << "." << p.name;
      EXPECT_TRUE(p.in_range(p.default_value)) << name << "." << p.name << " default outside its range";
    }
  }
}

TEST(RegistryConsistency, FluxVanishesAtPureSpeciesAndIsFinite) {
  for (const auto& name : registered())
    for (const auto& [label, m] : rising_mixtures()) {
      ClosureUnderTest t(name, m);
      for (FlowState s : states()) {
        const double w = t.w_s(s);
        ASSERT_TRUE(std::isfinite(w)) << name << " on " << label << " at c = " << s.c << ", I = " << s.inertia;
        if (s.c == 0.0 || s.c == 1.0) EXPECT_EQ(w * s.c * (1.0 - s.c), 0.0) << name << " on " << label;
      }
    }
}

TEST(RegistryConsistency, IdenticalSpeciesDoNotSegregate) {
  // `constant` imposes w_s by definition, independent of the species: it is the one exception.
  for (const auto& name : registered()) {
    if (name == "constant") continue;
    ClosureUnderTest t(name, identical_mixture());
    ClosureUnderTest wet(name, mixture_of(sphere("a", 6e-3, 2500), sphere("b", 6e-3, 2500), 0.072));
    for (const FlowState& s : states()) {
      EXPECT_EQ(t.w_s(s), 0.0) << name << " at c = " << s.c << ", I = " << s.inertia;
      EXPECT_EQ(wet.w_s(s), 0.0) << name << " (wet) at c = " << s.c;
    }
  }
}

TEST(RegistryConsistency, RisingSpeciesHasNonNegativeVelocity) {
  for (const auto& name : registered())
    for (const auto& [label, m] : rising_mixtures())
      for (const ParamValues& p : {ParamValues{}, perturbed_params(name)}) {
        ClosureUnderTest t(name, m, p);
        for (const FlowState& s : states()) EXPECT_GE(t.w_s(s), 0.0) << name << " on " << label;
      }
}

TEST(RegistryConsistency, SwappingTheSpeciesReversesTheSign) {
  // Species 1 sinking instead of rising (a mixture_from_case would reject it; the closure must
  // still follow the sign convention): w_s <= 0.
  for (const auto& name : registered()) {
    if (name == "constant") continue;
    ClosureUnderTest t(name, mixture_of(sphere("glass", 9e-3, 2700), sphere("acetate", 9e-3, 1300)));
    for (const FlowState& s : states()) EXPECT_LE(t.w_s(s), 0.0) << name;
  }
}

double max_fd_error_seen = 0.0;

TEST(RegistryConsistency, AnalyticDerivativeMatchesFiniteDifference) {
  // Central difference, h = 1e-5: truncation ~ h^2 w''' / 6 and round-off ~ 1e-16 w / h, both
  // far below 1e-7 (|w| + |dw/dc|) for these polynomial-in-c models.
  const double h = 1e-5;
  for (const auto& name : registered())
    for (const auto& [label, m] : rising_mixtures())
      for (const ParamValues& p : {ParamValues{}, perturbed_params(name)}) {
        ClosureUnderTest t(name, m, p);
        for (double c : {0.2, 0.5, 0.8})
          for (double I : {0.3, 0.9}) {
            FlowState s = state(c, 20.0, 150.0, I, 9.81, 0.5);
            FlowState lo = s, hi = s;
            lo.c -= h;
            hi.c += h;
            const double fd = (t.w_s(hi) - t.w_s(lo)) / (2 * h);
            if (!t.closure->depends_on_c()) {
              EXPECT_NEAR(fd, 0.0, 1e-9 * (std::abs(t.w_s(s)) + 1e-30) / h) << name << " on " << label;
            }
            if (!t.closure->has_dws_dc()) continue;
            const double analytic = t.closure->dws_dc(s);
            const double err = std::abs(analytic - fd);
            const double scale = std::abs(t.w_s(s)) + std::abs(analytic);
            if (scale > 0) max_fd_error_seen = std::max(max_fd_error_seen, err / scale);
            EXPECT_LE(err, 1e-7 * scale + 1e-300) << name << " on " << label << " at c = " << c;
          }
      }
  RecordProperty("max_relative_fd_error", std::to_string(max_fd_error_seen));
  std::printf("max relative |analytic - FD| dw_s/dc over all models: %.3g\n", max_fd_error_seen);
}

TEST(RegistryConsistency, BadParametersAreRejected) {
  const Mixture m = density_mixture();
  ClosureContext ctx;
  ctx.mixture = &m;
  ctx.rheology = default_rheology();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [name, e] : ClosureRegistry::instance().entries()) {
    ParamValues unknown;
    unknown.set("no_such_parameter", 1.0);
    EXPECT_THROW(ClosureRegistry::instance().create(name, unknown, ctx), InputError) << name;
    for (const auto& spec : e.params) {
      std::vector<double> bad = {nan};
      if (std::isfinite(spec.max)) bad.push_back(spec.max * 2 + 1);
      if (std::isfinite(spec.min)) bad.push_back(spec.min_exclusive ? spec.min : spec.min - 1);
      for (double v : bad) {
        ParamValues p;
        p.set(spec.name, v);
        EXPECT_THROW(ClosureRegistry::instance().create(name, p, ctx), InputError) << name << "." << spec.name << " = " << v;
      }
    }
  }
}

TEST(RegistryConsistency, UnknownModelNamesTheValidOnes) {
  const Mixture m = density_mixture();
  ClosureContext ctx;
  ctx.mixture = &m;
  try {
    ClosureRegistry::instance().create("no-such-model", {}, ctx);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rheology-density"), std::string::npos);
  }
}

}  // namespace
}  // namespace segflow::testing
