// Issue 17.8: every Newton solve leaked the string KINGetReturnFlagName returns (24 B). The
// sanitizer build (.ci/sanitize) catches any leak; this test catches this one in the plain build
// too, by the heap in use across repeated steady solves.
#include <malloc.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "../shear_cell_fixture.hpp"
#include "tests/cli_run.hpp"

namespace segflow {
namespace {

void steady_once() {
  auto L = fixture::shear_case(1e-3, 1e-6, 40);
  const ContinuumResult r = run_continuum(*L->problem, L->numerics);
  EXPECT_TRUE(r.newton.converged) << r.newton.message;
}

long heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<long>(m.uordblks + m.hblkhd);
}

// glibc's per-thread cache (tcache) keeps up to 7 freed chunks per size class, and mallinfo2
// counts them as in use: with it the heap "in use" wandered by hundreds of bytes from solve to
// solve and crept up while the cache filled (+8880 B over solves 21-320, +912 and +928 B over
// 451-750 and 751-1050, then level up to 2000; CI windows after 450: 1.8 to 4.6 kB) with nothing
// leaked (heaptrack: no allocation from the solves left at exit), so any bound on it was flaky. With the tcache off the heap in use is
// flat: from the third of 1500 solves on it stayed within 64 B, and 300 solves after 20 grew by
// 0 B in each of 5 runs at load 14. So the measurement runs in a child started with it off.
bool tcache_off() {
  const char* t = std::getenv("GLIBC_TUNABLES");
  return t && std::string(t).find("glibc.malloc.tcache_count=0") != std::string::npos;
}

TEST(SolverLeaks, RepeatedNewtonSolvesDoNotGrowTheHeap) {
#ifdef SEGFLOW_UNDER_ASAN
  GTEST_SKIP() << "under AddressSanitizer, LeakSanitizer checks every allocation instead";
#endif
  if (!tcache_off()) {
    char exe[PATH_MAX] = {};
    ASSERT_GT(readlink("/proc/self/exe", exe, sizeof exe - 1), 0);
    const auto r = test::run_shell("GLIBC_TUNABLES=glibc.malloc.tcache_count=0 '" + std::string(exe) +
                                   "' --gtest_filter=SolverLeaks.RepeatedNewtonSolvesDoNotGrowTheHeap");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("[  PASSED  ] 1 test"), std::string::npos) << r.output;
    return;
  }
  // The first solves fill caches (100 kB, then a few kB); from the third on the heap is flat.
  for (int i = 0; i < 20; ++i) steady_once();
  // A leak of n bytes costs at least max(32, n + 8) B of heap per solve: a malloc(24) per solve
  // measured 9600 B over these 300 solves (so did malloc(8)), 20 times the bound, which is 7.5
  // times the measured wander (64 B).
  constexpr int kSolves = 300;
  constexpr long kBound = 480;
  const long before = heap_in_use();
  for (int i = 0; i < kSolves; ++i) steady_once();
  const long grown = heap_in_use() - before;
  EXPECT_LT(grown, kBound) << "heap grew by " << grown << " B over " << kSolves << " steady solves";
}

}  // namespace
}  // namespace segflow
