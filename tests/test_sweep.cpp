// Parameter sweeps: each grid point equals the single run, and bad points stop before any run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "continuum/sweep.hpp"
#include "core/case_paths.hpp"

using namespace segflow;

TEST(Sweep, AxisParsing) {
  const auto lin = parse_sweep_axis("geometry.rpm=3:18:6");
  ASSERT_EQ(lin.values.size(), 6u);
  EXPECT_EQ(lin.values.front(), "3");
  EXPECT_EQ(lin.values.back(), "18");
  EXPECT_EQ(lin.values[1], "6");
  const auto geo = parse_sweep_axis("flow.pressure=10:1000:3:log");
  EXPECT_DOUBLE_EQ(std::stod(geo.values[1]), 100.0);
  EXPECT_EQ(parse_sweep_axis("closure.model=constant,rheology").values.size(), 2u);
  EXPECT_THROW(parse_sweep_axis("nonsense"), InputError);
  EXPECT_THROW(parse_sweep_axis("a=1:2:0"), InputError);
}

TEST(Sweep, PointsEqualSingleRunsAndISGrowsWithSegregationVelocity) {
  const std::string path = resolve_case_path("shear_cell");
  const std::vector<Override> base = {{"closure.model", "constant"}, {"numerics.cells", "60"}};
  const auto axis = parse_sweep_axis("closure.w_s=1e-4,1e-3,1e-2");
  const auto s = run_sweep(path, base, {axis}, 2, false, {}, false);          // every point afresh
  const auto cont = run_sweep(path, base, {axis}, 2, false, {}, true);        // each from its neighbour
  ASSERT_EQ(s.points.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(s.points[k].ok) << s.points[k].error;
    ASSERT_TRUE(cont.points[k].ok) << cont.points[k].error;
    auto o = base;
    o.push_back({"closure.w_s", s.points[k].values[0]});
    o.push_back({"numerics.t_steady", "none"});  // a sweep's default
    auto L = load_continuum_case(RawCase::from_file(path), o);
    const auto single = run_continuum(*L->problem, L->numerics);
    EXPECT_EQ(single.IS_steady, s.points[k].result.IS_steady);  // deterministic: bit-identical
    // Continuation: another start, the same root to the Newton tolerance (both have
    // max|G|/lambda < 0.1 steady_tol, and IS moves by at most max|dc|).
    EXPECT_NEAR(single.IS_steady, cont.points[k].result.IS_steady, L->numerics.steady_tol);
    if (k > 0) EXPECT_GT(s.points[k].result.IS_steady, s.points[k - 1].result.IS_steady);
  }
  const std::string csv = sweep_csv(s);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header + 3 rows
}

TEST(Sweep, SkipsTheTimeIntegrationUnlessAskedAndFindsTheSameSteadyStates) {
  // A sweep's default is numerics.t_steady = none: no CVODE step, no t_steady; asked for, t_steady
  // is back and the steady IS is the same root to the Newton tolerance.
  const std::string path = resolve_case_path("tumbler");
  const auto axis = parse_sweep_axis("geometry.fill=0.3,0.5");
  const auto fast = run_sweep(path, {}, {axis}, 2, false);
  const auto full = run_sweep(path, {{"numerics.t_steady", "integrate"}}, {axis}, 2, false);
  ASSERT_EQ(fast.points.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(fast.points[k].ok && full.points[k].ok);
    const auto& f = fast.points[k].result;
    const auto& g = full.points[k].result;
    EXPECT_TRUE(f.newton.converged);
    EXPECT_EQ(f.stats.steps, 0);
    EXPECT_TRUE(std::isnan(f.t_steady));
    EXPECT_GT(g.stats.steps, 0);
    EXPECT_GT(g.t_steady, 0.0);
    EXPECT_NEAR(f.IS_steady, g.IS_steady, 1e-5);  // numerics.steady_tol of cases/tumbler.toml
  }
}

TEST(Sweep, BadGridPointIsRejectedBeforeAnyRun) {
  const std::string path = resolve_case_path("shear_cell");
  EXPECT_THROW(run_sweep(path, {}, {parse_sweep_axis("flow.pressure=78,-1")}, 1, false), InputError);
}

TEST(Sweep, FroudeScaleUpKeepsTheFroudeNumberAndEqualsTheSingleRuns) {
  // Drum scale-up at constant Fr = omega^2 R/g: N = N_ref (D_ref/D)^(1/2) from the case's
  // 0.15 m, 12 RPM; with --scale-boxes the IS boxes grow with D.
  const std::string path = resolve_case_path("tumbler");
  const std::vector<Override> base = {{"numerics.cells_along", "28"}, {"numerics.cells_across", "14"}};
  const auto s = run_sweep(path, base, {parse_sweep_axis("geometry.diameter=0.15,0.6")}, 2, false, ScaleRule{"froude", true}, false);
  ASSERT_EQ(s.points.size(), 2u);
  ASSERT_TRUE(s.points[0].ok && s.points[1].ok);
  EXPECT_NEAR(std::stod(s.points[1].derived_rpm), 6.0, 1e-9);  // 12 (0.15/0.6)^(1/2)
  EXPECT_NEAR(std::stod(s.points[1].derived_box), 0.04, 1e-12);
  EXPECT_NEAR(s.points[1].froude, s.points[0].froude, 1e-12 * s.points[0].froude);
  auto o = base;
  o.insert(o.end(), {{"geometry.diameter", "0.6"}, {"flow.rpm", s.points[1].derived_rpm}, {"output.box_size", "0.04"},
                     {"numerics.t_steady", "none"}});  // a sweep's default
  auto L = load_continuum_case(RawCase::from_file(path), o);
  EXPECT_EQ(run_continuum(*L->problem, L->numerics).IS_steady, s.points[1].result.IS_steady);
  const std::string csv = sweep_csv(s);
  EXPECT_NE(csv.find("flow.rpm (froude rule)"), std::string::npos);
  // Tip speed halves the RPM per doubling instead.
  EXPECT_DOUBLE_EQ(ScaleRule{"tip-speed"}.exponent(), 1.0);
}

TEST(Sweep, ScaleRuleMisuseIsRejected) {
  const std::string path = resolve_case_path("tumbler");
  EXPECT_THROW(run_sweep(path, {}, {parse_sweep_axis("geometry.fill=0.3,0.5")}, 1, false, ScaleRule{"froude"}), InputError);
  EXPECT_THROW(run_sweep(path, {}, {parse_sweep_axis("geometry.diameter=0.15,0.3"), parse_sweep_axis("flow.rpm=6,12")}, 1,
                         false, ScaleRule{"froude"}),
               InputError);
  EXPECT_THROW(run_sweep(path, {}, {parse_sweep_axis("geometry.diameter=0.15,0.3")}, 1, false, ScaleRule{"bogus"}), InputError);
  EXPECT_THROW(run_sweep(resolve_case_path("shear_cell"), {}, {parse_sweep_axis("flow.pressure=78,117")}, 1, false,
                         ScaleRule{"", true}),
               InputError);
}
