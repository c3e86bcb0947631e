// Building blocks: Godunov flux, coloured Jacobian, IS, plateau detection, decay modes, KLU ordering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "continuum/face_flux.hpp"
#include "measure/intensity.hpp"
#include "shear_cell_fixture.hpp"
#include "time/delay_mode.hpp"
#include "time/delay_spectrum.hpp"
#include "time/kinsol_steady.hpp"
#include "time/klu_ordering.hpp"
#include "steady_pair.hpp"

using namespace segflow;

TEST(GodunovFlux, ConsistentAndMonotone) {
  for (double w : {1.0, -0.7}) {
    for (double c = 0; c <= 1.0; c += 0.05) EXPECT_NEAR(godunov_segregation_flux(c, c, w), w * c * (1 - c), 1e-15);
    // Monotone flux: non-decreasing in the upwind-left state, non-increasing in the right state.
    for (double a = 0; a <= 1.0; a += 0.05)
      for (double b = 0; b <= 1.0; b += 0.05) {
        const double f = godunov_segregation_flux(a, b, w);
        EXPECT_GE(godunov_segregation_flux(a + 0.01, b, w), f - 1e-15);
        EXPECT_LE(godunov_segregation_flux(a, b + 0.01, w), f + 1e-15);
      }
  }
  // Exact Riemann solutions for w > 0: transonic rarefaction takes the sonic value f(1/2).
  EXPECT_DOUBLE_EQ(godunov_segregation_flux(0.9, 0.1, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(godunov_segregation_flux(0.1, 0.9, 1.0), 0.09);  // shock: min of the two
  // No flux out of a pure region: c = 0 or 1 on both sides.
  EXPECT_EQ(godunov_segregation_flux(1.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(godunov_segregation_flux(0.0, 0.0, 1.0), 0.0);
}

TEST(ColouredJacobian, MatchesColumnByColumnDifferences) {
  auto L = fixture::shear_case(2e-3, 1e-5, 40, 0.4, {{"initial.state", "segregated"}});
  FvSystem& sys = L->problem->system();
  const std::size_t n = sys.size();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::vector<double> c(n), f0(n), f1(n);
  for (auto& x : c) x = u(rng);
  sys.rhs(0, c.data(), f0.data());
  ColouredJacobian J(sys.jacobian_pattern());
  EXPECT_LE(J.colours(), 5);  // a 5-point stencil needs 5 colours
  std::vector<double> vals(J.pattern().nnz());
  J.evaluate(sys, 0, c.data(), f0.data(), vals.data());
  double worst = 0, scale = 0;
  for (std::size_t j = 0; j < n; ++j) {
    auto cp = c;
    const double h = 1e-7;
    cp[j] += h;
    sys.rhs(0, cp.data(), f1.data());
    for (long k = J.pattern().col_ptr[j]; k < J.pattern().col_ptr[j + 1]; ++k) {
      const long i = J.pattern().row_idx[k];
      const double ref = (f1[i] - f0[i]) / h;
      worst = std::max(worst, std::abs(ref - vals[k]));
      scale = std::max(scale, std::abs(ref));
    }
    // Entries outside the pattern must be exactly zero: the pattern is complete.
    for (std::size_t i = 0; i < n; ++i) {
      bool in = false;
      for (long k = J.pattern().col_ptr[j]; k < J.pattern().col_ptr[j + 1]; ++k) in |= J.pattern().row_idx[k] == static_cast<long>(i);
      if (!in) EXPECT_EQ(f1[i], f0[i]) << "row " << i << " col " << j;
    }
  }
  // Differences of a piecewise-smooth rhs with h = 1e-7: agreement to ~1e-5 relative.
  EXPECT_LT(worst, 1e-4 * scale);
}

TEST(Intensity, KnownBoxes) {
  const auto step = intensity_of_segregation({0, 0, 1, 1});
  EXPECT_DOUBLE_EQ(step.mean, 0.5);
  EXPECT_DOUBLE_EQ(step.IS, std::sqrt(1.0 / 3.0));  // 4 * 0.25 / 3
  EXPECT_DOUBLE_EQ(step.normalized, std::sqrt(1.0 / 3.0) / 0.5);
  EXPECT_DOUBLE_EQ(intensity_of_segregation({0.3, 0.3, 0.3}).IS, 0.0);
  EXPECT_THROW(intensity_of_segregation({0.5}), std::invalid_argument);
}

TEST(Plateau, FindsTheFlatTailOfANoisyRelaxation) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<double> t, x;
  for (int i = 0; i < 2000; ++i) {
    t.push_back(i * 0.01);
    x.push_back(0.1 + 0.3 * std::exp(-t.back() / 1.0) + noise(rng));  // settles after ~5 s
  }
  const Plateau p = detect_plateau(t, x);
  ASSERT_TRUE(p.found);
  EXPECT_GT(p.t_start, 3.0);   // the transient (0.3 e^{-t}) is above the noise until t ~ 4
  EXPECT_LT(p.t_start, 10.0);  // and the search covers only the first half
  EXPECT_NEAR(p.mean, 0.1, 4 * 0.005 / std::sqrt(p.samples) + 1e-3);
  EXPECT_NEAR(p.stddev, 0.005, 0.002);
}

namespace {
// dx/dt = -a x(t) + b x(t - tau) and an inert y with dy/dt = x (nothing depends on y, like a
// tumbler band's mean): the mode e^{-sigma t} gives the gain e^{sigma tau} on the delayed term.
class ScalarDelay final : public FvSystem {
 public:
  double a = 1.0, b = 0.2, tau = 1.0, gain = 1.0;
  std::size_t size() const override { return 2; }
  void rhs(double, const double* c, double* d) override {
    d[0] = -a * c[0] + b * gain * c[0];
    d[1] = c[0];
  }
  SparsityPattern jacobian_pattern() const override { return SparsityPattern::from_row_stencils({{0}, {0, 1}}); }
  const std::vector<double>& mass_weights() const override { return w_; }

 private:
  std::vector<double> w_{1.0, 1.0};
};

// -tridiag(-1, 2, -1): eigenvalues -(2 - 2 cos(k pi / 4)), k = 1..3.
class Tridiagonal final : public FvSystem {
 public:
  std::size_t size() const override { return 3; }
  void rhs(double, const double* c, double* d) override {
    d[0] = -2 * c[0] + c[1];
    d[1] = c[0] - 2 * c[1] + c[2];
    d[2] = c[1] - 2 * c[2];
  }
  SparsityPattern jacobian_pattern() const override {
    return SparsityPattern::from_row_stencils({{0, 1}, {0, 1, 2}, {1, 2}});
  }
  const std::vector<double>& mass_weights() const override { return w_; }

 private:
  std::vector<double> w_{1.0, 1.0, 1.0};
};
}  // namespace

TEST(DelayMode, ScalarDelayEquationAndAMatrixWithoutDelay) {
  // sigma = a - b e^{sigma tau}: the root by bisection, against the secant on mu(sigma). The
  // coloured FD Jacobian of a linear rhs is exact to round-off, hence the 1e-7 tolerance.
  ScalarDelay s;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 100; ++k) ((0.5 * (lo + hi) - s.a + s.b * std::exp(0.5 * (lo + hi) * s.tau)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  const DecayMode m = slowest_decay(
      [&](double sigma) -> FvSystem& {
        s.gain = std::exp(sigma * s.tau);
        return s;
      },
      {0.3, 0.0}, 0.5);
  ASSERT_TRUE(m.found) << m.message;
  EXPECT_NEAR(m.sigma, lo, 1e-7);  // the inert y (eigenvalue 0) is deflated, not found
  Tridiagonal t;
  const DecayMode e = slowest_decay([&](double) -> FvSystem& { return t; }, {0.0, 0.0, 0.0}, 0.5);
  ASSERT_TRUE(e.found) << e.message;
  EXPECT_NEAR(e.sigma, 2.0 - std::sqrt(2.0), 1e-7);
}

TEST(DelaySpectrum, ComplexRootOfTheDelayedNegativeFeedbackAndARealRoot) {
  // x' = -x(t - 1): modes lambda e^lambda = -1, the rightmost pair lambda = W0(-1) (Lambert W),
  // -0.318131505204764 +- 1.337235701430689 i. The FD Jacobian of a linear rhs is exact to
  // round-off, hence 1e-8. Then the real root of ScalarDelay's sigma = a - b e^{sigma tau}
  // (bisection) is found as lambda = -sigma from a complex start.
  ScalarDelay s;
  s.a = 0.0, s.b = -1.0, s.tau = 1.0;
  auto at = [&](double sigma) -> FvSystem& {
    s.gain = std::exp(sigma * s.tau);
    return s;
  };
  const DelaySystem d = linear_delay_system(at, {0.3, 0.0}, {{0, s.tau}});
  const ComplexMode m = delay_mode_near(d, {-0.5, 1.0});
  ASSERT_TRUE(m.found) << m.message;
  EXPECT_NEAR(m.lambda.real(), -0.318131505204764, 1e-8) << m.message;
  EXPECT_NEAR(m.lambda.imag(), 1.337235701430689, 1e-8) << m.message;
  s.a = 1.0, s.b = 0.2;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 100; ++k) ((0.5 * (lo + hi) - s.a + s.b * std::exp(0.5 * (lo + hi) * s.tau)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  const ComplexMode r = delay_mode_near(linear_delay_system(at, {0.3, 0.0}, {{0, s.tau}}), {-0.5, 0.2});
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NEAR(r.lambda.real(), -lo, 1e-8) << r.message;
  EXPECT_NEAR(r.lambda.imag(), 0.0, 1e-8) << r.message;
}

TEST(KinsolSteady, NewtonKrylovWithAStaleLuReachesTheDirectRoot) {
  // Shear cell, Pe = 20, 200 cells, from the uniform state: exact Newton (LU every iteration)
  // and GMRES preconditioned by the LU of the first iteration's Jacobian (refreshed every 10)
  // reach the same root to the solve's tolerance; the Krylov solve factors at most once per 10
  // iterations and does iterate in GMRES.
  auto L = fixture::shear_case(1e-3, 6.75e-6, 200, 0.3);
  ContinuumProblem& P = *L->problem;
  FvSystem& G = *P.steady_system();
  SteadyOptions direct;
  direct.ftol = 1e-10;
  SteadyOptions krylov = direct;
  krylov.krylov = true;
  krylov.setup_every = 10;
  const auto pair = test::solve_steady_pair(P, G, P.initial_state(), direct, krylov);
  const SteadyStats &sa = pair.a, &sb = pair.b;
  ASSERT_TRUE(sa.converged) << sa.summary();
  ASSERT_TRUE(sb.converged) << sb.summary();
  const double diff = pair.root_distance;
  EXPECT_LT(diff, 1e-8) << sa.summary() << "\n" << sb.summary();
  EXPECT_LE(sb.jac_evals, (sb.iters + 9) / 10) << sb.summary();
  EXPECT_GT(sb.krylov_iters, 0) << sb.summary();
  EXPECT_EQ(sa.jac_evals, sa.iters) << sa.summary();
}

TEST(KluOrdering, MetisSolvesAndLeavesLessFillThanTheNaturalOrderOnAGridLaplacian) {
  // 5-point Laplacian on a 50 x 50 grid (+ I): nested dissection fills O(n log n), the natural
  // (banded) order O(n^1.5); both factorisations solve to round-off.
  const long m = 50, n = m * m;
  std::vector<SuiteSparse_long> p{0}, idx;
  std::vector<double> x;
  for (long j = 0; j < n; ++j) {
    const long c = j % m;
    for (long i : {j - m, j - 1, j, j + 1, j + m}) {
      if (i < 0 || i >= n || (i == j - 1 && c == 0) || (i == j + 1 && c == m - 1)) continue;
      idx.push_back(i);
      x.push_back(i == j ? 5.0 : -1.0);
    }
    p.push_back(static_cast<SuiteSparse_long>(idx.size()));
  }
  auto factor = [&](int ordering, std::vector<SuiteSparse_long>* perm) {
    klu_l_common common;
    klu_l_defaults(&common);
    common.btf = 0;
    common.ordering = ordering;
    if (ordering == 3) common.user_order = &metis_klu_order;
    klu_l_symbolic* sym = ordering == 3 ? klu_l_analyze(n, p.data(), idx.data(), &common)
                                        : klu_l_analyze_given(n, p.data(), idx.data(), perm->data(), perm->data(), &common);
    EXPECT_NE(sym, nullptr);
    klu_l_numeric* num = klu_l_factor(p.data(), idx.data(), x.data(), sym, &common);
    EXPECT_NE(num, nullptr);
    std::vector<double> b(static_cast<std::size_t>(n), 1.0);
    klu_l_solve(sym, num, n, 1, b.data(), &common);
    double worst = 0.0;  // residual of A b = 1
    for (long j = 0; j < n; ++j) {
      double s = 0.0;
      for (SuiteSparse_long k = p[j]; k < p[j + 1]; ++k) s += x[k] * b[static_cast<std::size_t>(idx[k])];
      worst = std::max(worst, std::abs(s - 1.0));  // A is symmetric: row j = column j
    }
    EXPECT_LT(worst, 1e-12);
    const long fill = num->lnz + num->unz;
    klu_l_free_numeric(&num, &common);
    klu_l_free_symbolic(&sym, &common);
    return fill;
  };
  std::vector<SuiteSparse_long> natural(static_cast<std::size_t>(n));
  for (long j = 0; j < n; ++j) natural[static_cast<std::size_t>(j)] = j;
  const long fill_natural = factor(2, &natural), fill_metis = factor(3, nullptr);
  EXPECT_LT(fill_metis, fill_natural / 2) << fill_metis << " vs " << fill_natural;
}
