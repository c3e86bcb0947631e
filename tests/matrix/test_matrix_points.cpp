// The regression matrix (issue 12 §2-3, validation/matrix): the continuum side of every matrix
// point against its stored DEM reference, with the drift guard of the tumbler regression test
// (tests/regression/test_tumbler_dem_is.cpp).
//
// Each point's continuum case is cases/matrix_<id>.toml (validation/matrix/make_cases.py: geometry
// from the point, theta_c and theta_s calibrated once from the DEM run gs_r10_f50 and theta solved per point
// from the layer's mu(I) balance (flow.angle_law = mu-of-I), default closure
// set); its DEM reference is validation/matrix/dem/<id>.json (validation/matrix/run_dem.sh). To stay
// inside the CI budget the test solves each case on a coarser grid (cells_across below), chosen
// so that its steady IS is within 0.005 of the case's own 28-streamtube grid (both recorded here,
// measured by validation/matrix/coarse_grids.py).
//
// Per point, with SE the DEM's standard error read from the multi-seed reference (dem/<id>.multi.json:
// the seed-to-seed spread, which a single run's SE understates 3-5x) and Delta_0 = the recorded
// IS_continuum(coarse) - IS_DEM:
//  - the case is still the DEM drum of its reference (diameter, RPM, boxes, densities, sizes, c0,
//    fill) and the reference is the recorded one (IS within 1e-6);
//  - comparison: |IS_c - IS_DEM| <= |Delta_0| + 3 SE;
//  - drift guard: |(IS_c - IS_DEM) - Delta_0| <= 3 SE, so either side moving in either direction by
//    more than the DEM's resolution fails, also towards the other. A deliberate change re-records the
//    table (make_table.py prints it) and says so in validation/matrix/NOTES.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"

using namespace segflow;

namespace {

struct Recorded {
  const char* id;
  long cells_across;       // the coarse grid the test solves
  double IS_coarse;        // continuum steady IS there, recorded
  double IS_default;       // ... and on the case's own grid (28), recorded
  double IS_dem;           // the reference's steady IS, recorded
};

// Recorded by validation/matrix/coarse_grids.py (see NOTES.md), layer exchange of the cases.
#include "recorded_points.inc"

std::string source(const std::string& rel) { return std::string(SEGFLOW_SOURCE_DIR) + "/" + rel; }

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(f);
}

class MatrixPoint : public ::testing::TestWithParam<Recorded> {};

}  // namespace

