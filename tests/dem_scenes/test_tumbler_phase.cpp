// Phase averaging of the baffled drum (dem/scenes/tumbler/phase.hpp) on synthetic particle fields
// whose surface, layer base, flux, IS and baffle cut are known exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/scenes/tumbler/phase.hpp"

using namespace segflow::dem::scenes;

namespace {

// 4 columns of width 1 over xi in [-2, 2], 10 rows of height 1 over eta in [-5, 5], unit slice.
PhaseLayout unit_layout(int phases) {
  PhaseLayout l;
  l.phases = phases;
  l.columns = 4;
  l.xi_half = 2.0;
  l.rows = 10;
  l.eta_lo = -5.0;
  l.eta_hi = 5.0;
  l.slice = 1.0;
  l.phi_ref = 0.5;
  return l;
}

// One sample of a bed at phi = 0.5 below eta = 1 (cell centres <= 0.5), moving with
// u = (eta + 1.5) * scale: two particles per cell at its centre +- 0.1, volumes 0.1 and 0.4.
// The baffle's tip and root, when given, are (tx, ty) and (rx, ry).
void add_bed(PhaseAverage& pa, int p, double scale, double IS, double tx = NAN, double ty = NAN, double rx = NAN,
             double ry = NAN) {
  pa.add_sample(p, IS, 30.0, tx, ty, rx, ry);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 10; ++k) {
      const double xi = -1.5 + i, eta = -4.5 + k;
      if (eta > 0.5) continue;
      pa.add_particle(p, xi - 0.1, eta - 0.1, (eta + 1.5) * scale, 1.0, 0.1);
      pa.add_particle(p, xi + 0.1, eta + 0.1, (eta + 1.5) * scale, -1.0, 0.4);
    }
}

}  // namespace

TEST(TumblerPhase, PhaseBinWrapsOneRevolution) {
  EXPECT_EQ(phase_bin(0.0, 4), 0);
  EXPECT_EQ(phase_bin(0.5 * M_PI - 1e-9, 4), 0);
  EXPECT_EQ(phase_bin(0.5 * M_PI + 1e-9, 4), 1);
  EXPECT_EQ(phase_bin(2.0 * M_PI - 1e-12, 4), 3);
  EXPECT_EQ(phase_bin(2.0 * M_PI + 0.1, 4), 0);
  EXPECT_EQ(phase_bin(-0.1, 4), 3);
  EXPECT_EQ(phase_bin(7.0 * M_PI + 0.1, 4), 2);
  EXPECT_EQ(phase_bin(123.0, 1), 0);
}

TEST(TumblerPhase, SurfaceLayerBaseAndFluxOfALinearProfile) {
  PhaseAverage pa(unit_layout(2));
  add_bed(pa, 0, 1.0, 0.1);
  add_bed(pa, 0, 3.0, 0.3);  // mean u = 2 (eta + 1.5)
  const auto phi = pa.phi(0), u = pa.u(0), w = pa.w(0);
  EXPECT_NEAR(phi[0 * 10 + 5], 0.5, 1e-15);  // (0.1 + 0.4) per sample per unit cell
  EXPECT_TRUE(std::isnan(phi[0 * 10 + 6]) || phi[0 * 10 + 6] == 0.0);
  EXPECT_NEAR(u[2 * 10 + 5], 2.0 * 2.0, 1e-14);  // centre 0.5: 2 (0.5 + 1.5)
  EXPECT_NEAR(w[1 * 10 + 3], (0.1 - 0.4) / 0.5, 1e-15);  // volume-weighted
  const PhaseLayer L = pa.layer(0);
  ASSERT_EQ(L.surface.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(L.xi[i], -1.5 + i, 1e-15);
    EXPECT_NEAR(L.surface[i], 1.0, 1e-14);    // phi falls from 0.5 to 0 between centres 0.5 and 1.5
    EXPECT_NEAR(L.thickness[i], 2.5, 1e-14);  // u = 0 at eta = -1.5
    // Cells above the base: centres 0.5 and -0.5, phi 0.5, mean u 4 and 2, height 1.
    EXPECT_NEAR(L.flux[i], 0.5 * 4.0 + 0.5 * 2.0, 1e-13);
  }
  EXPECT_EQ(pa.samples(0), 2);
  EXPECT_EQ(pa.samples(1), 0);
  EXPECT_NEAR(pa.is_mean(0), 0.2, 1e-15);
  EXPECT_NEAR(pa.angle_mean(0), 30.0, 1e-13);
  EXPECT_TRUE(std::isnan(pa.is_mean(1)));
  EXPECT_TRUE(std::isnan(pa.layer(1).surface[0]));
}

TEST(TumblerPhase, PeriodISWeighsEachPhaseOnce) {
  PhaseAverage pa(unit_layout(3));
  add_bed(pa, 0, 1.0, 0.1);
  add_bed(pa, 0, 1.0, 0.3);
  add_bed(pa, 2, 1.0, 0.4);  // phase 1 has no sample
  const PeriodIS pi = pa.period_is();
  EXPECT_EQ(pi.phases_used, 2);
  EXPECT_NEAR(pi.mean, 0.3, 1e-15);
  EXPECT_NEAR(pi.min, 0.2, 1e-15);
  EXPECT_NEAR(pi.max, 0.4, 1e-15);
}

