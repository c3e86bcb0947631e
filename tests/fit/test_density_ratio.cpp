// The density term's ratio exponent (closure.rho_power, Eq. 4-9: 1/2) against the stored DEM
// intruder runs of validation/fit/run_density_ratio.sh (ratios 1.9, 2, 3.16 at U = 1.2 m/s, seeds
// 1-8). Recomputed here from the runs' own JSON, independently of density_ratio.py: the weighted
// slope s of ln(rescaled velocity) on ln(rho) gives q = 1/2 - s. The shipped dem-fit set's q must
// lie within 2 SE of it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <vector>

#include "models/parameter_set.hpp"

namespace {

struct DensityRun {
  double ln_rho, ln_v, weight;
};

std::vector<DensityRun> stored_runs_at_U12() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(SEGFLOW_SOURCE_DIR) / "validation/fit/density_ratio";
  std::vector<fs::path> files = {fs::path(SEGFLOW_SOURCE_DIR) / "validation/fit/dem/U1.2.json"};
  for (const auto& e : fs::directory_iterator(dir))
    if (std::regex_match(e.path().filename().string(), std::regex(R"(rho\d+_U1\.2_s\d+\.json)"))) files.push_back(e.path());
  std::vector<DensityRun> out;
  for (const auto& f : files) {
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(f));
    if (j["segregation_velocity"].is_null() || j["segregation_velocity_se"].is_null()) continue;
    const double w = j["segregation_velocity"], se = j["segregation_velocity_se"], rho = j["density_ratio"];
    const double v = std::abs(w) * std::sqrt(rho) / (rho - 1.0);  // rescaled up to the common sqrt(g d)
    out.push_back({std::log(rho), std::log(v), (w / se) * (w / se)});
  }
  return out;
}

TEST(DensityRatio, ShippedExponentIsWithinTwoSEOfTheStoredDemRuns) {
  const std::vector<DensityRun> runs = stored_runs_at_U12();
  ASSERT_GE(runs.size(), 20u) << "validation/fit/density_ratio: fewer runs than stored (run_density_ratio.sh)";
  double W = 0, X = 0, Y = 0;
  for (const auto& r : runs) W += r.weight, X += r.weight * r.ln_rho, Y += r.weight * r.ln_v;
  const double xm = X / W, ym = Y / W;
  double sxy = 0, sxx = 0;
  for (const auto& r : runs) sxy += r.weight * (r.ln_rho - xm) * (r.ln_v - ym), sxx += r.weight * (r.ln_rho - xm) * (r.ln_rho - xm);
  const double s = sxy / sxx;
  double chi2 = 0;
  for (const auto& r : runs) chi2 += r.weight * std::pow(r.ln_v - ym - s * (r.ln_rho - xm), 2);
  const double chi2_red = chi2 / static_cast<double>(runs.size() - 2);
  const double se = std::sqrt(1.0 / sxx) * std::max(1.0, std::sqrt(chi2_red));
  const double q_dem = 0.5 - s;
  // The stored runs give q = 0.529 +- 0.140 (density_ratio.py, 24 runs): the form is resolved to 0.14.
  EXPECT_NEAR(q_dem, 0.529, 1e-3);
  EXPECT_NEAR(se, 0.140, 1e-3);
  const segflow::ParameterSet& shipped = segflow::builtin_parameter_set("dem-fit");
  const double q_shipped = shipped.closure.has("rho_power") ? shipped.closure["rho_power"] : 0.5;
  EXPECT_LE(std::abs(q_shipped - q_dem), 2.0 * se) << "dem-fit rho_power " << q_shipped << " vs DEM " << q_dem << " +- " << se;
  // The drum's acetate/glass miss would need q ~ 0.14 (validation/matrix/NOTES.md): over 2 SE away.
  EXPECT_GT(std::abs(0.14 - q_dem), 2.0 * se);
}

}  // namespace
