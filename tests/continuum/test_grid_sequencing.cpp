// Grid sequencing, the Richardson error estimate, numerics.accuracy and continuation (issue 14).
// References come from finer grids of the same runs: IS on M/2, M and 2M, extrapolated with the
// order observed on those three grids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"
#include "core/case_paths.hpp"
#include "time/kinsol_steady.hpp"
#include "../steady_pair.hpp"

using namespace segflow;

namespace {

// The three cases were chosen for a convergence order in (1, 2) with the thesis constants; with
// the dem-fit set, fill 0.5 converges at order 2.12 and the order-2 estimate is then conservative
// (0.00207 against a true 0.00186), outside the bracket this test asserts.
std::unique_ptr<LoadedCase> load_main(std::vector<std::string> sets) {
  sets.insert(sets.begin(), "closure.parameter_set=thesis");
  std::vector<Override> o;
  for (const auto& s : sets) o.push_back(parse_override(s));
  return load_continuum_case(RawCase::from_file(resolve_case_path("tumbler")), o);
}

struct Reference {
  double IS = 0.0, order = 0.0;
};
// IS extrapolated from the runs on M (companion M/2) and 2M (companion M): three grids.
Reference reference(const ContinuumResult& on_M, const ContinuumResult& on_2M) {
  const double d1 = on_M.grids.at(1).IS - on_M.grids.at(0).IS, d2 = on_2M.grids.at(1).IS - on_2M.grids.at(0).IS;
  Reference ref;
  ref.order = std::log2(d1 / d2);
  ref.IS = on_2M.grids.at(1).IS + d2 / (std::pow(2.0, ref.order) - 1.0);
  return ref;
}

TEST(GridSequencing, ErrorEstimateBracketsTheTrueErrorOnThreeCases) {
  // The default grid (28 tubes; companion 14): the bracket [order 2, order 1] of the Richardson
  // estimate contains the error against the three-grid extrapolation, whose own order lies in
  // (1, 2) on these cases. (Density ratio 2 instead, species2.rho = 5000, converges at order
  // 2.4 there: the estimate is then conservative by 1.4x; validation/tumbler/NOTES.md.)
  for (const auto& extra : std::vector<std::string>{"geometry.fill=0.5", "geometry.fill=0.3", "flow.rpm=6"}) {
    auto L = load_main({extra});
    const auto r = run_continuum(*L->problem, L->numerics);
    auto L2 = load_main({extra, "numerics.cells_across=56"});
    const auto r2 = run_continuum(*L2->problem, L2->numerics);
    ASSERT_EQ(r.grids.size(), 2u) << r.path;
    ASSERT_EQ(r.grids[0].resolution, 14u);
    ASSERT_EQ(r2.grids[0].resolution, 28u);
    EXPECT_NEAR(r2.grids[0].IS, r.IS_steady, 1e-6);  // the same grid solved twice, to the Newton tolerance
    const Reference ref = reference(r, r2);
    const double err = std::abs(r.IS_steady - ref.IS);
    std::printf("%s: IS %.6f, reference %.6f (order %.2f), error %.3g in [%.3g, %.3g], estimate %.3g\n", extra.c_str(),
                r.IS_steady, ref.IS, ref.order, err, r.IS_error_low, r.IS_error_high, r.IS_error);
    ASSERT_GT(ref.order, 1.0);
    ASSERT_LT(ref.order, 2.0);
    EXPECT_LE(r.IS_error_low, err) << extra;
    EXPECT_GE(r.IS_error_high, err) << extra;
  }
}

TEST(GridSequencing, AccuracyPicksAGridThatMeetsIt) {
  auto L = load_main({"numerics.accuracy=0.01"});
  const auto r = run_continuum_case(*L);
  auto L2 = load_main({"numerics.accuracy=0.004"});
  const auto r2 = run_continuum_case(*L2);
  ASSERT_GE(r2.grids.size(), 3u) << r2.path;
  // Reference from the three grids of the finer run (14, 28, 56).
  const double d1 = r2.grids[1].IS - r2.grids[0].IS, d2 = r2.grids[2].IS - r2.grids[1].IS, p = std::log2(d1 / d2);
  const double ref = r2.grids[2].IS + d2 / (std::pow(2.0, p) - 1.0);
  std::printf("accuracy 1 %%: grid %zu, IS %.6f (error %.3g %%); 0.4 %%: grid %zu, IS %.6f (error %.3g %%); reference %.6f\n",
              r.grids.back().resolution, r.IS_steady, 100 * std::abs(r.IS_steady - ref) / ref, r2.grids.back().resolution,
              r2.IS_steady, 100 * std::abs(r2.IS_steady - ref) / ref, ref);
  EXPECT_LE(r.IS_error, 0.01 * r.IS_steady);
  EXPECT_LT(std::abs(r.IS_steady - ref), 0.01 * ref);
  EXPECT_LE(r2.IS_error, 0.004 * r2.IS_steady);
  EXPECT_LT(std::abs(r2.IS_steady - ref), 0.004 * ref);
  EXPECT_GT(r2.grids.back().resolution, r.grids.back().resolution);  // tighter accuracy, finer grid
  EXPECT_EQ(L2->problem->resolution(), r2.grids.back().resolution);  // the writers see the chosen grid
}

TEST(GridSequencing, ExtremesReachTheNewtonPathWithoutTimeIntegration) {
  // Every size ratio 0.2 ... 0.9 (rheology-size, layer Pe up to ~1e4) and density ratios 1 ... 20,
  // the default path with t_steady: the steady state comes from Newton on every grid; no fallback
  // to the time path, and the root is bounded and conservative. The path is asserted, not the time
  // (validation/tumbler/NOTES.md, session 9). t_steady is either found or reported as a lower bound.
  std::vector<std::string> cases;
  for (int k = 2; k <= 9; ++k) cases.push_back("species2.d=" + std::to_string(0.3 * k) + "e-3");
  for (int q : {1, 2, 5, 10, 20}) cases.push_back("species1.rho=" + std::to_string(7900.0 / q));
  for (const auto& extra : cases) {
    auto L = load_main({extra});
    const auto r = run_continuum(*L->problem, L->numerics);
    std::printf("%s: t_steady %.3f (bound %.3f); %s\n", extra.c_str(), r.t_steady, r.t_steady_bound, r.path.c_str());
    ASSERT_TRUE(r.newton.converged) << extra << ": " << r.newton.message;
    EXPECT_EQ(r.path.rfind("grid sequencing", 0), 0u) << r.path;
    EXPECT_EQ(r.path.find("time integration to steady state"), std::string::npos) << r.path;
    EXPECT_EQ(r.path.find("pseudo-transient"), std::string::npos) << r.path;
    ASSERT_EQ(r.grids.size(), 2u) << r.path;
    EXPECT_EQ(r.grids.back().resolution, 28u);
    EXPECT_LT(r.mass_error, 1e-12);
    EXPECT_GE(r.c_min, -1e-12);
    EXPECT_LE(r.c_max, 1.0 + 1e-12);
    if (r.t_steady < 0.0) EXPECT_GT(r.t_steady_bound, 0.0) << extra;  // not settled: a lower bound is reported
    else EXPECT_TRUE(std::isnan(r.t_steady_bound)) << extra;
  }
}

TEST(GridSequencing, FirstOrderPreconditionerReachesTheDirectRootOnASparserPattern) {
  // The main case on 28 tubes from the 14-tube root: exact Newton against Newton-Krylov whose
  // preconditioner is the LU of the first-order scheme's Jacobian (steady_preconditioner), fresh
  // at every iteration. Same root to the solve's tolerance; the first-order pattern has at most
  // 0.6x the entries of the second-order one (measured 0.50x: 5 neighbours against 9 + 1).
  auto L = load_main({});
  ContinuumProblem& P = *L->problem;
  auto coarse = P.at_resolution(P.resolution() / 2);
  NumericsOptions no_time = L->numerics;
  no_time.t_steady = false;
  const auto rc = run_continuum(*coarse, no_time);
  ASSERT_TRUE(rc.newton.converged) << rc.newton.message;
  FvSystem& G = *P.steady_system();
  FvSystem* low = P.steady_preconditioner();
  ASSERT_NE(low, nullptr);
  EXPECT_LE(low->jacobian_pattern().nnz(), 0.6 * G.jacobian_pattern().nnz());
  SteadyOptions direct;
  direct.ftol = 1e-8;  // at 1e-6 the roots differed by 1.0e-8: the bound below leaves ~100x
  SteadyOptions krylov = direct;
  krylov.krylov = true;
  krylov.preconditioner = low;
  const auto pair = test::solve_steady_pair(P, G, P.prolong(*coarse, rc.c_final.data()), direct, krylov);
  const SteadyStats &sa = pair.a, &sb = pair.b;
  ASSERT_TRUE(sa.converged) << sa.summary();
  ASSERT_TRUE(sb.converged) << sb.summary();
  const double diff = pair.root_distance;
  EXPECT_LT(diff, 1e-8) << sa.summary() << "\n" << sb.summary();
  std::printf("roots differ by %.2g\n%s\n%s\n", diff, sa.summary().c_str(), sb.summary().c_str());
  EXPECT_EQ(sb.jac_evals, sb.iters) << sb.summary();  // setup_every 1: one first-order LU per iteration
  EXPECT_GT(sb.krylov_iters, sb.iters) << sb.summary();
  // The default run takes this path on its case grid.
  const auto r = run_continuum(P, L->numerics);
  EXPECT_NE(r.grids.back().how.find("Newton-Krylov (first-order preconditioner)"), std::string::npos) << r.path;
}

TEST(GridSequencing, ContinuationFromANeighbourGivesTheIndependentRoot) {
  // Newton on 12 RPM started from the 10 RPM root, against 12 RPM on its own.
  auto L10 = load_main({"flow.rpm=10"});
  const auto r10 = run_continuum(*L10->problem, L10->numerics);
  auto L = load_main({});
  const auto alone = run_continuum(*L->problem, L->numerics);
  auto Lc = load_main({});
  const auto cont = run_continuum(*Lc->problem, Lc->numerics, false, r10.c_final);
  ASSERT_TRUE(cont.newton.converged);
  EXPECT_NE(cont.path.find("continuation"), std::string::npos) << cont.path;
  EXPECT_NEAR(cont.IS_steady, alone.IS_steady, L->numerics.steady_tol);
  EXPECT_EQ(cont.t_steady, alone.t_steady);  // t_steady comes from the same companion run
}

TEST(GridSequencing, TSteadyFromTheTenTubeGridMatchesTheCaseGridsLongIntegration) {
  // The default (dem-fit) drum: t_steady comes from the time integration of a 10-tube grid
  // (TumblerProblem::t_steady_resolution) while the steady IS comes from Newton on 14 and 28.
  // Reference: the case grid (28 tubes) integrated to t = 60 s with IS(t) after every step, and
  // the first time after which that series stays within 1 % of the 28-tube root (the definition
  // of t_steady, over the whole 60 s rather than half a revolution past the entry). Measured
  // -0.0 / +1.2 / +1.4 % (validation/tumbler/NOTES.md, session 9); 5 % is the accuracy asked of
  // the estimate. Not on the thesis set at density ratio >= 2, where the 10-tube estimate is off
  // by -15 % and more (the notes' table): the test is not meant to hide that.
  auto load = [](std::vector<std::string> sets) {
    std::vector<Override> o;
    for (const auto& s : sets) o.push_back(parse_override(s));
    return load_continuum_case(RawCase::from_file(resolve_case_path("tumbler")), o);
  };
  for (const auto& extra : std::vector<std::string>{"geometry.fill=0.5", "geometry.fill=0.3", "flow.rpm=6"}) {
    auto L = load({extra});
    const auto r = run_continuum(*L->problem, L->numerics);
    auto Lr = load({extra, "numerics.grid_sequencing=false", "numerics.t_end=60"});
    const auto ref = run_continuum(*Lr->problem, Lr->numerics);
    ASSERT_TRUE(r.newton.converged) << extra;
    EXPECT_EQ(r.t_steady_resolution, 10u) << r.path;
    EXPECT_NE(r.path.find("t_steady and IS(t) from grid 10"), std::string::npos) << r.path;
    ASSERT_GE(ref.t.size(), 600u) << "the reference samples IS(t) after every step (steps <= 0.1 s)";
    const double band = 0.01 * r.IS_steady;
    double t_ref = -1.0;
    for (std::size_t k = 0; k < ref.t.size(); ++k)
      if (std::abs(ref.IS[k] - r.IS_steady) <= band) {
        if (t_ref < 0.0) t_ref = ref.t[k];
      } else {
        t_ref = -1.0;
      }
    ASSERT_GT(t_ref, 0.0) << extra << ": the 28-tube series is not within 1 % of its root by 60 s";
    ASSERT_LT(t_ref, 45.0) << extra << ": settled too late for a 60 s reference to confirm it";
    EXPECT_NEAR(r.t_steady, t_ref, 0.05 * t_ref) << extra;
    std::printf("%s: t_steady %.4f s (grid 10) vs %.4f s (grid 28 over 60 s)\n", extra.c_str(), r.t_steady, t_ref);
  }
}

}  // namespace
