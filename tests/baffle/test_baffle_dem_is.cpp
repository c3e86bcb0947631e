// The baffled continuum drum against the DEM's period-mean IS (issue 13 §2 target: within 0.03)
// at two of the DEM points of validation/baffle, live: the density pair at 32 RPM (the strongest
// baffle effect in the model) and the size pair at 8 RPM; all seven points are in
// validation/baffle/continuum/compare.md (run_continuum.sh). Inputs as run_continuum.sh: the DEM
// run's RPM, fill, dynamic angle and measured layer shear rate on cases/tumbler_baffle.toml.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "continuum/runner.hpp"

using namespace segflow;

namespace {

nlohmann::json dem(const std::string& run) {
  std::ifstream f(std::string(SEGFLOW_SOURCE_DIR) + "/validation/baffle/" + run + ".json");
  return nlohmann::json::parse(f);
}

ContinuumResult continuum_at(const nlohmann::json& d, bool size_pair) {
  std::smatch m;
  const std::string toml = d["case_resolved_toml"];
  EXPECT_TRUE(std::regex_search(toml, m, std::regex("\\nrpm = ([-0-9.eE+]+)")));
  std::vector<Override> o = {{"flow.rpm", m[1]},
                             {"geometry.fill", std::to_string(d["fill"].get<double>())},
                             {"flow.dynamic_angle", std::to_string(d["dynamic_angle"].get<double>())},
                             {"flow.shear_rate", std::to_string(d["layer_shear_rate"].get<double>())}};
  if (size_pair) {
    o.push_back({"species2.d", "0.00225"});
    o.push_back({"species2.rho", "2500.0"});
  }
  auto L = load_continuum_case(RawCase::from_file(std::string(SEGFLOW_SOURCE_DIR) + "/cases/tumbler_baffle.toml"), o);
  return run_continuum_case(*L);
}

}  // namespace

TEST(BaffleDemIS, PeriodMeanWithinTargetOfTheDem) {
  for (const auto& [run, size_pair] : std::vector<std::pair<std::string, bool>>{{"density_rpm32", false}, {"size_rpm8", true}}) {
    SCOPED_TRACE(run);
    const nlohmann::json d = dem(run);
    const ContinuumResult r = continuum_at(d, size_pair);
    ASSERT_TRUE(r.periodic.converged) << r.path;
    const double dem_mean = d["phase"]["IS_period_mean"];
    std::printf("%s: continuum period mean %.4f [%.4f, %.4f], DEM %.4f, %ld revolutions\n", run.c_str(), r.periodic.IS_mean,
                r.periodic.IS_min, r.periodic.IS_max, dem_mean, r.periodic.periods);
    EXPECT_NEAR(r.periodic.IS_mean, dem_mean, 0.03);
    EXPECT_LT(r.mass_error, 1e-12);
  }
}
