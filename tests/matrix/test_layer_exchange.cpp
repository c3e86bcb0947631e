// The mass-consistent layer-bed exchange of the tumbler (physics.md §8 D2,
// continuum/layer_exchange.hpp) on the streamtube grid alone: the layer still tiles the half
// ellipse, the discrete flow is divergence-free, the bed bands carry the bed's solid-body flux,
// and the bed volume the delay line implies (sum Q tau) is the geometric bed area, where the
// thin-layer exchange overstates it by O(delta0/L).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "continuum/streamtube_grid.hpp"
#include "tests/streamtube_checks.hpp"

using namespace segflow;

namespace {

constexpr double kOmega = 2.0 * M_PI * 10.0 / 60.0;  // 10 RPM

StreamtubeGrid grid(double fill, LayerExchange::Kind k, std::size_t ny = 28, double delta0 = 0.007) {
  return StreamtubeGrid(DrumSection::from_fill(0.03, fill), delta0, kOmega, 2 * ny, ny, k);
}

// Model volume (per unit length): layer cells + sum of the bands' Q tau.
double model_area(const StreamtubeGrid& g) {
  double a = 0.0;
  for (double m : g.cell_measure()) a += m * g.section().L;
  for (std::size_t k = 0; k < g.bands(); ++k) a += g.band_flux()[k] * g.band_transit()[k] * g.section().L;
  return a + M_PI * g.core_radius() * g.core_radius();  // the never-visited core (fill > 1/2)
}

}  // namespace

TEST(LayerExchange, ThinLayerIsTheDefaultGridBitForBit) {
  const StreamtubeGrid a(DrumSection::from_fill(0.03, 0.4), 0.007, kOmega, 56, 28);
  const auto b = grid(0.4, LayerExchange::ThinLayer);
  EXPECT_EQ(a.cell_measure(), b.cell_measure());
  EXPECT_EQ(a.face_flux(), b.face_flux());
  EXPECT_EQ(a.band_flux(), b.band_flux());
  EXPECT_EQ(a.face_conductance(), b.face_conductance());
  EXPECT_EQ(b.shear_factor(0.3), 1.0);
}

TEST(LayerExchange, MassConsistentLayerTilesTheHalfEllipseAndIsDivergenceFree) {
  for (double fill : {0.35, 0.5, 0.65}) {
    const auto g = grid(fill, LayerExchange::MassConsistent);
    double area = 0.0;
    for (double m : g.cell_measure()) {
      ASSERT_GT(m, 0.0);
      area += m * g.section().L;
    }
    const double exact = M_PI * g.delta0() * g.section().L / 2.0;
    // Gauss-Legendre on the smoothed sqrt end points: 1e-9 relative measured (1e-6 asserted).
    EXPECT_NEAR(area, exact, 1e-6 * exact) << "fill " << fill;
    const auto d = test::worst_divergence(g);
    EXPECT_LE(d.worst, 1e-15) << "fill " << fill << " cell (" << d.i << ", " << d.j << ")";
  }
}

TEST(LayerExchange, BandsCarryTheBedsSolidBodyFluxAndItsGeometricVolume) {
  for (double fill : {0.35, 0.5, 0.65}) {
    const auto thin = grid(fill, LayerExchange::ThinLayer), mc = grid(fill, LayerExchange::MassConsistent);
    const DrumSection& sec = mc.section();
    // psi_b = (omega/2)(r^2 - R^2) on the bottom: band k carries (omega/2)(r_{k+1}^2 - r_k^2) per length.
    for (std::size_t k = 0; k < mc.bands(); ++k) {
      const double r0 = mc.band_edge_radius()[k], r1 = mc.band_edge_radius()[k + 1];
      const double q = 0.5 * kOmega * std::abs(r1 * r1 - r0 * r0) / sec.L;
      EXPECT_NEAR(mc.band_flux()[k], q, 1e-12 * kOmega * sec.L) << "fill " << fill << " band " << k;
    }
    // Volume: the thin layer's misses the geometric area by O(delta0/L) (measured +15.8 %, +4.4 %,
    // -4.8 % at fill 0.35 / 0.5 / 0.65); the mass-consistent one matches it up to the band
    // quadrature (Q tau with tau at the face centre) and, at low fill, the sliver of layer outside
    // the wall: measured 0.7e-4, -2.6e-4, -2.8e-4 at 28 bands and 0.9e-4, -0.8e-4, -1.2e-4 at 56.
    const double geo = sec.area(), gdot = kOmega * sec.L * sec.L / (mc.delta0() * mc.delta0());
    const double e28 = model_area(mc) / geo - 1.0, e56 = model_area(grid(fill, LayerExchange::MassConsistent, 56)) / geo - 1.0;
    const double e_thin = model_area(thin) / geo - 1.0;
    std::printf("fill %.2f: model/geometric - 1: mass-consistent %.3e (28 bands), %.3e (56); thin-layer %.3e; omega/gamma_dot %.3e\n",
                fill, e28, e56, e_thin, kOmega / gdot);
    EXPECT_LT(std::abs(e28), 5e-4) << "fill " << fill;
    EXPECT_LT(std::abs(e56), 5e-4) << "fill " << fill;
    EXPECT_GT(std::abs(e_thin), 100.0 * std::max(std::abs(e28), std::abs(e56))) << "fill " << fill;
  }
}

