// Regression: steady intensity of segregation (IS) of the continuum tumbler against the DEM drum
// (design card: "regression tests that compare the steady IS with DEM").
//
// Continuum: cases/tumbler_dem_match.toml, the continuum case matched to the DEM drum of
// cases/tumbler_dem.toml (R = 42 mm, fill, 16 RPM, 3 mm glass/steel, 9 mm boxes; fill, dynamic
// angle and layer shear rate taken from the DEM run), rheology closure, Newton steady solve.
// DEM: validation/tumbler_dem/dem_reference.json, written by validation/tumbler_dem/make_reference.py
// from one real `segflow dem --case tumbler_dem` run (20 revolutions, seed 1; NOTES.md there).
//
// Tolerance, |IS_continuum - IS_DEM| <= |Delta_0| + 3 SE_DEM:
//  - SE_DEM is the standard error of the DEM's steady IS, read from the reference: the larger of
//    the autocorrelation-time and the one-revolution batch-means estimates over the MSER window
//    (0.00085 for the recorded run). 3 SE covers the sampling error of the stored DEM mean.
//  - Delta_0 is the model discrepancy measured when this test was last re-recorded (continuum on
//    the streamtube layer grid, 56 x 28, session 3; DEM reference below): IS_continuum - IS_DEM =
//    0.38633 - 0.37481 = +0.01152 (+3.1 %, 14 DEM SE; normalised 0.77265 - 0.75007 = +0.0226).
//    It is recorded here, not recomputed from the files.
//  The first assertion (the card's comparison) fails when the agreement with the DEM gets worse
//  than it is now by more than the DEM's resolution, whichever side moved. The second is the drift
//  guard: the discrepancy itself must stay within 3 SE_DEM of Delta_0, so a change of either side
//  in either direction (also towards the other) by more than ~0.0025 fails. A deliberate change
//  must re-measure Delta_0 here and say so in NOTES.md; the failure messages say which side moved.
//  Delta_0 is a model discrepancy, not noise: the continuum's grid error at 56 x 28 (0.001,
//  grid-converged ~0.3874, so the discrepancy grows a little with the grid), its sensitivity to
//  the DEM-measured shear rate (< 0.002) and the DEM's run-to-run spread (0.0026 over 3 runs) are
//  all well below it (NOTES.md).
//  History: first recorded as 0.37514 - 0.37481 = +0.00033 from the DEM's segregated start, when a
//  segregated continuum start still carried a slightly different mass (0.3751 segregated, 0.3857
//  mixed); with that fixed every start gives 0.38575, so that close agreement was fortuitous.
//  Re-recorded from 0.38575 (mapped eta = y/delta grid, 60 x 24) to 0.38633 when the layer moved
//  to streamtubes, which removed the grid's numerical diffusion across streamlines.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"

using namespace segflow;

namespace {

const std::string kCase = std::string(SEGFLOW_SOURCE_DIR) + "/cases/tumbler_dem_match.toml";
const std::string kReference = std::string(SEGFLOW_SOURCE_DIR) + "/validation/tumbler_dem/dem_reference.json";

// Recorded at the creation of this test (see the header): the two sides and their difference.
constexpr double kRecordedContinuumIS = 0.38633;
constexpr double kRecordedDemIS = 0.37481;
constexpr double kRecordedDelta = kRecordedContinuumIS - kRecordedDemIS;
constexpr double kRecordedContinuumISn = 0.77265;  // normalised, same runs
constexpr double kRecordedDemISn = 0.75007;
constexpr double kRecordedDeltaN = kRecordedContinuumISn - kRecordedDemISn;

nlohmann::json read_reference() {
  std::ifstream f(kReference);
  if (!f) throw std::runtime_error("cannot open " + kReference);
  return nlohmann::json::parse(f);
}

}  // namespace

TEST(TumblerDemRegression, ReferenceIsASteadyDemRun) {
  const auto ref = read_reference();
  const auto& s = ref.at("steady");
  const double IS = s.at("IS"), se = s.at("IS_se"), ISn = s.at("IS_normalized");
  const double w0 = s.at("window_revolutions")[0], w1 = s.at("window_revolutions")[1];
  EXPECT_GT(IS, 0.0);
  EXPECT_LE(IS, 0.5);
  EXPECT_GT(ISn, 0.0);
  EXPECT_LE(ISn, 1.0);
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 0.01);
  // A plateau, not a transient: at least 5 revolutions in the window, and no significant linear
  // drift of IS(t) inside it (within 2 of its autocorrelation-inflated SE; recorded run:
  // -0.00014 +- 0.00021 per revolution). A 5-revolution run fails this: it is still in the
  // start-up transient (drift -0.0074 per revolution, NOTES.md).
  EXPECT_GE(w1 - w0, 5.0);
  EXPECT_LT(std::abs(s.at("IS_drift_per_revolution").get<double>()),
            2.0 * s.at("IS_drift_se_per_revolution").get<double>());
  // Segregated well above the random-mixing value on the same boxes.
  const auto& d = ref.at("dem_summary");
  EXPECT_GT(IS, d.at("IS_random_mixing").get<double>() + 10.0 * d.at("IS_random_mixing_sd").get<double>());
}