// The layer of add_bed lies between eta = -1.5 (its base) and 1 (its surface) in every column. The
// cut is found on 401 points along the baffle, so its ends are exact to one point's spacing.
TEST(TumblerPhase, BaffleCutWhereItCrossesTheLayer) {
  PhaseAverage pa(unit_layout(2));
  add_bed(pa, 0, 1.0, 0.1, -0.5, 3.0, 1.5, -4.0);  // tip, root: xi = 1.5 - 2 t, eta = -4 + 7 t
  add_bed(pa, 0, 2.0, 0.1, -0.5, 3.0, 1.5, -4.0);
  const BaffleCut c = pa.cut(0);  // inside for t in (2.5/7, 5/7)
  EXPECT_TRUE(c.cuts());
  EXPECT_NEAR(c.xi_from, 1.5 - 2.0 * 5.0 / 7.0, 2.0 / 400);
  EXPECT_NEAR(c.xi_to, 1.5 - 2.0 * 2.5 / 7.0, 2.0 / 400);
  EXPECT_NEAR(c.depth_fraction, 1.0, 2.0 * 7.0 / 400 / 2.5);  // it spans the whole 2.5 depth
  const auto b = pa.baffle(0);
  EXPECT_NEAR(b[0], -0.5, 1e-15);
  EXPECT_NEAR(b[3], -4.0, 1e-15);
  PhaseAverage half(unit_layout(1));  // upright from eta = -4 to 0 at xi = 0.5: 1.5 of the 2.5 depth
  add_bed(half, 0, 1.0, 0.1, 0.5, 0.0, 0.5, -4.0);
  EXPECT_NEAR(half.cut(0).depth_fraction, 0.6, 4.0 / 400 / 2.5);
  EXPECT_NEAR(half.cut(0).xi_from, 0.5, 1e-12);
  PhaseAverage buried(unit_layout(1));  // tip below the layer base: the layer flows over it
  add_bed(buried, 0, 1.0, 0.1, 0.0, -2.0, 1.0, -4.0);
  EXPECT_FALSE(buried.cut(0).cuts());
  PhaseAverage none(unit_layout(1));  // no baffle
  add_bed(none, 0, 1.0, 0.1);
  EXPECT_FALSE(none.cut(0).cuts());
  EXPECT_TRUE(std::isnan(none.baffle(0)[0]));
}

TEST(TumblerPhase, SaveLoadRestoresEverySum) {
  PhaseAverage a(unit_layout(2));
  add_bed(a, 0, 1.0, 0.1);
  add_bed(a, 1, 2.0, 0.2);
  PhaseAverage b(unit_layout(2));
  b.load(a.save());
  EXPECT_EQ(a.save(), b.save());
  EXPECT_EQ(b.layer(1).thickness, a.layer(1).thickness);
  PhaseAverage c(unit_layout(3));
  EXPECT_THROW(c.load(a.save()), std::invalid_argument);
}

TEST(TumblerPhase, RevolutionMeansOfCompleteRevolutions) {
  const std::vector<double> t = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}, x = {1, 3, 5, 7, 9, 11};
  const auto m = revolution_means(t, x, 1.0);  // t.back() = 2.5: two complete revolutions
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0], 2.0);
  EXPECT_DOUBLE_EQ(m[1], 6.0);
}

// The summary keeps the centre column's fields by row: phi = 0.5 and u = (eta + 1.5) * scale in the
// bed (eta <= 0.5), NaN (null) above it; a phase without samples gives an empty list.
TEST(TumblerPhase, SummaryKeepsTheCentreColumnProfile) {
  PhaseAverage pa(unit_layout(2));
  add_bed(pa, 0, 2.0, 0.1);
  const nlohmann::json j = phase_summary(pa);
  const auto& cc = j.at("centre_column");
  ASSERT_EQ(cc.at("eta").size(), 10u);
  ASSERT_EQ(cc.at("u").at(0).size(), 10u);
  EXPECT_TRUE(cc.at("u").at(1).empty());
  for (int k = 0; k < 10; ++k) {
    const double eta = cc.at("eta").at(k).get<double>();
    EXPECT_NEAR(eta, -4.5 + k, 1e-12);
    if (eta > 0.5) {
      EXPECT_TRUE(cc.at("u").at(0).at(k).is_null());
      EXPECT_NEAR(cc.at("phi").at(0).at(k).get<double>(), 0.0, 1e-12);
    } else {
      EXPECT_NEAR(cc.at("u").at(0).at(k).get<double>(), (eta + 1.5) * 2.0, 1e-12);
      EXPECT_NEAR(cc.at("phi").at(0).at(k).get<double>(), 0.5, 1e-12);
    }
  }
}
