// Hand-computed values: each registered model at two states, the arithmetic written out.
// Numbers are typed to 10 significant digits, so they are checked to a relative 1e-9.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "closure_test_support.hpp"

namespace segflow::testing {
namespace {

constexpr double kRel = 1e-9;
#define EXPECT_REL(actual, expected) EXPECT_NEAR((actual), (expected), kRel * std::abs(expected))

HAND_COMPUTED_TEST(Constant, "constant") {
  // w_s is the parameter, whatever the state.
  ParamValues p;
  p.set("w_s", 2.5e-3);
  ClosureUnderTest t("constant", density_mixture(), p);
  EXPECT_EQ(t.w_s(state(0.5, 10, 78, 0.3)), 2.5e-3);
  EXPECT_EQ(t.w_s(state(0.1, 40, 300, 1.2)), 2.5e-3);
}

HAND_COMPUTED_TEST(Buoyancy, "buoyancy") {
  // w_s = Pe k_D gamma_dot d (1 - rho_l/rho_h), rho_l/rho_h = 1300/2700 = 0.4814814815.
  // (1) Pe = 1, gamma_dot = 10 1/s, d = 9 mm: 0.042 * 10 * 0.009 * 0.5185185185 = 1.96e-3 m/s.
  ClosureUnderTest a("buoyancy", density_mixture());
  EXPECT_REL(a.w_s(state(0.5, 10, 78, 0.3)), 1.96e-3);
  // (2) Pe = 2, gamma_dot = 30 1/s: 2 * 0.042 * 30 * 0.009 * 0.5185185185 = 1.176e-2 m/s.
  ParamValues p;
  p.set("Pe", 2.0);
  ClosureUnderTest b("buoyancy", density_mixture(), p);
  EXPECT_REL(b.w_s(state(0.2, 30, 78, 0.9)), 1.176e-2);
}

HAND_COMPUTED_TEST(Drag, "drag") {
  // w_s = (rho_h - rho_l) d^2 g_n gamma_dot / (6 B mu P), B = 10 pi = 31.41592654.
  // (1) shear cell, mu = mu_eff = 0.4, gamma_dot = 10, P = 78 Pa, g_n = 9.81:
  //     1400 * 8.1e-5 * 9.81 * 10 / (6 * 31.41592654 * 0.4 * 78) = 11.12454 / 5881.061 = 1.891587105e-3 m/s
  ClosureUnderTest t("drag", density_mixture());
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 0.3)), 1.891587105e-3);
  // (2) tumbler, theta = 30 deg: g_n = g cos(theta), P = rho_avg g d cos(theta) (Eq. 3-11),
  //     rho_avg = 2000, gamma_dot = 20. Then w_s = d gamma_dot (1 - rb) / (3 B (1 + rb) tan(theta)),
  //     rb = 0.4814814815: 0.009 * 20 * 0.5185185185 / (3 * 31.41592654 * 1.481481481 * 0.5773502692)
  //     = 0.09333333 / 80.61402 = 1.157790680e-3 m/s.
  const double theta = std::numbers::pi / 6.0;
  const double P = 2000 * 9.81 * 0.009 * std::cos(theta);
  EXPECT_REL(t.w_s(state(0.5, 20, P, 0.3, 9.81 * std::cos(theta), std::tan(theta))), 1.157790680e-3);
}

HAND_COMPUTED_TEST(SizeLinear, "size-linear") {
  // w_s = gamma_dot d_s [K_i + (1-c) K_c] (1 - r), d_s = 4.5 mm, r = 1/2.
  // (1) defaults K_i = 0.042, K_c = 0, gamma_dot = 10: 10 * 0.0045 * 0.042 * 0.5 = 9.45e-4 m/s.
  ClosureUnderTest a("size-linear", size_mixture());
  EXPECT_REL(a.w_s(state(0.5, 10, 78, 0.3)), 9.45e-4);
  // (2) K_c = 0.1, c = 0.2: 10 * 0.0045 * (0.042 + 0.8 * 0.1) * 0.5 = 2.745e-3 m/s,
  //     dw_s/dc = -gamma_dot d_s K_c (1 - r) = -10 * 0.0045 * 0.1 * 0.5 = -2.25e-3 m/s.
  ParamValues p;
  p.set("K_c", 0.1);
  ClosureUnderTest b("size-linear", size_mixture(), p);
  EXPECT_REL(b.w_s(state(0.2, 10, 78, 0.3)), 2.745e-3);
  EXPECT_REL(b.closure->dws_dc(state(0.2, 10, 78, 0.3)), -2.25e-3);
}

