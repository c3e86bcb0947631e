// The rotating drum's flowing-layer fit (dem/scenes/tumbler/report.hpp flowing_layer) on synthetic
// depth-binned velocity records with a known layer depth and shear rate (issue 12, session 9).
// Each bin holds n particles whose mean velocity is the profile at the bin centre (exact for a
// profile linear across the bin, as a uniform particle density in the bin gives) plus a fixed
// noise sigma * z_k. Tolerances from the binning:
//  - shear rate: the OLS slope of m bin means with independent noise sigma has SE
//    sigma / sqrt(Sxx), Sxx = sum (y_k - ybar)^2 over the fitted bin centres; we allow 4 SE;
//  - depth: the zero crossing is interpolated between the two bracketing bin centres. It is exact
//    for a profile linear across them; with the layer-bed kink between them both the true and the
//    interpolated zero lie in that bracket, so the error is < one bin; noise sigma on the two
//    means adds about sqrt(2) sigma / gdot per unit z. Allowed: one bin + 4 sqrt(2) sigma / gdot
//    (kinked), 4 sqrt(2) sigma / gdot (continuous slope).
// The synthetic bin means are the profile's values at the bin centres (a particle mean equals that
// for a bin the profile is linear across; the one bin straddling the kink is idealised).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem/scenes/tumbler/report.hpp"

using namespace segflow::dem::scenes::tumbler;

namespace {

constexpr double kD = 3e-3;                     // particle diameter, m
constexpr double kBin = kLayerBin * kD;         // 1.5 mm
constexpr int kBins = 20;                       // 10 d below the chord

// Fixed pseudo-normal values (a reproducible draw; |z| <= 1.6).
double z(int k) {
  static const double v[] = {0.31, -1.12, 0.64, 1.58, -0.47, -0.93, 0.12, 1.05, -1.61, 0.77,
                             -0.22, 0.49, -0.85, 1.31, -0.08, 0.58, -1.27, 0.36, 0.97, -0.64};
  return v[k % 20];
}

// Lab-frame profile: the layer u = gd (delta - y) above delta, below it the bed moving upstream
// with slope gb (continuous at delta, u(delta) = 0).
Record record(double gd, double delta, double gb, double sigma, int n_per_bin = 50) {
  Record r;
  r.lay_u.assign(kBins, 0.0);
  r.lay_n.assign(kBins, 0.0);
  for (int k = 0; k < kBins; ++k) {
    const double y = (k + 0.5) * kBin;
    const double u = y <= delta ? gd * (delta - y) : -gb * (y - delta);
    r.lay_n[k] = n_per_bin;
    r.lay_u[k] = n_per_bin * (u + sigma * z(k));
  }
  return r;
}

double sxx_of(double from, double to) {
  std::vector<double> y;
  for (int k = 0; k < kBins; ++k) {
    const double c = (k + 0.5) * kBin;
    if (c >= from - 1e-15 && c <= to + 1e-15) y.push_back(c);
  }
  double m = 0, s = 0;
  for (double v : y) m += v;
  m /= y.size();
  for (double v : y) s += (v - m) * (v - m);
  return s;
}

// An "ok" fit over `bins` bins: the rate within 4 least-squares SE of the fitted bins, the depth
// within one bin plus the noise term. Returns that SE.
double expect_fit_recovers(const Layer& L, double gd, double delta, double sigma, int bins) {
  EXPECT_EQ(L.status, "ok");
  EXPECT_EQ(L.fit_bins, bins);
  const double se = sigma / std::sqrt(sxx_of(L.fit_from, L.fit_to));
  EXPECT_NEAR(L.gd, gd, 4 * se);
  EXPECT_NEAR(L.delta, delta, kBin + 4 * std::sqrt(2.0) * sigma / gd);
  return se;
}

}  // namespace

