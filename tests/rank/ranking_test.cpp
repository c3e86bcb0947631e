// Ch. 3 ranking (models/closure_ranking.hpp): f/f_crit per closure against hand values, the
// Spearman statistics (exact and Monte Carlo permutation p-values, bootstrap SE) and the ranking.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "models/closure_ranking.hpp"
#include "models/critical_frequency.hpp"

namespace segflow {
namespace {

// The thesis drum of cases/tumbler.toml: 15 cm, half full, 3 mm glass 2500 / steel 7900, 28/24 deg.
RankPoint drum_point(double rpm, double IS, double rho2 = 7900.0) {
  RankPoint p;
  p.source = "test";
  p.IS = IS;
  p.drum_diameter = 0.15;
  p.rpm = rpm;
  p.fill = 0.5;
  p.rho1 = 2500.0;
  p.rho2 = rho2;
  p.d1 = p.d2 = 3e-3;
  p.theta_deg = 28.0;
  p.theta_s_deg = 24.0;
  return p;
}

const ClosureRank& find(const RankResult& r, const std::string& name) {
  for (const auto& c : r.closures)
    if (c.closure == name) return c;
  throw std::runtime_error("no closure " + name);
}

TEST(RankFlow, ShearRateEq3_3AndPressuresByHand) {
  // gamma_dot = 1.36 sqrt(9.81 sin 4deg / (0.003 cos 24deg)) = 21.490175524 1/s (python, double).
  const RankFlow f = rank_flow(drum_point(12.0, 0.3));
  EXPECT_NEAR(f.shear_rate, 21.490175524245515, 1e-9);
  EXPECT_NEAR(f.omega, 2.0 * std::numbers::pi * 12.0 / 60.0, 1e-15);
  // Eq. 3-11: P = rho_avg g d cos(theta) = 5200 * 9.81 * 0.003 * cos 28deg.
  EXPECT_NEAR(f.pressure_grain, 5200.0 * 9.81 * 0.003 * std::cos(28.0 * std::numbers::pi / 180.0), 1e-9);
  // Mid-layer: 0.55 rho g cos(theta) delta0/2 with delta0 = R sqrt(omega/gamma_dot) at half fill.
  const double delta0 = 0.075 * std::sqrt(f.omega / 21.490175524245515);
  EXPECT_NEAR(f.delta0, delta0, 1e-12);
  EXPECT_NEAR(f.pressure_mid / f.pressure_grain, 0.55 * delta0 / 2.0 / 0.003, 1e-9);
}

TEST(RankClosures, PrintedAndGeneralFormsAgainstHandValues) {
  // Hand values (python) at 6, 12, 18 RPM, rho_bar = 2500/7900, theta = 28 deg:
  //   Eq. 3-7  3 sqrt(w/g)/(1-rb);  Eq. 3-12  7.5 (1+rb)/(1-rb) sqrt(w/g) tan(theta);
  //   Eq. 3-4 buoyancy sqrt(w/g)/(2 pi k_D (1-rb)), drag 3B(1+rb) tan(theta) sqrt(w/g)/(2 pi (1-rb)), B = 10 pi;
  //   drag mid-layer / general = P_mid/P_grain = 0.55 delta0/(2 d); buoyancy does not depend on P.
  const double buoy_printed[] = {0.7504547987597038, 1.061303354353945, 1.2998258402356841};
  const double drag_printed[] = {1.313243197207587, 1.857206340185175, 2.2746039402577356};
  const double buoy_general[] = {0.9479253237273049, 1.3405688489320613, 1.6418548224768679};
  const double drag_general[] = {2.6264863944151737, 3.714412680370349, 4.54920788051547};
  const double drag_mid_over_general[] = {1.1755541942596626, 1.6624846848265908, 2.036119591508429};
  RankOptions thesis;  // the hand values use the thesis' printed constants
  thesis.parameter_set = "thesis";
  const RankResult r = rank_closures({drum_point(6, 0.40), drum_point(12, 0.30), drum_point(18, 0.35)}, thesis);
  EXPECT_EQ(r.parameter_set, "thesis");
  const ClosureRank& b = find(r, "buoyancy");
  const ClosureRank& d = find(r, "drag");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.closed[i], buoy_printed[i], 1e-9 * buoy_printed[i]);
    EXPECT_NEAR(d.closed[i], drag_printed[i], 1e-9 * drag_printed[i]);
    EXPECT_NEAR(b.general[i], buoy_general[i], 1e-9 * buoy_general[i]);
    EXPECT_NEAR(d.general[i], drag_general[i], 1e-9 * drag_general[i]);
    EXPECT_NEAR(b.mid[i], b.general[i], 1e-12 * b.general[i]);
    EXPECT_NEAR(d.mid[i] / d.general[i], drag_mid_over_general[i], 1e-9);
  }
  // Size closures see no size difference: no segregation, not ranked.
  EXPECT_FALSE(find(r, "size-linear").ranked);
  EXPECT_FALSE(find(r, "size-log").ranked);
  // IS = 0.40, 0.30, 0.35 against increasing f/f_crit: ranks (3,1,2) vs (1,2,3), r_s = -0.5.
  EXPECT_NEAR(b.stats.r_s, -0.5, 1e-14);
  EXPECT_NEAR(d.stats.r_s, -0.5, 1e-14);
}