TEST(TumblerDemRegression, ContinuumSteadyISMatchesDem) {
  const auto ref = read_reference();
  const auto& s = ref.at("steady");
  const auto& dc = ref.at("dem_case");
  const auto& dsum = ref.at("dem_summary");
  const double IS_dem = s.at("IS"), se_dem = s.at("IS_se");
  const double ISn_dem = s.at("IS_normalized"), sen_dem = s.at("IS_normalized_se");

  auto L = load_continuum_case(RawCase::from_file(kCase), {});
  const Case& c = L->resolved;
  // The continuum case is the DEM drum: a changed case (or reference) breaks the comparison.
  const double d = dc.at("particle").at("d");
  EXPECT_NEAR(c.real("geometry.diameter"), 2.0 * dc.at("tumbler").at("radius").get<double>() * d, 1e-12);
  EXPECT_NEAR(c.real("output.box_size"), dc.at("tumbler").at("box_size").get<double>() * d, 1e-12);
  EXPECT_EQ(c.real("flow.rpm"), dc.at("tumbler").at("rpm").get<double>());
  EXPECT_NEAR(c.real("geometry.fill"), dsum.at("fill").get<double>(), 5e-4);
  EXPECT_NEAR(c.real("flow.dynamic_angle"), dsum.at("dynamic_angle").get<double>(), 0.01);
  EXPECT_NEAR(c.real("flow.shear_rate"), dsum.at("layer_shear_rate").get<double>(), 0.01);
  EXPECT_EQ(c.real("species1.rho"), dc.at("material").at("rho").get<double>());
  EXPECT_EQ(c.real("species2.rho"), dc.at("species2").at("rho").get<double>());
  EXPECT_EQ(c.real("species1.d"), d);
  EXPECT_NEAR(c.real("mixture.c0"), 1.0 - dc.at("tumbler").at("species2_fraction").get<double>(), 1e-12);
  // The start is not matched: the steady IS does not depend on it (DEM: 0.3748 segregated,
  // 0.3742 mixed; continuum: the same to 5e-6), and the mixed start solves 5x faster.

  const auto r = run_continuum(*L->problem, L->numerics);
  ASSERT_TRUE(r.newton.converged) << r.newton.message << "; path: " << r.path;
  ASSERT_NE(r.path.find("KINSOL"), std::string::npos) << r.path;
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_EQ(L->problem->regime().at("boxes").get<long>(), dsum.at("boxes").get<long>());  // the same 32 boxes

  const double IS_c = r.IS_steady, ISn_c = r.IS_steady_normalized;
  const double tol = std::abs(kRecordedDelta) + 3.0 * se_dem;
  const double tol_n = std::abs(kRecordedDeltaN) + 3.0 * sen_dem;
  std::printf("steady IS: continuum %.5f (recorded %.5f), DEM %.5f +- %.5f (recorded %.5f); difference %+.5f, "
              "tolerance %.5f\nnormalised: continuum %.5f, DEM %.5f +- %.5f; difference %+.5f, tolerance %.5f\n",
              IS_c, kRecordedContinuumIS, IS_dem, se_dem, kRecordedDemIS, IS_c - IS_dem, tol, ISn_c, ISn_dem,
              sen_dem, ISn_c - ISn_dem, tol_n);

  // Sanity: IS of a binary mixture on boxes lies in [0, 1/2]; normalised in [0, 1].
  EXPECT_GT(IS_c, 0.0);
  EXPECT_LE(IS_c, 0.5);
  EXPECT_GT(ISn_c, 0.0);
  EXPECT_LE(ISn_c, 1.0);

  // The comparison (see the header for the tolerance).
  EXPECT_LE(std::abs(IS_c - IS_dem), tol)
      << "continuum moved by " << IS_c - kRecordedContinuumIS << " from its recorded value, DEM reference by "
      << IS_dem - kRecordedDemIS << " (DEM SE " << se_dem << ")";
  EXPECT_LE(std::abs(ISn_c - ISn_dem), tol_n)
      << "continuum moved by " << ISn_c - kRecordedContinuumISn << ", DEM reference by " << ISn_dem - kRecordedDemISn;
  // Drift guard: the discrepancy is still the recorded one, to the DEM's resolution.
  EXPECT_LE(std::abs((IS_c - IS_dem) - kRecordedDelta), 3.0 * se_dem)
      << "discrepancy " << IS_c - IS_dem << " instead of the recorded " << kRecordedDelta << ": continuum moved by "
      << IS_c - kRecordedContinuumIS << ", DEM reference by " << IS_dem - kRecordedDemIS;
  EXPECT_LE(std::abs((ISn_c - ISn_dem) - kRecordedDeltaN), 3.0 * sen_dem)
      << "normalised discrepancy " << ISn_c - ISn_dem << " instead of the recorded " << kRecordedDeltaN;
}