// A layer of 3.3 d (the matrix's fill-0.5 points). The bed's slope (2 1/s) differs from the
// layer's, and the kink lies between the centres 3.25 and 3.75 d, so the interpolated zero is
// 3.48 d (inside one bin, as the tolerance says); its window [0.70, 2.78] d holds 5 centres, all in
// the linear layer.
TEST(TumblerLayerFit, ThickLayerRecoversDepthAndShearRate) {
  const double gd = 15.0, delta = 3.3 * kD, sigma = 2e-3;
  const Layer L = flowing_layer(record(gd, delta, 2.0, sigma), kD);
  const double se = expect_fit_recovers(L, gd, delta, sigma, 5);
  ASSERT_TRUE(std::isfinite(L.gd_se));
  EXPECT_GT(L.gd_se, 0.0);
  // The fitted SE estimates sigma / sqrt(Sxx) from 3 dof (this fixed draw): within a factor 3 of it.
  EXPECT_GT(L.gd_se, se / 3);
  EXPECT_LT(L.gd_se, se * 3);
}

// s50_r17_f20's layer, 2.21 d (6.63 mm): three bin centres (0.75, 1.25, 1.75 d) in the window,
// 1 dof; the fit still returns the rate within its binning tolerance.
TEST(TumblerLayerFit, LayerAtTheResolutionLimit) {
  const double gd = 13.0, delta = 6.63e-3, sigma = 2e-3;
  const Layer L = flowing_layer(record(gd, delta, 2.0, sigma), kD);
  expect_fit_recovers(L, gd, delta, sigma, 3);
}

// 1.6 d: the window [0.32, 1.28] d holds 2 centres; widened to the 3 bins wholly above the base
// (0.25, 0.75, 1.25 d, the last ending at 1.5 d < 1.6 d), and said so.
TEST(TumblerLayerFit, ThinnerLayerWidensTheWindowAndSaysSo) {
  const double gd = 13.0, delta = 1.6 * kD, sigma = 2e-3;
  const Layer L = flowing_layer(record(gd, delta, 2.0, sigma), kD);
  EXPECT_EQ(L.status, "widened");
  EXPECT_EQ(L.fit_bins, 3);
  EXPECT_NEAR(L.fit_from, 0.25 * kD, 1e-12);
  EXPECT_NEAR(L.fit_to, 1.25 * kD, 1e-12);
  const double se = sigma / std::sqrt(sxx_of(L.fit_from, L.fit_to));
  EXPECT_NEAR(L.gd, gd, 4 * se);
  EXPECT_NEAR(L.delta, delta, kBin + 4 * std::sqrt(2.0) * sigma / gd);
}

// 0.9 d: two bins above the base at most; no shear rate and no SE, and the status says why.
TEST(TumblerLayerFit, TooThinLayerIsDegenerateNotZeroSE) {
  const Layer L = flowing_layer(record(13.0, 0.9 * kD, 2.0, 2e-3), kD);
  EXPECT_TRUE(std::isfinite(L.delta));
  EXPECT_TRUE(std::isnan(L.gd));
  EXPECT_TRUE(std::isnan(L.gd_se));
  EXPECT_EQ(L.status.rfind("degenerate", 0), 0u) << L.status;
}

// A noise-free linear layer: the slope is exact, but zero residuals give no SE: NaN and
// "degenerate", never an SE of 0.
TEST(TumblerLayerFit, ExactLineGivesNoStandardErrorRatherThanZero) {
  const double gd = 15.0, delta = 3.3 * kD;
  const Layer L = flowing_layer(record(gd, delta, gd, 0.0), kD);
  EXPECT_NEAR(L.gd, gd, 1e-9 * gd);
  EXPECT_NEAR(L.delta, delta, 1e-12);
  EXPECT_TRUE(std::isnan(L.gd_se));
  EXPECT_EQ(L.status.rfind("degenerate", 0), 0u) << L.status;
}

// No zero crossing (a bed moving downstream everywhere): degenerate, nothing fitted.
TEST(TumblerLayerFit, NoZeroCrossingIsDegenerate) {
  Record r;
  r.lay_u.assign(kBins, 1.0);
  r.lay_n.assign(kBins, 1.0);
  const Layer L = flowing_layer(r, kD);
  EXPECT_TRUE(std::isnan(L.delta));
  EXPECT_TRUE(std::isnan(L.gd));
  EXPECT_EQ(L.status.rfind("degenerate", 0), 0u);
}
