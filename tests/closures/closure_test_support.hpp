// Shared fixtures of the closure tests: mixtures, contexts, and the record of which registered
// models have hand-computed tests (a model registered without one makes the suite fail).
#pragma once
#include <memory>
#include <set>
#include <string>

#include "models/mixture.hpp"
#include "models/closure.hpp"
#include "models/rheology_functions.hpp"

namespace segflow::testing {

inline Species sphere(const std::string& name, double d, double rho) {
  Species s;
  s.name = name;
  s.d = d;
  s.rho = rho;
  s.shape = "sphere";
  s.d_eff = d;
  return s;
}

inline Mixture mixture_of(Species s1, Species s2, double surface_tension = 0.0) {
  Mixture m;
  m.s1 = s1;
  m.s2 = s2;
  m.surface_tension = surface_tension;
  return m;
}

// Thesis shear-cell materials (src/physics.md §7): 9 mm acetate 1300 kg/m^3 over glass 2700 kg/m^3.
inline Mixture density_mixture() { return mixture_of(sphere("acetate", 9e-3, 1300), sphere("glass", 9e-3, 2700)); }
// 9 mm over 4.5 mm acetate: r = 1/2.
inline Mixture size_mixture() { return mixture_of(sphere("large", 9e-3, 1300), sphere("small", 4.5e-3, 1300)); }
// Larger and lighter species 1: both effects make it rise.
inline Mixture size_and_density_mixture() {
  return mixture_of(sphere("large acetate", 9e-3, 1300), sphere("small glass", 4.5e-3, 2700));
}
// Ch. 7: 6 mm acetate and glass wetted by water (gamma_lv = 0.072 N/m).
inline Mixture wet_density_mixture() {
  return mixture_of(sphere("acetate", 6e-3, 1300), sphere("glass", 6e-3, 2700), 0.072);
}
inline Mixture identical_mixture() { return mixture_of(sphere("a", 9e-3, 1300), sphere("b", 9e-3, 1300)); }

// The [rheology] values the hand computations use, set explicitly so that a later refit of the
// defaults does not silently change the inputs: z_c = 2, I_c = 0.5, a = 1/3 and 1,
// phi = 0.60 - 0.16 I, T_bar = 1 * I^-1/2.
inline ParamValues default_rheology() {
  ParamValues p;
  p.set("I_c", 0.5);
  p.set("z_c", 2.0);
  p.set("a_low", 1.0 / 3.0);
  p.set("a_high", 1.0);
  p.set("phi_max", 0.60);
  p.set("b", 0.16);
  p.set("T0", 1.0);
  p.set("n_T", 0.5);
  return resolve_params(rheology_param_specs(), p, "rheology");
}

// Owns the mixture the context points to.
struct ClosureUnderTest {
  Mixture mixture;
  ClosureContext ctx;
  std::unique_ptr<Closure> closure;
  ClosureUnderTest(const std::string& model, Mixture m, const ParamValues& params = {},
                   const ParamValues& rheology = default_rheology())
      : mixture(std::move(m)) {
    ctx.mixture = &mixture;
    ctx.rheology = rheology;
    closure = ClosureRegistry::instance().create(model, params, ctx);
  }
  ClosureUnderTest(const ClosureUnderTest&) = delete;
  ClosureUnderTest& operator=(const ClosureUnderTest&) = delete;
  double w_s(const FlowState& s) const { return closure->w_s(s); }
};

inline FlowState state(double c, double shear_rate, double pressure, double inertia, double g_n = 9.81,
                       double tan_theta = 0.0) {
  FlowState s;
  s.c = c;
  s.shear_rate = shear_rate;
  s.pressure = pressure;
  s.inertia = inertia;
  s.g_n = g_n;
  s.tan_theta = tan_theta;
  return s;
}

// Models with hand-computed tests; filled at static initialisation by HAND_COMPUTED_TEST.
inline std::set<std::string>& hand_computed_models() {
  static std::set<std::string> names;
  return names;
}
inline bool mark_hand_computed(const std::string& model) {
  hand_computed_models().insert(model);
  return true;
}

}  // namespace segflow::testing

// A hand-computed test of one registered model (at least two states, derivations in comments).
#define HAND_COMPUTED_TEST(Tag, model_name)                                                \
  static const bool hand_computed_registered_##Tag =                                      \
      ::segflow::testing::mark_hand_computed(model_name);                                 \
  TEST(HandComputed, Tag)
