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
//  - Delta_0 is the model discrepancy measured when this test was last re-recorded (continuum at
//    commit 4a12d34, after the fix that makes the tumbler's steady state independent of the start;
//    DEM reference below): IS_continuum - IS_DEM = 0.38575 - 0.37481 = +0.01094 (+2.9 %).
//    It is recorded here, not recomputed from the files, so that the test fails if EITHER side
//    drifts: a new continuum result, or a regenerated DEM reference, that moves the difference by
//    more than 3 SE_DEM (+-0.0025) beyond |Delta_0| fails.
//  History (NOTES.md): first recorded as 0.37514 - 0.37481 = +0.00033 from the DEM's segregated
//  start, when the continuum's steady IS still depended on the start (0.3751 segregated, 0.3857
//  mixed) because a segregated start carried a slightly different mass. With that fixed every
//  start gives 0.38575 (the mixed value), so the earlier close agreement was fortuitous. A
//  deliberate change of the continuum numerics that moves the IS by more than ~0.0025 must
//  re-measure Delta_0 and say so in NOTES.md.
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
constexpr double kRecordedContinuumIS = 0.38575;
constexpr double kRecordedDemIS = 0.37481;
constexpr double kRecordedDelta = kRecordedContinuumIS - kRecordedDemIS;
constexpr double kRecordedContinuumISn = 0.77149;  // normalised, same runs
constexpr double kRecordedDemISn = 0.75007;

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
  EXPECT_EQ(c.str("initial.state"), dc.at("tumbler").at("initial").get<std::string>());

  const auto r = run_continuum(*L->problem, L->numerics);
  ASSERT_TRUE(r.newton.converged) << r.newton.message << "; path: " << r.path;
  ASSERT_NE(r.path.find("KINSOL"), std::string::npos) << r.path;
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_EQ(L->problem->regime().at("boxes").get<long>(), dsum.at("boxes").get<long>());  // the same 32 boxes

  const double IS_c = r.IS_steady, ISn_c = r.IS_steady_normalized;
  const double tol = std::abs(kRecordedDelta) + 3.0 * se_dem;
  const double tol_n = std::abs(kRecordedContinuumISn - kRecordedDemISn) + 3.0 * sen_dem;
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
}
