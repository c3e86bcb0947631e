// The tumbler's bed delay line on its own: the initial bed, interpolation in the recorded
// history, the implicit current step, a held (steady) history, and the walk along a band.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum/bed_delay_line.hpp"

using namespace segflow;

namespace {

// Two bands with transit times 2 s and 3 s and linear initial profiles in s / tau.
BedDelayLine line() {
  std::vector<std::vector<double>> init(2, std::vector<double>(5));
  for (std::size_t m = 0; m < 5; ++m) {
    init[0][m] = 0.25 * static_cast<double>(m);  // 0 .. 1
    init[1][m] = 1.0 - 0.25 * static_cast<double>(m);
  }
  return BedDelayLine({2.0, 3.0}, init);
}

TEST(BedDelayLine, BeforeTheStartReadsTheInitialBed) {
  auto b = line();
  b.rewind({0.4, 0.6});
  // Material that left at tq < 0 has been in the bed for -tq = s: initial profile at s / tau.
  EXPECT_NEAR(b.value(0, -0.5, 0.0, 0.4), 0.25, 1e-15);  // s/tau = 0.25
  EXPECT_NEAR(b.value(1, -2.25, 0.0, 0.6), 0.25, 1e-15);  // s/tau = 0.75
  EXPECT_NEAR(b.value(0, -7.0, 0.0, 0.4), 1.0, 1e-15);  // beyond tau: clamped to the re-entry end
}

TEST(BedDelayLine, InterpolatesLinearlyBetweenAcceptedSteps) {
  auto b = line();
  auto c = [](double t, std::size_t k) { return 0.1 + 0.05 * t + 0.2 * static_cast<double>(k); };
  b.rewind({c(0, 0), c(0, 1)});
  for (double t : {0.3, 0.7, 1.6, 2.0, 3.1}) b.record(t, {c(t, 0), c(t, 1)});
  b.record(3.1, {9.0, 9.0});  // not later than the last record: ignored
  ASSERT_EQ(b.history_t().size(), 6u);
  for (double tq : {0.0, 0.15, 0.69, 1.9, 3.0})
    for (std::size_t k = 0; k < 2; ++k) EXPECT_NEAR(b.value(k, tq, 3.5, 9.0), c(tq, k), 1e-15) << tq << " " << k;
}

TEST(BedDelayLine, InsideTheCurrentStepInterpolatesTowardsTheCurrentOutflow) {
  auto b = line();
  b.rewind({0.2, 0.2});
  b.record(1.0, {0.4, 0.4});
  // t = 2 with current outflow 0.8: tq = 1.5 is half way from the last record to now.
  EXPECT_NEAR(b.value(0, 1.5, 2.0, 0.8), 0.6, 1e-15);
  EXPECT_NEAR(b.value(0, 2.0, 2.0, 0.8), 0.8, 1e-15);
  EXPECT_NEAR(b.value(0, 1.5, 1.0, 0.8), 0.4, 1e-15);  // no step yet: the last record
}

TEST(BedDelayLine, AHeldHistoryReturnsTheHeldOutflowAtEveryAge) {
  auto b = line();
  b.hold(7.0, {0.3, 0.9});
  for (double s : {0.0, 0.5, 2.9, 1e6}) {
    EXPECT_EQ(b.value(0, 7.0 - s, 7.0, 0.3), 0.3);
    EXPECT_EQ(b.value(1, 7.0 - s, 7.0, 0.9), 0.9);
  }
}

TEST(BedDelayLine, WalkingAlongABandEqualsSearchingTheHistory) {
  auto b = line();
  b.rewind({0.5, 0.5});
  double t = 0.0;
  for (int n = 1; n <= 40; ++n) {
    t += 0.05 + 0.03 * std::sin(n);
    b.record(t, {0.5 + 0.4 * std::sin(t), 0.5 + 0.4 * std::cos(t)});
  }
  const double now = t + 0.04;
  std::vector<double> s;
  for (int n = 0; n < 50; ++n) s.push_back((n + 0.5) / 50.0 * 3.0);
  for (std::size_t k = 0; k < 2; ++k) {
    std::vector<double> v;
    b.along_band(k, now, s, 0.77, v);
    ASSERT_EQ(v.size(), s.size());
    for (std::size_t n = 0; n < s.size(); ++n) EXPECT_NEAR(v[n], b.value(k, now - s[n], now, 0.77), 1e-15) << k << " " << n;
  }
}

}  // namespace
