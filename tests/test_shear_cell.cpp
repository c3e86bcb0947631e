// Shear-cell solver against the analytic logistic steady state, conservation, bounds and
// stability at extreme Peclet numbers (src/physics.md §1, §2.1).
#include <gtest/gtest.h>

#include "measure/intensity.hpp"
#include "shear_cell_fixture.hpp"

using namespace segflow;
using segflow::fixture::Logistic;
using segflow::fixture::shear_case;

namespace {

const double H = 0.135;

struct Steady {
  ContinuumResult r;
  double l1 = 0.0, IS_exact = 0.0;
};

// Runs to a tight steady state and measures the L1 error of the cell averages.
Steady steady_vs_exact(double w, double D, long cells, double c0) {
  auto L = shear_case(w, D, cells, c0, {{"numerics.rtol", "1e-10"}, {"numerics.atol", "1e-13"}, {"numerics.steady_tol", "1e-11"}});
  Steady s;
  s.r = run_continuum(*L->problem, L->numerics);
  const Logistic ex = Logistic::solve(w, D, H, c0);
  const double dy = H / cells;
  for (long i = 0; i < cells; ++i) s.l1 += std::abs(s.r.c_final[i] - ex.mean(i * dy, (i + 1) * dy)) * dy / H;
  std::vector<double> boxes(10);
  for (int b = 0; b < 10; ++b) boxes[b] = ex.mean(b * H / 10, (b + 1) * H / 10);
  s.IS_exact = intensity_of_segregation(boxes).IS;
  return s;
}

bool monotone_non_decreasing(const std::vector<double>& c, double tol) {
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i] < c[i - 1] - tol) return false;
  return true;
}

}  // namespace

TEST(ShearCell, LogisticProfileAndISConvergeAtSecondOrder) {
  const double w = 1e-3, D = 2.7e-5, c0 = 0.3;  // Pe = wH/D = 5
  std::vector<double> err, is_err;
  for (long n : {25, 50, 100, 200}) {
    const Steady s = steady_vs_exact(w, D, n, c0);
    ASSERT_TRUE(s.r.steady_reached);
    err.push_back(s.l1);
    is_err.push_back(std::abs(s.r.IS_steady - s.IS_exact));
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    const double order = std::log2(err[k - 1] / err[k]);
    std::printf("  cells %d -> %d: L1 %.3e -> %.3e, observed order %.3f\n", 25 << (k - 1), 25 << k, err[k - 1], err[k], order);
    EXPECT_GE(order, 1.8) << "L1 error " << err[k - 1] << " -> " << err[k];
  }
  // At 200 cells the profile is within 1e-4 (L1) and the binned IS within 1e-4 of the analytic.
  EXPECT_LT(err.back(), 1e-4);
  EXPECT_LT(is_err.back(), 1e-4);
  EXPECT_LT(is_err.back(), is_err.front());
}

TEST(ShearCell, MassConservedToRoundOffAndBoundsHold) {
  for (const char* init : {"mixed", "segregated", "inverted"}) {
    auto L = shear_case(5e-3, 1e-5, 200, 0.4, {{"initial.state", init}});
    const auto r = run_continuum(*L->problem, L->numerics);
    EXPECT_LT(r.mass_error, 1e-12) << init;
    // Semi-discrete bounds are exact (LED scheme, clipped flux); BDF overshoots are repaired
    // conservatively (bound_repair.hpp), so only round-off (1e-13) may remain.
    EXPECT_GE(r.c_min, -1e-13) << init;
    EXPECT_LE(r.c_max, 1 + 1e-13) << init;
    EXPECT_TRUE(r.steady_reached) << init;
  }
}

TEST(ShearCell, StableFromPureDiffusionToPecletOneHundredThousand) {
  const double w = 1e-3;
  for (double Pe : {1e-3, 1e-1, 1.0, 10.0, 1e3, 1e5}) {
    const double D = w * H / Pe;
    auto L = shear_case(w, D, 100, 0.5);
    ContinuumResult r;
    ASSERT_NO_THROW(r = run_continuum(*L->problem, L->numerics)) << "Pe " << Pe;
    EXPECT_TRUE(r.steady_reached) << "Pe " << Pe;
    EXPECT_LT(r.mass_error, 1e-12) << "Pe " << Pe;
    EXPECT_GE(r.c_min, -1e-13) << "Pe " << Pe;
    EXPECT_LE(r.c_max, 1 + 1e-13) << "Pe " << Pe;
    // No oscillation: the steady profile of the rising species increases upward.
    EXPECT_TRUE(monotone_non_decreasing(r.c_final, 1e-8)) << "Pe " << Pe;
    if (Pe >= 1e3) {
      // Fully segregated: IS approaches that of a sharp step over 10 boxes (5 full, 5 empty).
      EXPECT_NEAR(r.IS_steady, std::sqrt(10 * 0.25 / 9), 0.02) << "Pe " << Pe;
    }
    if (Pe <= 1e-3) EXPECT_LT(r.IS_steady, 1e-3) << "Pe " << Pe;
  }
}

TEST(ShearCell, DiluteAndDenseMixturesMatchTheLogistic) {
  for (double c0 : {0.01, 0.99}) {
    const Steady s = steady_vs_exact(1e-3, 1.35e-5, 200, c0);  // Pe = 10
    EXPECT_TRUE(s.r.steady_reached) << c0;
    EXPECT_LT(s.r.mass_error, 1e-12) << c0;
    EXPECT_GE(s.r.c_min, -1e-13) << c0;
    EXPECT_LE(s.r.c_max, 1 + 1e-13) << c0;
    EXPECT_LT(s.l1, 2e-4) << c0;
    EXPECT_NEAR(s.r.IS_steady, s.IS_exact, 2e-3 * s.IS_exact + 1e-5) << c0;
  }
}

TEST(ShearCell, PureDiffusionMixesASegregatedStart) {
  auto L = shear_case(0.0, 1e-4, 100, 0.5, {{"initial.state", "segregated"}});
  const auto r = run_continuum(*L->problem, L->numerics);
  EXPECT_NEAR(r.IS.front(), std::sqrt(10 * 0.25 / 9), 1e-12);  // step on 10 boxes
  EXPECT_LT(r.IS_steady, 1e-5);
  EXPECT_LT(r.mass_error, 1e-12);
}