TEST_P(MatrixPoint, ContinuumAgainstStoredDemReference) {
  const Recorded& p = GetParam();
  const auto ref = read_json(source("validation/matrix/dem/" + std::string(p.id) + ".json"));
  // The matrix's DEM steady IS: the last third of the run, at least two revolutions
  // (validation/matrix/late_window.py says why not the scene's MSER window).
  const auto st = read_json(source("validation/matrix/dem/" + std::string(p.id) + ".steady.json"));
  // The multi-seed reference (validation/matrix/references.py): the mean over the point's seeds,
  // SE from the seed-to-seed spread pooled over the matrix. Seed 1 is the run above.
  const auto multi = read_json(source("validation/matrix/dem/" + std::string(p.id) + ".multi.json"));
  const auto& dc = ref.at("dem_case");
  const auto& ds = ref.at("dem_summary");
  const double IS_dem = multi.at("IS"), se = multi.at("IS_se");
  const auto& runs = multi.at("runs");
  ASSERT_EQ(runs.size(), multi.at("realisations").get<std::size_t>());
  ASSERT_GE(runs.size(), 1u);
  EXPECT_EQ(runs[0].at("seed").get<long>(), 1);
  EXPECT_NEAR(runs[0].at("IS").get<double>(), st.at("IS").get<double>(), 1e-12);
  double sum = 0.0, within = 0.0;
  for (const auto& run : runs) {
    sum += run.at("IS").get<double>();
    within += std::pow(run.at("IS_se").get<double>(), 2) / runs.size();
  }
  const double n = static_cast<double>(runs.size()), s_R = multi.at("pooled_sd");
  EXPECT_NEAR(IS_dem, sum / n, 1e-12) << "the reference is the mean of its runs";
  EXPECT_NEAR(se, std::sqrt(std::max(s_R * s_R, within) / n), 1e-12) << "SE from the pooled seed-to-seed spread";
  EXPECT_GT(s_R, 0.0);
  EXPECT_NEAR(IS_dem, p.IS_dem, 1e-6) << "the DEM reference changed";
  ASSERT_GT(se, 0.0);
  ASSERT_LT(se, 0.02);
  // A plateau estimate of a real run: inside (0, 1/2], its window the last third of the run (>= 2 revolutions).
  // (Not "above random mixing": the competing size+density point is mixed in the DEM, 0.078 against
  // a random-mixing IS of 0.087 on its 10 boxes.)
  EXPECT_GT(IS_dem, 0.0);
  EXPECT_LE(IS_dem, 0.5);
  EXPECT_NEAR(st.at("window_revolutions")[1].get<double>(), ds.at("revolutions").get<double>(), 1e-6);
  const double revs = ds.at("revolutions").get<double>();
  EXPECT_NEAR(st.at("window_revolutions")[1].get<double>() - st.at("window_revolutions")[0].get<double>(),
              std::max(2.0, revs / 3.0), 1e-9);
  EXPECT_NEAR(std::abs(p.IS_coarse - p.IS_default), 0.0, 0.005) << "recorded coarse grid is not within 0.005";

  auto L = load_continuum_case(RawCase::from_file(source("cases/matrix_" + std::string(p.id) + ".toml")),
                               {parse_override("numerics.cells_across=" + std::to_string(p.cells_across))});
  const Case& c = L->resolved;
  const double d = dc.at("particle").at("d");
  EXPECT_NEAR(c.real("geometry.diameter"), 2.0 * dc.at("tumbler").at("radius").get<double>() * d, 1e-12);
  EXPECT_NEAR(c.real("output.box_size"), dc.at("tumbler").at("box_size").get<double>() * d, 1e-12);
  EXPECT_EQ(c.real("flow.rpm"), dc.at("tumbler").at("rpm").get<double>());
  EXPECT_NEAR(c.real("geometry.fill"), ds.at("fill").get<double>(), 5e-4);
  EXPECT_EQ(c.real("species1.rho"), dc.at("material").at("rho").get<double>());
  EXPECT_EQ(c.real("species2.rho"), dc.at("species2").at("rho").get<double>());
  EXPECT_EQ(c.real("species1.d"), d);
  EXPECT_NEAR(c.real("species2.d"), d * dc.at("species2").at("d_ratio").get<double>(), 1e-9);
  EXPECT_NEAR(c.real("mixture.c0"), 1.0 - dc.at("tumbler").at("species2_fraction").get<double>(), 1e-12);

  const auto r = run_continuum(*L->problem, L->numerics);
  ASSERT_TRUE(r.newton.converged) << r.newton.message << "; path: " << r.path;
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_EQ(L->problem->regime().at("boxes").get<long>(), ds.at("boxes").get<long>());

  const double IS_c = r.IS_steady, delta0 = p.IS_coarse - p.IS_dem;
  std::printf("%s: continuum %.5f (recorded %.5f at %ld tubes, %.5f at 28), DEM %.5f +- %.5f; difference %+.5f "
              "(recorded %+.5f)\n",
              p.id, IS_c, p.IS_coarse, p.cells_across, p.IS_default, IS_dem, se, IS_c - IS_dem, delta0);
  EXPECT_LE(std::abs(IS_c - IS_dem), std::abs(delta0) + 3.0 * se)
      << "continuum moved by " << IS_c - p.IS_coarse << ", DEM by " << IS_dem - p.IS_dem;
  EXPECT_LE(std::abs((IS_c - IS_dem) - delta0), 3.0 * se)
      << "discrepancy " << IS_c - IS_dem << " instead of the recorded " << delta0 << ": continuum moved by "
      << IS_c - p.IS_coarse << ", DEM by " << IS_dem - p.IS_dem;
}

INSTANTIATE_TEST_SUITE_P(Matrix, MatrixPoint, ::testing::ValuesIn(kRecordedPoints),
                         [](const ::testing::TestParamInfo<Recorded>& i) { return std::string(i.param.id); });
