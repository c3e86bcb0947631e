// Issue 17.8: every Newton solve leaked the string KINGetReturnFlagName returns (24 B). The
// sanitizer build (.ci/sanitize) catches any leak; this test catches this one in the plain build
// too, by the heap in use across repeated steady solves.
#include <malloc.h>

#include <algorithm>

#include <gtest/gtest.h>

#include "../shear_cell_fixture.hpp"
#include "tests/cli_run.hpp"


namespace segflow {
namespace {

double steady_once() {
  auto L = fixture::shear_case(1e-3, 1e-6, 40);
  const ContinuumResult r = run_continuum(*L->problem, L->numerics);
  EXPECT_TRUE(r.newton.converged) << r.newton.message;
  return r.IS_steady;
}

TEST(SolverLeaks, RepeatedNewtonSolvesDoNotGrowTheHeap) {
#ifdef SEGFLOW_UNDER_ASAN
  GTEST_SKIP() << "under AddressSanitizer, LeakSanitizer checks every allocation instead";
#endif
  // Allocator caches and containers grow in steps over the first few hundred solves (and, beside
  // another test under ctest -j2, in further steps: 1824 and 2736 B in the two windows of one CI
  // run); a leak grows linearly, in every window. So count two windows of 300 solves after 450 and
  // require the smaller growth to stay below half of one leaked flag name (24 B) per solve: the
  // leak this test guards against gives twice the bound in each window.
  for (int i = 0; i < 450; ++i) steady_once();
  constexpr int kSolves = 300;
  long grown[2];
  for (long& g : grown) {
    const std::size_t before = mallinfo2().uordblks;
    for (int i = 0; i < kSolves; ++i) steady_once();
    g = static_cast<long>(mallinfo2().uordblks) - static_cast<long>(before);
  }
  const long least = std::min(grown[0], grown[1]);
  EXPECT_LT(least, 24L * kSolves / 2) << "heap grew by " << grown[0] << " and " << grown[1] << " B over two windows of "
                                      << kSolves << " steady solves";
}

}  // namespace
}  // namespace segflow