HAND_COMPUTED_TEST(SizeLog, "size-log") {
  // w_s = S gamma_dot, S = 0.26 d_s ln(d_l/d_s).
  // (1) r = 1/2: S = 0.26 d_s ln 2 = 0.26 * 0.0045 * 0.6931471806 = 8.109822013e-4 m; at gamma_dot = 10
  //     w_s = 8.109822013e-3 m/s.
  ClosureUnderTest a("size-log", size_mixture());
  EXPECT_REL(a.w_s(state(0.5, 10, 78, 0.3)), 0.26 * 4.5e-3 * std::log(2.0) * 10);
  EXPECT_REL(a.w_s(state(0.5, 10, 78, 0.3)), 8.109822013e-3);
  // (2) 4 mm over 3 mm, gamma_dot = 25: 0.26 * 0.003 * ln(4/3) * 25 = 0.26 * 0.003 * 0.2876820725 * 25
  //     = 5.609800413e-3 m/s.
  ClosureUnderTest b("size-log", mixture_of(sphere("l", 4e-3, 1300), sphere("s", 3e-3, 1300)));
  EXPECT_REL(b.w_s(state(0.7, 25, 78, 0.3)), 5.609800413e-3);
}

// Shared by the rheology models: z_c = 2, I_c = 0.5, a_low = 1/3, a_high = 1, so
//   z I = z_c I_c (I/I_c)^(2/3) below I_c  -> z I(0.25) = 0.5^(2/3) = 0.6299605249,
//   z I = z_c I_c = 1 above I_c            -> z I(1.0)  = 1.
// Density factor (rho - 1)/(k beta sqrt(rho)), rho = 2700/1300 = 2.076923077, k = 6, beta = 1:
//   1.076923077 / (6 * 1.441153384) = 0.1245441196.
// sqrt(g d) for 9 mm: sqrt(9.81 * 0.009) = 0.2971363323 m/s.

HAND_COMPUTED_TEST(RheologyDensity, "rheology-density") {
  ClosureUnderTest t("rheology-density", density_mixture());
  // (1) I = 0.25: 0.2971363323 * 0.6299605249 * 0.1245441196 = 2.331268640e-2 m/s.
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 0.25)), 2.331268640e-2);
  // (2) I = 1.0: 0.2971363323 * 1 * 0.1245441196 = 3.700658292e-2 m/s.
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 1.0)), 3.700658292e-2);
  // w_s ~ I^(2/3) below I_c: w(0.25)/w(0.125) = 2^(2/3).
  EXPECT_NEAR(t.w_s(state(0.5, 10, 78, 0.25)) / t.w_s(state(0.5, 10, 78, 0.125)), std::pow(2.0, 2.0 / 3.0), 1e-12);
  // Exactly flat above I_c (z I = z_c I_c): equal to round-off at 0.6, 1.0, 3.0 and at I_c itself.
  const double at_Ic = t.w_s(state(0.5, 10, 78, 0.5));
  for (double I : {0.6, 1.0, 3.0}) EXPECT_NEAR(t.w_s(state(0.5, 10, 78, I)), at_Ic, 4e-16 * at_Ic);
}