TEST(LayerExchange, ShearRateFollowsTheBottomStreamFunction) {
  // gamma_dot_eff / gamma_dot = s_b / (1 - xi^2) = 1 - a^2 - 2 a eta / sqrt(1 - xi^2).
  for (double fill : {0.35, 0.65}) {
    const auto g = grid(fill, LayerExchange::MassConsistent);
    const double a = g.delta0() / g.section().L, eta = g.section().h / g.section().L;
    for (double xi : {0.0, 0.5, 0.9})
      EXPECT_NEAR(g.shear_factor(xi), 1.0 - a * a - 2.0 * a * eta / std::sqrt(1.0 - xi * xi), 1e-14) << fill << " " << xi;
    EXPECT_NEAR(g.exchange().xi_of(g.exchange().s_bottom(0.7)), 0.7, 1e-14);
  }
}

TEST(LayerExchange, ALayerLeavingTheDrumInsideTheLastTubeIsRefused) {
  // Low fill and a thick layer: s_b turns negative at |xi| < 1 - 1/M.
  EXPECT_THROW(grid(0.15, LayerExchange::MassConsistent, 28, 0.012), std::invalid_argument);
}

// ---- balanced-depth (session 9): the D2 bottom stream function at the layer's own shear rate,
// the depth from the balance gamma_dot delta^2 / 2 = -psi_b (layer_exchange.hpp).
namespace {

// Simpson on [0, 1] in w = sqrt(1 - xi^2)-free form: integral of depth(xi) dxi over (-1, 1) with
// xi = sin(t), the closed-form root evaluated here, independently of the grid's quadrature.
double balanced_area_by_hand(const StreamtubeGrid& g) {
  const double L = g.section().L, h = g.section().h, a = g.delta0() / L, eta = h / L, k = 1.0 / (a * a) + 1.0;
  const double wc = eta < 0.0 ? -2.0 * eta / a : 0.0;
  auto depth = [&](double w) { return w <= wc ? a * w : (-eta + std::sqrt(eta * eta + k * w * w)) / k; };
  const int n = 20000;  // even
  double s = 0.0;
  for (int m = 0; m <= n; ++m) {
    const double t = -0.5 * M_PI + M_PI * m / n, w = std::cos(t);
    s += (m == 0 || m == n ? 1.0 : (m % 2 ? 4.0 : 2.0)) * depth(w) * std::cos(t);
  }
  return s * (M_PI / n) / 3.0 * L * L;
}

}  // namespace

TEST(LayerExchange, BalancedDepthNameRoundTrips) {
  EXPECT_EQ(LayerExchange::parse("balanced-depth"), LayerExchange::BalancedDepth);
  EXPECT_STREQ(LayerExchange::name(LayerExchange::BalancedDepth), "balanced-depth");
  EXPECT_THROW(LayerExchange::parse("balanced"), std::invalid_argument);
}

