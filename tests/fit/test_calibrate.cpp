// The size-term fit (A, C of rheology-size, src/physics.md §8 D1) and `segflow calibrate` end to end:
// a tiny DEM set is run and fitted, and the parameter set it writes is the one a continuum case
// then uses. The shipped dem-fit set is checked against its stored DEM points.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <set>

#include "continuum/continuum_case.hpp"
#include "models/parameter_set.hpp"
#include "models/rheology_fit.hpp"
#include "models/rheology_functions.hpp"
#include "models/rheology_terms.hpp"
#include "tests/cli_run.hpp"

namespace segflow {
namespace {

namespace fs = std::filesystem;

// Synthetic size-intruder points from the term itself (d = 9 mm, g = 9.81).
RheologyData size_points(double A, double C, const ParamValues& rheology, double noise, unsigned seed,
                         double A_I = 0.0) {
  const RheologyFunctions rf(rheology);
  std::mt19937 gen(seed);
  std::normal_distribution<double> n01;
  RheologyData d;
  for (double I : {0.2, 0.35, 0.5})
    for (double r : {0.5, 0.6, 0.75, 0.9, 1.0}) {
      const RheologySizeTerm::Constants k{A, C, 0.74, 0.0, A_I};
      const double w = std::sqrt(9.81 * 9e-3) * A / (1.0 + A_I * I) * r * r * rf.z_times_I(I) * std::sqrt(rf.T_bar(I)) *
                       RheologySizeTerm::passage_factor(r, rf.phi(I), k);
      RheologyPoint p;
      p.I = I;
      p.size_ratio = r;
      p.d = 9e-3;
      p.g_n = 9.81;
      p.w_size_err = std::max(0.05 * w, 1e-4);
      p.w_size = w + (noise > 0 ? noise * p.w_size_err * n01(gen) : 0.0);
      p.source = "synthetic r=" + std::to_string(r);
      d.points.push_back(p);
    }
  return d;
}

ParamValues fixed_size() {
  ParamValues p;
  p.set("phi0", 0.74);
  p.set("lambda_power", 0.0);
  return p;
}

TEST(SizeFit, RecoversExactParametersAndVanishesAtEqualSize) {
  const ParamValues rh = resolve_params(rheology_param_specs(), {}, "rheology");
  const FitResult f = fit_size_term(size_points(0.37, 3.3, rh, 0.0, 1), rh, {}, fixed_size());
  EXPECT_NEAR(f.value("A"), 0.37, 1e-9 * 0.37);
  EXPECT_NEAR(f.value("C"), 3.3, 1e-9 * 3.3);
  EXPECT_LT(f.chi2, 1e-16);
  EXPECT_EQ(f.curve(1.0), 0.0);  // r = 1: the net passage is zero
  EXPECT_GT(f.curve(0.99), 0.0);
  EXPECT_LT(f.curve(0.99), 0.05 * f.curve(0.5));
  ASSERT_EQ(f.r.size(), 15u);
  ASSERT_EQ(f.fitted.size(), 15u);
}

// The I-saturation A / (1 + A_I I) (rheology_size.cpp) held fixed: A and C come back exactly at it,
// and the points made with A_I = 4 are not fitted exactly without it (the term depends on A_I).
TEST(SizeFit, RecoversAAtAFixedISaturation) {
  const ParamValues rh = resolve_params(rheology_param_specs(), {}, "rheology");
  ParamValues fixed = fixed_size();
  fixed.set("A_I", 4.0);
  const RheologyData d = size_points(1.9, 2.4, rh, 0.0, 1, 4.0);
  const FitResult f = fit_size_term(d, rh, {}, fixed);
  EXPECT_NEAR(f.value("A"), 1.9, 1e-9 * 1.9);
  EXPECT_NEAR(f.value("C"), 2.4, 1e-9 * 2.4);
  EXPECT_EQ(f.value("A_I"), 4.0);
  EXPECT_LT(f.chi2, 1e-16);
  const FitResult g = fit_size_term(d, rh, {}, fixed_size());
  EXPECT_GT(g.chi2, 1.0);  // I = 0.2-0.5: the saturation changes w by 1.8x over the points
}

TEST(SizeFit, StandardErrorsMatchReplicateScatter) {
  // 200 noisy replicates (Gaussian, 1 SE per point): the reported SE of A and C must match the
  // scatter of the estimates (the SD itself is uncertain to 5 %), and the means be unbiased.
  const ParamValues rh = resolve_params(rheology_param_specs(), {}, "rheology");
  const int n = 200;
  std::vector<double> A, C, seA, seC;
  for (int i = 0; i < n; ++i) {
    const FitResult f = fit_size_term(size_points(0.37, 3.3, rh, 1.0, 100 + i), rh, {}, fixed_size());
    A.push_back(f.value("A"));
    C.push_back(f.value("C"));
    seA.push_back(f.se("A"));
    seC.push_back(f.se("C"));
  }
  auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  auto sd = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  };
  std::printf("size fit: A scatter %.4g, mean SE %.4g (ratio %.3f); C scatter %.4g, mean SE %.4g (ratio %.3f)\n",
              sd(A), mean(seA), mean(seA) / sd(A), sd(C), mean(seC), mean(seC) / sd(C));
  EXPECT_GT(mean(seA) / sd(A), 0.8);
  EXPECT_LT(mean(seA) / sd(A), 1.2);
  EXPECT_GT(mean(seC) / sd(C), 0.8);
  EXPECT_LT(mean(seC) / sd(C), 1.2);
  EXPECT_LT(std::abs(mean(A) - 0.37), 4 * sd(A) / std::sqrt(n));
  EXPECT_LT(std::abs(mean(C) - 3.3), 4 * sd(C) / std::sqrt(n));
}

TEST(SizeFit, RejectsPointsWithoutSizeRatioOrError) {
  const ParamValues rh = resolve_params(rheology_param_specs(), {}, "rheology");
  RheologyData d = size_points(0.37, 3.3, rh, 0.0, 1);
  d.points[2].size_ratio = 1.5;
  EXPECT_THROW(fit_size_term(d, rh, {}, fixed_size()), InputError);
  d = size_points(0.37, 3.3, rh, 0.0, 1);
  d.points.resize(1);
  EXPECT_THROW(fit_size_term(d, rh, {}, fixed_size()), InputError);  // 1 point, 2 parameters
}

using test::CliResult;
CliResult run_segflow_quiet(const std::string& args) { return test::run_segflow(args, test::Stderr::dropped); }

// A fresh directory per test, removed even when the test fails (was left in /tmp).
class Calibrate : public test::TempDirTest {};

// A tiny DEM set (4 x 4 x 8 d, few strains; ~4 s of CPU): 3 density runs (I = 0.09-0.29, all
// below I_c, so a_high is fixed) and 2 size runs; the fit's numbers
// are not physics here, only the chain DEM -> fit -> parameter set -> continuum is.
TEST_F(Calibrate, TinyDemSetEndToEndIsTheSetTheContinuumUses) {
  const fs::path& dir = dir_;
  const std::string prefix = (dir / "tiny").string();
  const CliResult r = run_segflow_quiet(
      "calibrate --json --quiet --name tiny --out " + prefix +
      " --set stiffness.factor=1e-4 shear.length_x=4 shear.length_z=4 shear.depth=8 shear.core_margin=2"
      " shear.settle_strain=3 intruder.fit_from_strain=2 intruder.min_fit_strain=0.5"
      " --density-set shear.strain=8 --size-set shear.strain=12 intruder.fit_from_strain=3 intruder.window_strain=8"
      " intruder.count=16 --wall-velocities 0.15,0.3,0.6 --size-ratios 0.5,1 --fix a_high=0.83 C=2.7");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_TRUE(fs::exists(prefix + ".toml"));
  ASSERT_TRUE(fs::exists(prefix + "_points.csv"));
  const ParameterSet set = load_parameter_set(prefix + ".toml", "", {}, kParameterSetKey);
  EXPECT_EQ(set.name, "tiny");
  ASSERT_EQ(set.dem.size(), 2u);
  EXPECT_EQ(set.dem[0].seeds, std::vector<long>{1});
  EXPECT_EQ(set.dem[0].runs.size(), 3u);
  EXPECT_EQ(set.dem[1].runs.size(), 2u);
  EXPECT_FALSE(set.commit.empty());
  // The continuum loads the set and uses exactly its fitted values.
  auto L = load_continuum_case(RawCase::from_file(std::string(SEGFLOW_CASES_DIR) + "/shear_cell.toml"),
                               {{"closure.parameter_set", prefix + ".toml"}});
  EXPECT_EQ(L->parameter_set.name, "tiny");
  for (const auto& p : j["fits"]["z"]["parameters"]) {
    const std::string name = p["name"];
    EXPECT_DOUBLE_EQ(L->closure_context.rheology[name], p["value"].get<double>()) << name;
  }
  for (const auto& p : j["fits"]["T"]["parameters"])
    EXPECT_DOUBLE_EQ(L->closure_context.rheology[p["name"].get<std::string>()], p["value"].get<double>());
  const double k = j["fits"]["k"]["parameters"][0]["value"].get<double>();
  const double A = j["fits"]["size"]["parameters"][0]["value"].get<double>();
  EXPECT_DOUBLE_EQ(set.closure["k"], k);
  EXPECT_DOUBLE_EQ(set.closure["A"], A);
  bool k_reported = false;
  for (const auto& s : L->parameter_set.from_set) k_reported = k_reported || s.rfind("closure.k = ", 0) == 0;
  EXPECT_TRUE(k_reported);
  // The fit-only path on the stored points reproduces the set.
  const CliResult again = run_segflow_quiet("calibrate --json --name tiny --points " + prefix + "_points.csv --out " +
                                            (dir / "again").string() + " --fix a_high=0.83 C=2.7");
  ASSERT_EQ(again.status, 0) << again.output;
  const ParameterSet set2 = load_parameter_set((dir / "again.toml").string(), "", {}, kParameterSetKey);
  for (const auto& [name, v] : set.rheology.all()) EXPECT_NEAR(set2.rheology[name], v.value, 1e-8 * std::abs(v.value));
  for (const auto& [name, v] : set.closure.all()) EXPECT_NEAR(set2.closure[name], v.value, 1e-8 * std::abs(v.value));
}

// The shipped default set is the fit of its stored DEM points (validation/fit/dem_calibration_points.csv,
// regenerated by validation/fit/run_calibration.sh), and the size term matches every stored size
// intruder within 2 SE (src/physics.md §8 D1).
TEST_F(Calibrate, ShippedDemFitSetIsTheFitOfItsStoredPoints) {
  const fs::path& dir = dir_;
  const std::string csv = std::string(SEGFLOW_SOURCE_DIR) + "/validation/fit/dem_calibration_points.csv";
  // A_I comes from the DEM baffled drum (validation/fit/size_drum.py, size_drum.json), not from
  // these points: the refit holds it there, as run_calibration.sh does.
  std::ifstream drum_file(std::string(SEGFLOW_SOURCE_DIR) + "/validation/fit/size_drum.json");
  ASSERT_TRUE(drum_file) << "validation/fit/size_drum.json";
  const auto drum = nlohmann::json::parse(drum_file);
  const ParameterSet& shipped = builtin_parameter_set("dem-fit");
  const double A_I = drum.at("A_I_shipped").get<double>();
  EXPECT_EQ(shipped.closure["A_I"], A_I);
  EXPECT_NEAR(A_I, drum.at("A_I").get<double>(), 0.5 * drum.at("A_I_se").get<double>())
      << "the shipped A_I is the drum fit's, rounded";
  char fix[64];
  std::snprintf(fix, sizeof fix, " --fix A_I=%.17g", A_I);
  const CliResult r = run_segflow_quiet("calibrate --json --name dem-fit --points " + csv + fix + " --out " +
                                        (dir / "refit").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const ParameterSet refit = load_parameter_set((dir / "refit.toml").string(), "", {}, kParameterSetKey);
  for (const auto& [name, v] : refit.rheology.all())
    EXPECT_NEAR(shipped.rheology[name], v.value, 1e-9 * std::abs(v.value)) << name;
  for (const auto& [name, v] : refit.closure.all())
    EXPECT_NEAR(shipped.closure[name], v.value, 1e-9 * std::abs(v.value)) << name;
  for (const auto& [key, se] : refit.se) EXPECT_NEAR(shipped.se.at(key), se, 1e-3 * se) << key;
  std::set<double> ratios;
  for (const auto& row : j["size_match"]) {
    ratios.insert(row["r"].get<double>());
    EXPECT_TRUE(row["within_2_se"].get<bool>()) << row.dump();
  }
  for (double r : {0.5, 0.6, 0.75, 0.9}) EXPECT_TRUE(ratios.count(r)) << "no stored size intruder at r = " << r;
}

TEST_F(Calibrate, RejectsBadInputWithExit2AndNoOutput) {
  const fs::path& dir = dir_;
  EXPECT_EQ(run_segflow_quiet("calibrate --size-ratios 0.5,1.5 --out " + (dir / "x").string()).status, 2);
  EXPECT_EQ(run_segflow_quiet("calibrate --fix zz=1 --points nonexistent.csv --out " + (dir / "x").string()).status, 2);
  EXPECT_FALSE(fs::exists(dir / "x.toml"));
}

}  // namespace
}  // namespace segflow