// closure.rho_power = q generalises Eq. 4-9's sqrt(rho) to rho^q (validation/fit/density_ratio.py):
// q = 0.2, rho = 2.076923077: rho^0.2 = 1.157401611, factor 1.076923077 / (6 * 1.157401611) = 0.1550776998;
// I = 1.0: 0.2971363323 * 0.1550776998 = 4.607921894e-2 m/s; I = 0.25: times 0.6299605249 = 2.902808895e-2.
// q = 0.5 given explicitly is Eq. 4-9 itself, to the bit.
TEST(RheologyDensityPower, HandValuesAndTheThesisLimit) {
  ParamValues q02;
  q02.set("rho_power", 0.2);
  ClosureUnderTest t("rheology-density", density_mixture(), q02);
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 1.0)), 4.607921894e-2);
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 0.25)), 2.902808895e-2);
  ClosureUnderTest fam("rheology", density_mixture(), q02);
  EXPECT_REL(fam.w_s(state(0.5, 10, 78, 1.0)), 4.607921894e-2);
  ParamValues q05;
  q05.set("rho_power", 0.5);
  ClosureUnderTest half("rheology-density", density_mixture(), q05), plain("rheology-density", density_mixture());
  EXPECT_EQ(half.w_s(state(0.5, 10, 78, 0.25)), plain.w_s(state(0.5, 10, 78, 0.25)));
  EXPECT_REL(plain.w_s(state(0.5, 10, 78, 1.0)), 3.700658292e-2);
}

HAND_COMPUTED_TEST(RheologySize, "rheology-size") {
  ClosureUnderTest t("rheology-size", size_mixture());
  // r = 1/2, d_l = 9 mm, A = 2.6, C = 2.7, phi0 = 0.74, lambda_power = 2, T_bar = I^-1/2 (the thesis set).
  // (1) I = 0.25: phi = 0.6 - 0.16 * 0.25 = 0.56; lambda = (0.74/0.56)^(1/3) - 1 = 0.09735689700;
  //     hole = (2.7 * 0.74/0.56)^(1/3) - 1 = 0.5280438559; net passage P(r) - P(1)
  //     = exp(-(0.5/0.5280438559)^2) - exp(-(1/0.5280438559)^2) = 0.4079532655 - 0.02769756915;
  //     times 1/lambda^2 = 105.5034237: 40.11827784; Z_s I = 0.25 * 0.6299605249 = 0.1574901312;
  //     sqrt(T_bar) = 0.25^-1/4 = 1.414213562;
  //     w_s = 0.2971363323 * 2.6 * 40.11827784 * 0.1574901312 * 1.414213562 = 6.903029525 m/s.
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 0.25)), 6.903029525);
  // (2) I = 1.0: phi = 0.44, lambda = 0.1892130903, hole = 0.6559514603,
  //     (exp(-(0.5/0.6559514603)^2) - exp(-(1/0.6559514603)^2))/lambda^2 = (0.5593234306 - 0.09787055498)
  //     * 27.93171758 = 12.88917140, Z_s I = 0.25, sqrt(T_bar) = 1: w_s = 2.489396726 m/s.
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 1.0)), 2.489396726);
  // Decreasing as r -> 1 and vanishing continuously there (physics.md §8 D1): hand values at
  // I = 0.25: r = 0.6: 6.463908009, r = 0.8: 3.394102862, r = 0.99: 0.1458273557,
  // r = 1 - 1e-6: 1.442633886e-5 m/s (linear in 1 - r).
  double previous = std::numeric_limits<double>::infinity();
  for (double r : {0.6, 0.7, 0.8, 0.9, 0.99, 1.0 - 1e-6}) {
    ClosureUnderTest u("rheology-size", mixture_of(sphere("l", 9e-3, 1300), sphere("s", r * 9e-3, 1300)));
    const double w = u.w_s(state(0.5, 10, 78, 0.25));
    EXPECT_LT(w, previous) << "r = " << r;
    previous = w;
    if (r == 0.6) EXPECT_REL(w, 6.463908009);
    if (r == 0.8) EXPECT_REL(w, 3.394102862);
    if (r == 0.99) EXPECT_REL(w, 0.1458273557);
  }
  EXPECT_NEAR(previous, 1.442633886e-5, 1e-7 * 1.442633886e-5);  // round-off in 1 - r: ~1e-10
  // The I-saturation A -> A / (1 + A_I I) (session 8), A_I = 13 on the thesis set: I = 0.25:
  // 6.903029525 / 4.25 = 1.624242241 m/s; I = 1: 2.489396726 / 14 = 0.1778140519 m/s.
  ParamValues sat;
  sat.set("A_I", 13.0);
  ClosureUnderTest s13("rheology-size", size_mixture(), sat);
  EXPECT_REL(s13.w_s(state(0.5, 10, 78, 0.25)), 1.624242241);
  EXPECT_REL(s13.w_s(state(0.5, 10, 78, 1.0)), 0.1778140519);
}