TEST(LayerExchange, BalancedDepthHoldsTheBalanceInsideTheDrumAtLowFill) {
  // Fill 0.2-0.35 with a thick layer (delta0 = 10-12 mm in R = 30 mm: the matrix's low-fill points),
  // where mass-consistent leaves the drum (the last case is the one it refuses above).
  for (double fill : {0.2, 0.3, 0.35})
    for (double delta0 : {0.010, 0.012}) {
      const auto g = grid(fill, LayerExchange::BalancedDepth, 28, delta0);
      const DrumSection& sec = g.section();
      const double gdot = kOmega * sec.L * sec.L / (delta0 * delta0);
      for (double xi : {0.0, 0.3, 0.6, 0.9, 0.99, 0.9999}) {
        const double x = xi * sec.L, dl = g.delta(xi);
        const double psi_b = 0.5 * kOmega * (x * x + (dl + sec.h) * (dl + sec.h) - sec.R * sec.R);
        // The balance, relative to omega L^2.
        EXPECT_NEAR(0.5 * gdot * dl * dl, -psi_b, 1e-14 * kOmega * sec.L * sec.L) << fill << " " << xi;
        // Strictly inside the drum: above the wall at the same x.
        EXPECT_LT(dl, std::sqrt(sec.R * sec.R - x * x) - sec.h) << fill << " " << xi;
        EXPECT_EQ(g.shear_factor(xi), 1.0);
        if (xi >= 0.3) EXPECT_NEAR(g.exchange().xi_of(g.exchange().s_bottom(xi)), xi, 1e-12) << fill << " " << xi;
      }
      EXPECT_EQ(g.delta(1.0), 0.0);
      EXPECT_LT(g.delta(0.0), delta0);  // thinner than the thin-layer ellipse for fill <= 1/2
      const auto d = test::worst_divergence(g);
      EXPECT_LE(d.worst, 1e-15) << "fill " << fill << " cell (" << d.i << ", " << d.j << ")";
      double area = 0.0;
      for (double m : g.cell_measure()) {
        ASSERT_GT(m, 0.0);
        area += m * sec.L;
      }
      const double exact = balanced_area_by_hand(g);
      EXPECT_NEAR(area, exact, 1e-6 * exact) << "fill " << fill;
      // Bands: the bed's solid-body flux, and the delay line's volume is the geometric one.
      for (std::size_t k = 0; k < g.bands(); ++k) {
        const double r0 = g.band_edge_radius()[k], r1 = g.band_edge_radius()[k + 1];
        EXPECT_NEAR(g.band_flux()[k], 0.5 * kOmega * std::abs(r1 * r1 - r0 * r0) / sec.L, 1e-12 * kOmega * sec.L);
      }
      const double e = model_area(g) / sec.area() - 1.0;
      std::printf("balanced-depth fill %.2f delta0 %.3f: delta(0) %.5f m, model/geometric - 1 = %.3e\n", fill, delta0,
                  g.delta(0.0), e);
      EXPECT_LT(std::abs(e), 5e-4) << "fill " << fill;
    }
}

TEST(LayerExchange, BalancedDepthAtHalfFillIsTheEllipseOfOmegaOverGammaDotPlusOmega) {
  // eta = 0: (gamma_dot + omega) delta^2 = omega (L^2 - x^2).
  const auto g = grid(0.5, LayerExchange::BalancedDepth);
  const double L = g.section().L, gdot = kOmega * L * L / (g.delta0() * g.delta0());
  ASSERT_LT(std::abs(g.section().h), 1e-12 * L);
  for (double xi : {0.0, 0.4, 0.8})
    EXPECT_NEAR(g.delta(xi), L * std::sqrt(kOmega / (gdot + kOmega) * (1.0 - xi * xi)), 1e-12 * L) << xi;
}

TEST(LayerExchange, BalancedDepthIsMassConsistentWhereTheCapHolds) {
  // Fill 0.65 (eta = -0.24, a = 0.24): -2 eta / a > 1, capped everywhere: mass-consistent bit for bit.
  {
    const auto b = grid(0.65, LayerExchange::BalancedDepth), m = grid(0.65, LayerExchange::MassConsistent);
    ASSERT_GT(b.exchange().w_cap(), 1.0);
    EXPECT_EQ(b.cell_measure(), m.cell_measure());
    EXPECT_EQ(b.face_flux(), m.face_flux());
    EXPECT_EQ(b.band_flux(), m.band_flux());
    EXPECT_EQ(b.band_transit(), m.band_transit());
    EXPECT_EQ(b.face_conductance(), m.face_conductance());
    EXPECT_EQ(b.core_radius(), m.core_radius());
  }
  // Fill 0.53 (eta < 0, cap near the chord ends only): depth and s_b continuous at the switch,
  // s_b decreasing, the grid divergence-free and of geometric volume.
  const auto g = grid(0.53, LayerExchange::BalancedDepth);
  const LayerExchange& ex = g.exchange();
  const double wc = ex.w_cap();
  ASSERT_GT(wc, 0.0);
  ASSERT_LT(wc, 1.0);
  const double xc = std::sqrt(1.0 - wc * wc), a = g.delta0() / g.section().L;
  EXPECT_NEAR(ex.depth(xc * (1 + 1e-12)), ex.depth(xc * (1 - 1e-12)), 1e-10 * a);
  EXPECT_NEAR(ex.depth(xc), a * wc, 1e-14);
  double prev = ex.s_bottom(0.0);
  for (int m = 1; m <= 10000; ++m) {
    const double s = ex.s_bottom(m / 10000.0);
    ASSERT_LE(s, prev) << m;
    prev = s;
  }
  EXPECT_LE(test::worst_divergence(g).worst, 1e-15);
  EXPECT_LT(std::abs(model_area(g) / g.section().area() - 1.0), 5e-4);
}
