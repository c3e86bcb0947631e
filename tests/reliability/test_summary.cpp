// Issue 11.7: the human summary printed the regime as one raw JSON blob (`regime (all) {...}`).
#include "tests/cli_run.hpp"
#include "io/readable_json.hpp"

namespace segflow {
namespace {

TEST(ReadableJson, UnitsFromSuffixesAlignedNamesNestedObjects) {
  const nlohmann::json j = {{"w_s_mid_m_per_s", 0.5}, {"D_mid_m2_per_s", 2e-7}, {"Froude", 0.012},
                            {"source", "Eq. 3-3"},    {"inner", {{"period_s", 5.0}}}, {"I", {1, 2}}};
  EXPECT_EQ(readable_json(j, "  "),
            "  D_mid   = 2e-07 m^2/s\n"
            "  Froude  = 0.012\n"
            "  I       = [1, 2]\n"
            "  inner:\n"
            "    period = 5 s\n"
            "  source  = Eq. 3-3\n"
            "  w_s_mid = 0.5 m/s\n");
}

class Summary : public test::TempDirTest {};

TEST_F(Summary, TumblerSummaryHasNoRawJson) {
  const auto r = test::run_segflow("--case tumbler --model rheology --quiet --no-plots --out x.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("{\""), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("regime (all)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("shear_rate_mid"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" 1/s\n"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace segflow