TEST(SpearmanStats, ExactPermutationPValueWithTies) {
  RankOptions o;
  bool exact = false;
  // Perfect order, n = 4: only the identity and the reversal reach |r_s| = 1 -> p = 2/24.
  EXPECT_NEAR(spearman_p_value({1, 2, 3, 4}, {10, 20, 30, 40}, o, exact), 2.0 / 24.0, 1e-15);
  EXPECT_TRUE(exact);
  // x = 1 2 2 3 (ranks 1 2.5 2.5 4), y = 1 2 3 4: r_s = 4.5/sqrt(4.5*5) = 0.9486832981. |r_s| is
  // that large only when y's extreme ranks sit at x's extremes: 2 x 2 of 24 orderings -> p = 1/6.
  EXPECT_NEAR(spearman_p_value({1, 2, 2, 3}, {1, 2, 3, 4}, o, exact), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(spearman_rank_correlation({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(22.5), 1e-14);
}

TEST(SpearmanStats, MonteCarloPValueMatchesExactWithinItsStandardError) {
  const std::vector<double> x = {0.3, 1.1, 0.7, 2.0, 1.5, 0.9, 2.4, 1.8, 0.2};
  const std::vector<double> y = {0.41, 0.30, 0.38, 0.22, 0.33, 0.27, 0.25, 0.31, 0.35};
  RankOptions o;
  o.exact_permutation_max = 9;
  bool exact = false;
  const double p_exact = spearman_p_value(x, y, o, exact);
  ASSERT_TRUE(exact);
  o.exact_permutation_max = 0;
  o.permutations = 20000;
  const double p_mc = spearman_p_value(x, y, o, exact);
  ASSERT_FALSE(exact);
  // Binomial SE of the Monte Carlo estimate; 4 SE.
  EXPECT_NEAR(p_mc, p_exact, 4.0 * std::sqrt(p_exact * (1.0 - p_exact) / 20000.0) + 1.0 / 20001.0);
  EXPECT_NEAR(p_exact, 0.017223324514991183, 1e-12);  // r_s = -0.783 at n = 9; exact p = 0.017223 (python enumeration of the 9! orderings)
}

TEST(SpearmanStats, BootstrapSEZeroForPerfectOrderAndNearAsymptoticOtherwise) {
  // Perfectly monotone IS in RPM: every non-constant resample has r_s = -1 -> SE 0; all
  // density closures' f/f_crit grow with RPM, so they tie and share P(first).
  std::vector<RankPoint> pts;
  for (int k = 0; k < 6; ++k) pts.push_back(drum_point(3.0 + 3.0 * k, 0.45 - 0.05 * k));
  const RankResult r = rank_closures(pts);
  for (const auto& c : r.closures)
    if (c.ranked) {
      EXPECT_NEAR(c.stats.r_s, -1.0, 1e-14) << c.closure;
      EXPECT_EQ(c.stats.se, 0.0) << c.closure;
      EXPECT_EQ(c.rank, 1) << c.closure;
    }
  double share = 0.0;
  for (const auto& c : r.closures) share += c.p_first;
  EXPECT_NEAR(share, 1.0, 1e-12);

  // n = 200 noisy monotone data: the bootstrap SE of r_s against the Fisher-z approximation
  // (Bonett & Wright 2000) SE = (1 - r^2) sqrt((1 + r^2/2)/(n - 3)); within 25 %.
  std::vector<RankPoint> many;
  unsigned long long s = 12345;
  for (int k = 0; k < 200; ++k) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(s >> 11) / 9007199254740992.0;
    many.push_back(drum_point(3.0 + 15.0 * k / 199.0, 0.3 - 0.1 * k / 199.0 + 0.08 * (u - 0.5)));
  }
  const RankResult R = rank_closures(many);
  const ClosureRank& b = find(R, "buoyancy");
  const double rs = b.stats.r_s;
  const double se_fz = (1 - rs * rs) * std::sqrt((1 + rs * rs / 2) / (200 - 3));
  EXPECT_LT(rs, -0.5);
  EXPECT_NEAR(b.stats.se, se_fz, 0.25 * se_fz);
  EXPECT_FALSE(b.stats.p_exact);
}

TEST(RankClosures, DensityRatioSeparatesBuoyancyFromDrag) {
  // Two density ratios at 6/12/18 RPM, one shear rate: buoyancy's f/f_crit ~ sqrt(rpm)/(1-rb),
  // drag's ~ sqrt(rpm)(1+rb)/(1-rb), constant's ~ sqrt(rpm). Hand (python) Spearman against IS:
  //   buoyancy x = 3.584 5.068 6.207 4.899 6.928 8.485 -> r_s = -29/35 = -0.8285714286
  //   drag     x = 4.718 6.672 8.171 7.348 10.392 12.728 -> r_s = -33/35 = -0.9428571429
  //   constant x = 2.449 3.464 4.243 (twice, ties)        -> r_s = -0.4780914437
  std::vector<RankPoint> pts = {drum_point(6, 0.40, 7900), drum_point(12, 0.36, 7900), drum_point(18, 0.33, 7900),
                                drum_point(6, 0.30, 5000), drum_point(12, 0.28, 5000), drum_point(18, 0.26, 5000)};
  const RankResult r = rank_closures(pts);
  EXPECT_NEAR(find(r, "buoyancy").stats.r_s, -29.0 / 35.0, 1e-14);
  EXPECT_NEAR(find(r, "drag").stats.r_s, -33.0 / 35.0, 1e-14);
  EXPECT_NEAR(find(r, "constant").stats.r_s, -0.47809144373375745, 1e-14);
  EXPECT_LT(find(r, "drag").rank, find(r, "buoyancy").rank);
  for (std::size_t k = 1; k < r.closures.size(); ++k) {
    if (!r.closures[k].ranked) continue;
    EXPECT_GE(std::abs(r.closures[k - 1].stats.r_s), std::abs(r.closures[k].stats.r_s));
  }
}

TEST(RankClosures, RejectsTooFewOrConstantData) {
  EXPECT_THROW(rank_closures({drum_point(6, 0.3), drum_point(12, 0.2)}), InputError);
  EXPECT_THROW(rank_closures({drum_point(6, 0.3), drum_point(12, 0.3), drum_point(18, 0.3)}), InputError);
  RankPoint bad = drum_point(6, 0.3);
  bad.theta_s_deg = RankPoint::kUnset;  // no shear rate and no static angle: Eq. 3-3 impossible
  EXPECT_THROW(rank_flow(bad), InputError);
}

}  // namespace
}  // namespace segflow