HAND_COMPUTED_TEST(RheologyWet, "rheology-wet") {
  ClosureUnderTest t("rheology-wet", wet_density_mixture());
  // d = 6 mm, gamma_lv = 0.072 N/m, alpha = 10: F_c/F_z = 4 gamma_lv / (alpha d P).
  // (1) I = 0.25, P = 78 Pa: F_c/F_z = 0.288 / 4.68 = 0.06153846154; sqrt(9.81 * 0.006) = 0.2426108819;
  //     w_s = 0.2426108819 * 0.6299605249 * (1 - 0.06153846154) * 0.1245441196 = 1.786336082e-2 m/s.
  EXPECT_REL(t.w_s(state(0.5, 10, 78, 0.25)), 1.786336082e-2);
  EXPECT_TRUE(t.closure->validity_warnings(state(0.5, 10, 78, 0.25)).empty());
  // (2) beta_wet = 1, I = 1.0, P = 20 Pa: F_c/F_z = 0.288 / 1.2 = 0.24 (> 0.2: warned);
  //     w_s = 0.2426108819 * 1 * 0.76 * 1.076923077 / (6 * 2 * 1.441153384) = 1.148198440e-2 m/s.
  ParamValues p;
  p.set("beta_wet", 1.0);
  ClosureUnderTest b("rheology-wet", wet_density_mixture(), p);
  EXPECT_REL(b.w_s(state(0.5, 10, 20, 1.0)), 1.148198440e-2);
  const auto warnings = b.closure->validity_warnings(state(0.5, 10, 20, 1.0));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("F_c/F_z"), std::string::npos);
}

HAND_COMPUTED_TEST(RheologyFamily, "rheology") {
  const FlowState s = state(0.5, 10, 78, 0.25);
  // (1) larger and lighter species 1 (9 mm acetate over 4.5 mm glass): both terms, summed.
  //     density term (d = d_large = 9 mm) = 2.331268640e-2, size term (r = 1/2, d_l = 9 mm) = 6.903029525:
  //     w_s = 6.926342211 m/s.
  ClosureUnderTest both("rheology", size_and_density_mixture());
  EXPECT_REL(both.w_s(s), 6.926342211);
  const auto terms = both.closure->terms();
  ASSERT_EQ(terms.size(), 3u);
  EXPECT_EQ(terms[0].rfind("density", 0), 0u);
  EXPECT_EQ(terms[1].rfind("size", 0), 0u);
  EXPECT_EQ(terms[2].rfind("sum", 0), 0u);
  // (2) wet density mixture: the wet density term alone, as rheology-wet (1): 1.786336082e-2 m/s.
  ClosureUnderTest wet("rheology", wet_density_mixture());
  EXPECT_REL(wet.w_s(s), 1.786336082e-2);
  const auto wet_terms = wet.closure->terms();
  ASSERT_EQ(wet_terms.size(), 2u);
  EXPECT_EQ(wet_terms[0].rfind("density", 0), 0u);
  EXPECT_EQ(wet_terms[1].rfind("wet", 0), 0u);
  // Density only and size only equal the single models; identical species give a "none" term.
  ClosureUnderTest density("rheology", density_mixture());
  EXPECT_REL(density.w_s(s), 2.331268640e-2);
  ClosureUnderTest size("rheology", size_mixture());
  EXPECT_REL(size.w_s(s), 6.903029525);
  ClosureUnderTest none("rheology", identical_mixture());
  EXPECT_EQ(none.w_s(s), 0.0);
  EXPECT_EQ(none.closure->terms().at(0).rfind("none", 0), 0u);
  ClosureUnderTest wet_identical("rheology", mixture_of(sphere("a", 6e-3, 2500), sphere("b", 6e-3, 2500), 0.072));
  ASSERT_EQ(wet_identical.closure->terms().size(), 1u);  // nothing to correct: no wet term either
  EXPECT_EQ(wet_identical.closure->terms()[0].rfind("none", 0), 0u);
}

}  // namespace
}  // namespace segflow::testing
