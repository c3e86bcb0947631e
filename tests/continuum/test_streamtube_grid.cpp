// The tumbler's streamtube grid on its own (no case, no closure): exact areas, a divergence-free
// discrete flow, mirror-symmetric bed bands, and locate().
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "continuum/streamtube_grid.hpp"
#include "tests/streamtube_checks.hpp"

using namespace segflow;

namespace {

constexpr double kOmega = 2.0 * M_PI * 12.0 / 60.0;  // 12 RPM

StreamtubeGrid grid(double fill, std::size_t nx, std::size_t ny, double delta0 = 0.012) {
  return StreamtubeGrid(DrumSection::from_fill(0.075, fill), delta0, kOmega, nx, ny);
}

TEST(StreamtubeGrid, CellAreasTileTheHalfEllipse) {
  for (const auto& [nx, ny] : std::vector<std::pair<std::size_t, std::size_t>>{{32, 16}, {56, 28}, {64, 16}, {12, 2}}) {
    const auto g = grid(0.5, nx, ny);
    long double area = 0.0L;
    for (double a : g.cell_measure()) area += a * g.section().L;
    const double exact = M_PI * g.delta0() * g.section().L / 2.0;
    EXPECT_NEAR(static_cast<double>(area), exact, 1e-13 * exact) << nx << "x" << ny;
    EXPECT_EQ(g.cells(), ny * (ny + 1) * (nx / (2 * ny))) << nx << "x" << ny;  // M(M+1) per crossing
  }
}

TEST(StreamtubeGrid, DiscreteFlowIsDivergenceFreeInEveryCell) {
  // Cell (i, 0) takes the bottom flux Vb_i; every cell passes on what enters it along its tube.
  const auto d = test::worst_divergence(grid(0.35, 48, 12));
  EXPECT_LE(d.worst, 1e-15) << "cell (" << d.i << ", " << d.j << ")";
}

TEST(StreamtubeGrid, BedBandsAreMirrorSymmetricAndCarryTheWholeLayerFlux) {
  // psi = -(omega L^2/2) s; the bottom runs from s = 1 (xi = 0) to s = 0 (xi = 1), so the bands
  // carry omega L / 2 per unit L in total, and band k re-enters where its mirror face lies.
  const auto g = grid(0.5, 40, 20);
  double total = 0.0;
  for (std::size_t k = 0; k < g.bands(); ++k) {
    EXPECT_GT(g.band_flux()[k], 0.0);
    EXPECT_EQ(g.band_flux()[k], -g.bottom_flux()[g.outflow_column(k)]);
    EXPECT_EQ(g.band_flux()[k], g.bottom_flux()[g.inflow_column(k)]);
    total += g.band_flux()[k];
    const double xi = g.xi_centres()[g.outflow_column(k)];
    EXPECT_DOUBLE_EQ(g.band_transit()[k], 2.0 * std::atan2(g.section().L * xi, g.delta(xi) + g.section().h) / kOmega);
    if (k > 0) EXPECT_GT(g.band_transit()[k], g.band_transit()[k - 1]);  // half fill: longer arcs further out
  }
  EXPECT_NEAR(total, 0.5 * kOmega * g.section().L, 1e-14 * kOmega * g.section().L);
}

TEST(StreamtubeGrid, LocateFindsLayerCellsBedArcsAndTheCore) {
  const auto g = grid(0.75, 32, 16);
  ASSERT_GT(g.core_radius(), 0.0);
  const double L = g.section().L;
  // The centre of every layer cell at the column centre lies in that cell.
  for (std::size_t i = 0; i < g.cells_along(); ++i)
    for (std::size_t j = 0; j < g.cells_per_column()[i]; ++j) {
      const double xi = g.xi_centres()[i];
      const double y = 0.5 * (g.streamline_y(xi, g.tube(i, j)) + g.streamline_y(xi, g.tube(i, j) + 1));
      if (!(g.streamline_y(xi, g.tube(i, j)) > g.streamline_y(xi, g.tube(i, j) + 1))) continue;  // cut to nothing here
      const auto s = g.locate(xi * L, y);
      ASSERT_EQ(s.kind, StreamtubeGrid::Source::Layer);
      EXPECT_EQ(s.cell, g.cell(i, j)) << i << "," << j;
    }
  // Straight below the chord midpoint of a half-full drum, just under the layer: the bed, half
  // way round its arc (the circle through the point is symmetric about x = 0).
  const auto half = grid(0.5, 32, 16);
  const auto b = half.locate(0.0, -half.delta0() * 1.05);
  ASSERT_EQ(b.kind, StreamtubeGrid::Source::Bed);
  EXPECT_NEAR(b.s, 0.5 * half.band_transit()[b.cell], 1e-12 * half.band_transit()[b.cell]);
  EXPECT_EQ(half.core_radius(), 0.0);
  // Next to the axis of the three-quarter-full drum: the core.
  EXPECT_EQ(g.locate(0.0, g.section().h - 0.5 * g.core_radius()).kind, StreamtubeGrid::Source::Core);
}

TEST(StreamtubeGrid, RejectsColumnsThatAreNotAMultipleOfTwiceTheTubes) {
  EXPECT_THROW(grid(0.5, 30, 16), std::invalid_argument);
  EXPECT_THROW(StreamtubeGrid(DrumSection::from_fill(0.075, 0.5), 0.0, kOmega, 32, 16), std::invalid_argument);
}

}  // namespace
