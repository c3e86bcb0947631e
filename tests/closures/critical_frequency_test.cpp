// Critical forcing frequency framework (Ch. 3, src/physics.md §4) and Spearman rank correlation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "closure_test_support.hpp"
#include "models/critical_frequency.hpp"

namespace segflow::testing {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(CriticalFrequency, DefinitionsEq3_1To3_4) {
  // f = sqrt(omega gamma_dot)/(2 pi): omega = 1 rad/s, gamma_dot = 16 1/s -> 4/(2 pi) = 0.6366197724 Hz.
  EXPECT_NEAR(forcing_frequency(1.0, 16.0), 0.6366197724, 1e-10);
  // f_crit = v_s/d: 3 mm at 6 mm/s -> 2 Hz.
  EXPECT_NEAR(critical_frequency(6e-3, 3e-3), 2.0, 1e-14);
  ParamValues p;
  p.set("w_s", 6e-3);
  ClosureUnderTest t("constant", mixture_of(sphere("a", 3e-3, 1240), sphere("b", 3e-3, 2500)), p);
  const FrequencyRatio r = frequency_ratio(*t.closure, t.mixture, state(0.5, 16.0, 100, 0.3), 1.0);
  EXPECT_NEAR(r.f, 0.6366197724, 1e-10);
  EXPECT_NEAR(r.f_crit, 2.0, 1e-14);
  EXPECT_NEAR(r.ratio, 0.6366197724 / 2.0, 1e-10);  // Eq. 3-4: d sqrt(omega gamma)/(2 pi v_s)
}

// The closed forms are Eq. 3-4 with each model's v_s, so closed/general is a constant per model,
// independent of omega, gamma_dot and the material ratio:
//   buoyancy   v_s = k_D gamma d (1 - rb):  general = sqrt(w/g)/(2 pi k_D (1 - rb)),
//              closed/general = 2 pi k_D zeta_d = 2 pi 0.042 * 3 = 0.7916813487
//   drag       tumbler, tau = rho_avg g d cos(th) tan(th): v_s = d gamma (1 - rb)/(3 B (1 + rb) tan(th)),
//              general = 3 B (1 + rb) tan(th) sqrt(w/g)/(2 pi (1 - rb)); closed/general = 2 pi c/(3 B)
//              = 2 pi 7.5 / (30 pi) = 0.5 (Eq. 3-12 as printed carries 4 pi: d read as a radius)
//   size-linear v_s = K_i gamma d_s (1 - db): closed/general = 2 pi K_i zeta_s = 0.2638937829
//   size-log   v_s = 0.26 d_s ln(1/db) gamma: closed/general = 1 / (2 (1 - phi_1)) = 1 at phi_1 = 1/2
TEST(CriticalFrequency, ClosedFormsEqualGeneralEq3_4UpToFittedConstant) {
  const double theta = 35.0 * kPi / 180.0;
  struct Expect {
    const char* model;
    double ratio;
  };
  const std::vector<Expect> expected = {
      {"buoyancy", 0.7916813487}, {"drag", 0.5}, {"size-linear", 0.2638937829}, {"size-log", 1.0}};
  for (const auto& [model, constant] : expected) {
    const bool density = std::string(model) == "buoyancy" || std::string(model) == "drag";
    for (double ratio_param : density ? std::vector<double>{0.15, 0.31, 0.5} : std::vector<double>{0.4, 0.5, 0.66, 0.75}) {
      const Mixture m = density ? mixture_of(sphere("light", 3e-3, ratio_param * 2500), sphere("heavy", 3e-3, 2500))
                                : mixture_of(sphere("large", 5e-3, 1240), sphere("small", ratio_param * 5e-3, 1240));
      ClosureUnderTest t(model, m);
      for (double omega : {0.3, 1.0, 1.9})
        for (double shear : {5.0, 12.0, 40.0}) {
          const double d = m.d_small();
          const double P = m.rho_mean(0.5) * 9.81 * d * std::cos(theta);  // Eq. 3-11
          const FlowState s = state(0.5, shear, P, 0.3, 9.81 * std::cos(theta), std::tan(theta));
          const double general = frequency_ratio(*t.closure, m, s, omega).ratio;
          const double closed = *closed_form_frequency_ratio(model, m, s, omega);
          EXPECT_NEAR(closed / general, constant, 1e-9) << model << " ratio " << ratio_param << " omega " << omega;
        }
    }
  }
  // Models without a closed form in Ch. 3 have none; Eq. 3-4 still applies to them.
  EXPECT_FALSE(closed_form_frequency_ratio("rheology-density", density_mixture(), state(0.5, 10, 78, 0.3), 1.0));
}

TEST(Spearman, MatchesIndependentComputationWithTies) {
  // x = 1 2 2 3 4 -> ranks 1 2.5 2.5 4 5; y = 2 1 3 3 5 -> ranks 2 1 3.5 3.5 5. Both means 3;
  // deviations (-2 -.5 -.5 1 2) and (-1 -2 .5 .5 2): Sxy = 2 + 1 - .25 + .5 + 4 = 7.25,
  // Sxx = Syy = 9.5, r_s = 7.25/9.5 = 0.7631578947.
  EXPECT_NEAR(spearman_rank_correlation({1, 2, 2, 3, 4}, {2, 1, 3, 3, 5}), 7.25 / 9.5, 1e-14);
  const auto ranks = average_ranks({1, 2, 2, 3, 4});
  EXPECT_EQ(ranks, (std::vector<double>{1, 2.5, 2.5, 4, 5}));
  // Without ties the classic 1 - 6 sum(d^2)/(n(n^2-1)): y ranks 3 1 2 6 5 4, sum d^2 = 14,
  // 1 - 84/210 = 0.6.
  EXPECT_NEAR(spearman_rank_correlation({10, 20, 30, 40, 50, 60}, {3, 1, 2, 6, 5, 4}), 0.6, 1e-14);
  // IS falling monotonically with f/f_crit: |r_s| = 1, whatever the curve's shape.
  EXPECT_NEAR(spearman_rank_correlation({0.1, 0.5, 0.9, 2.0}, {0.40, 0.31, 0.30, 0.01}), -1.0, 1e-14);
  EXPECT_THROW(spearman_rank_correlation({1, 2}, {1, 2, 3}), InputError);
  EXPECT_THROW(spearman_rank_correlation({1, 1, 1}, {1, 2, 3}), InputError);
}

TEST(Spearman, RanksModelsByAbsoluteCorrelation) {
  // IS falls with f/f_crit for "monotone" (r_s = -1); "scrambled" ranks 2 1 4 3 against IS ranks
  // 4 3 2 1: sum d^2 = (2-4)^2 + (1-3)^2 + (4-2)^2 + (3-1)^2 = 16, r_s = 1 - 96/60 = -0.6.
  const std::vector<double> IS = {0.40, 0.30, 0.20, 0.10};
  const auto ranked = rank_models(IS, {{"scrambled", {2, 1, 4, 3}}, {"monotone", {0.5, 1.0, 2.0, 4.0}}});
  ASSERT_EQ(ranked.size(), 2u);
  EXPECT_EQ(ranked[0].model, "monotone");
  EXPECT_NEAR(ranked[0].abs_r_s, 1.0, 1e-14);
  EXPECT_EQ(ranked[1].model, "scrambled");
  EXPECT_NEAR(ranked[1].abs_r_s, 0.6, 1e-14);
}

}  // namespace
}  // namespace segflow::testing
