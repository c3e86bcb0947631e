// `segflow closure` and `segflow describe` end to end: output formats, warnings, exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli_run.hpp"

namespace {

using segflow::test::CliResult;

// stdout only: the tests parse it as JSON or CSV while segflow may warn on stderr.
CliResult run(const std::string& args) { return segflow::test::run_segflow(args, segflow::test::Stderr::dropped); }

bool contains(const std::string& s, const std::string& needle) { return s.find(needle) != std::string::npos; }

TEST(ClosureCli, JsonMasterCurveWithoutCase) {
  const CliResult r = run(
      "closure rheology-density --I 0.1:1.3:13 --json --set closure.parameter_set=thesis rheology.z_c=2 rheology.I_c=0.5 "
      "rheology.a_high=1");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["model"], "rheology-density");
  EXPECT_EQ(j["pressure_Pa"], 78.0);
  EXPECT_EQ(j["mixture"]["species1"]["name"], "acetate");
  ASSERT_EQ(j["points"].size(), 13u);
  EXPECT_TRUE(j["warnings"].empty());
  for (const auto& p : j["points"]) {
    // Above I_c the dimensionless velocity is flat at (rho - 1)/(6 sqrt(rho)) = 0.1245441196.
    if (p["I"].get<double>() >= 0.5) {
      EXPECT_NEAR(p["w_s_over_sqrt_gd"].get<double>(), 0.1245441196, 1e-9);
    }
    for (const char* key : {"shear_rate_1_per_s", "pressure_Pa", "phi", "z", "T_bar", "w_s_m_per_s"})
      EXPECT_TRUE(p.contains(key)) << key;
  }
}

TEST(ClosureCli, FamilyReportsTermsAndWarnings) {
  const CliResult r = run("closure rheology --set species2.d=0.0045 --I 0.05:0.5:2 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["terms"].size(), 3u);
  EXPECT_TRUE(contains(j["terms"][0].get<std::string>(), "density"));
  EXPECT_TRUE(contains(j["terms"][1].get<std::string>(), "size"));
  EXPECT_FALSE(j["points"][0]["warnings"].empty());  // I = 0.05 is outside [0.1, 1.4]
  EXPECT_TRUE(j["points"][1]["warnings"].empty());
}

TEST(ClosureCli, CsvAndTextFormats) {
  const CliResult csv = run("closure size-log --set species2.d=0.0045 --I 0.2:0.8:4 --csv");
  ASSERT_EQ(csv.status, 0);
  std::istringstream in(csv.output);
  std::string line;
  int rows = 0;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "I,gamma_dot_1/s,P_Pa,phi,z,T_bar,w_s_m/s,w_s/sqrt(g*d)");
      header = true;
      continue;
    }
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 7) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  // --omega adds the forcing-frequency columns.
  const CliResult with_omega = run("closure size-log --set species2.d=0.0045 --I 0.2:0.8:4 --csv --omega 1.2");
  ASSERT_EQ(with_omega.status, 0);
  EXPECT_TRUE(contains(with_omega.output, "w_s/sqrt(g*d),f_Hz,f_crit_Hz,f/f_crit\n"));
  // 2 mm wet grains at 17 Pa: F_c/F_z = 0.288 / (10 * 0.002 * 17) = 0.85 > 0.2 is warned.
  const CliResult text = run(
      "closure rheology-wet --set liquid.surface_tension=0.072 species1.d=0.002 species2.d=0.002 --pressure 17 "
      "--I 0.5:0.5:1");
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_TRUE(contains(text.output, "warning: rheology-wet: F_c/F_z > 0.2")) << text.output;
  EXPECT_TRUE(contains(text.output, "Bo_g"));
}

TEST(ClosureCli, WithACase) {
  // A shear-cell case of its own (9 mm acetate/glass, constant w_s = 1e-3 m/s at 78 Pa).
  const auto path = std::filesystem::temp_directory_path() / ("segflow_closure_cli_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << "[geometry]\nkind = \"shear_cell\"\n[flow]\npressure = 78.0\n"
                         "[species1]\nd = 0.009\nrho = 1300.0\n[species2]\nd = 0.009\nrho = 2700.0\n"
                         "[closure]\nmodel = \"constant\"\nw_s = 1e-3\n"
                         "[rheology]\nz_c = 2.0\nI_c = 0.5\na_high = 1.0\n";
  const std::string case_arg = " --case '" + path.string() + "'";
  const CliResult r = run("closure constant" + case_arg + " --I 0.2:0.4:2 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["pressure_Pa"], 78.0);
  EXPECT_EQ(j["points"][1]["w_s_m_per_s"], 1e-3);
  // Another closure on the case's mixture and pressure; the case's closure.w_s belongs to
  // `constant` and is not passed on. beta = 2 halves 0.1245441196 (thesis k = 6).
  const CliResult other = run("closure rheology-density" + case_arg +
                                  " --set closure.parameter_set=thesis closure.beta=2 --I 1:1:1 --json");
  ASSERT_EQ(other.status, 0) << other.output;
  const auto k = nlohmann::json::parse(other.output);
  EXPECT_EQ(k["pressure_Pa"], 78.0);
  EXPECT_NEAR(k["points"][0]["w_s_over_sqrt_gd"].get<double>(), 0.1245441196 / 2, 1e-9);
  EXPECT_EQ(k["parameter_set"]["name"], "thesis");
  // By default the case's set is dem-fit, and MODEL takes its k from it.
  const CliResult dflt = run("closure rheology-density" + case_arg + " --I 1:1:1 --json");
  const auto kd = nlohmann::json::parse(dflt.output);
  EXPECT_EQ(kd["parameter_set"]["name"], "dem-fit");
  EXPECT_NE(kd["parameter_set"]["from_set"].dump().find("closure.k = "), std::string::npos);
  EXPECT_EQ(run("closure rheology-density" + case_arg + " --set closure.w_s=1 --I 1:1:1").status, 2);
  // The case's pressure is used unless --pressure is given.
  const CliResult p = run("closure constant" + case_arg + " --set flow.pressure=156 --I 1:1:1 --json");
  EXPECT_EQ(nlohmann::json::parse(p.output)["pressure_Pa"], 156.0);
  std::filesystem::remove(path);
}

TEST(ClosureCli, BadInputExitsTwoWithNothingOnStdout) {
  for (const char* args : {"closure no-such-model --I 0.1:1:3", "closure rheology-density --I 0.1:1",
                           "closure rheology-density --I 0.1:1:3 --set closure.beta=-1",
                           "closure rheology-density --I 0.1:1:3 --set closure.no_such=1",
                           "closure rheology-density --I 0.1:1:3 --csv --json",
                           "closure rheology-density --I 0.1:1:3 --set species1.rho=3000"}) {
    const CliResult r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_TRUE(r.output.empty()) << args << ": " << r.output;
  }
}

TEST(ClosureCli, DescribeShowsEquationAndParameters) {
  const CliResult r = run("describe rheology-wet");
  ASSERT_EQ(r.status, 0);
  for (const char* needle : {"Eq. 7-1, 7-9, 7-10", "z_adj", "beta_wet", "alpha", "F_c/F_z < 0.2"})
    EXPECT_TRUE(contains(r.output, needle)) << needle;
}

}  // namespace
