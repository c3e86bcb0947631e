// Issue 17.3: values inside their declared ranges that failed (std::bad_alloc at
// numerics.cells_across = 1e5) or hung (`segflow check` past 60 s at geometry.diameter = 100).
// Each must run or be refused at once, exit 2, with the reason.
#include "tests/cli_run.hpp"
#include "core/resource_budget.hpp"

namespace segflow {
namespace {

class Extremes : public test::TempDirTest {
 protected:
  // "At once" in CPU time: a hang or a real run takes minutes of it, while wall time also grows
  // with the machine's load (a flake under ctest -j2 beside other builds).
  test::CliResult timed(const std::string& args, double max_cpu_s, const std::string& prefix = "") {
    auto r = test::run_segflow(args, dir_, prefix);
    EXPECT_LT(r.cpu_s, max_cpu_s) << args;
    return r;
  }
};

TEST_F(Extremes, HugeGridIsRefusedByItsMemoryEstimate) {
  auto r = timed("check tumbler --set numerics.cells_across=100000", 10);
  EXPECT_EQ(r.status, 2) << r.output;  // outside the narrowed range
  EXPECT_NE(r.output.find("numerics.cells_across"), std::string::npos) << r.output;
  r = timed("check tumbler --set numerics.cells_across=4000", 10);  // largest in range: 64 GB
  if (usable_memory_bytes() >= 128e9) GTEST_SKIP() << "a machine this large may run it";
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'numerics.cells_across': the streamtube grid and its solver would need about 64 GB"),
            std::string::npos)
      << r.output;
}

TEST_F(Extremes, MemoryEstimateFollowsTheAddressSpaceLimit) {
#ifdef SEGFLOW_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer needs an unlimited address space";
#endif
  // 1000 tubes: about 4 GB by the estimate. Under a 2 GB limit it is refused, not bad_alloc.
  const auto r = timed("check tumbler --set numerics.cells_across=1000", 10, "ulimit -v 2000000;");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("ulimit"), std::string::npos) << r.output;
  EXPECT_EQ(timed("check tumbler --set numerics.cells_across=200", 10, "ulimit -v 2000000;").status, 0);
}

TEST_F(Extremes, LargestDrumIsCheckedQuickly) {
  auto r = timed("check tumbler --set geometry.diameter=100", 10);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'output.box_size': this asks for about 3.9e+07 IS boxes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("output.box_size >= 0.198 m"), std::string::npos) << r.output;
  r = timed("check tumbler --set geometry.diameter=100 --set output.box_size=0.5", 10);
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
}  // namespace segflow
