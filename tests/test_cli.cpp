// The command line end to end: exit codes, error positions, no output on bad input, JSON keys.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <hdf5.h>

#include "tests/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

using segflow::test::CliResult;
using segflow::test::run_segflow;

class Cli : public segflow::test::TempDirTest {
 protected:
  bool dir_is_empty_except(const std::string& keep) const {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != keep) return false;
    return true;
  }
};

const char* kGood = R"([geometry]
kind = "shear_cell"
height = 0.135
[closure]
model = "constant"
w_s = 1e-3
[numerics]
cells = 50
)";

}  // namespace

TEST_F(Cli, BadInputExitsTwoWithPositionAndWritesNothing) {
  struct Bad {
    std::string append, expect;
  };
  const std::vector<Bad> cases = {
      {"[flow]\nshearrate = 3\n", "bad.toml:10:1"},              // unknown key
      {"[species1]\nd = -0.003\n", "bad.toml:10:1"},             // negative diameter
      {"[flow]\npressure = \"high\"\n", "bad.toml:10:1"},        // wrong type
      {"[mixture]\nc0 = 1.5\n", "bad.toml:10:1"},                // c0 > 1
  };
  for (const auto& b : cases) {
    write("bad.toml", std::string(kGood) + b.append);
    const CliResult r = run_segflow("--case bad.toml --out out.h5", dir_);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(b.expect), std::string::npos) << r.output;
    EXPECT_TRUE(dir_is_empty_except("bad.toml")) << b.append;
  }
  write("bad.toml", kGood);
  const CliResult m = run_segflow("--case bad.toml --model nosuch --out out.h5", dir_);  // unknown model name
  EXPECT_EQ(m.status, 2) << m.output;
  EXPECT_NE(m.output.find("one of"), std::string::npos) << m.output;
  EXPECT_NE(m.output.find("constant"), std::string::npos) << m.output;
  EXPECT_TRUE(dir_is_empty_except("bad.toml"));
  EXPECT_EQ(run_segflow("check bad.toml --set flow.pressure=-3", dir_).status, 2);
  EXPECT_EQ(run_segflow("--case no_such_case", dir_).status, 2);
  EXPECT_EQ(run_segflow("--no-such-flag", dir_).status, 2);
}

TEST_F(Cli, JsonSummaryHasTheStableKeysAndOutputExists) {
  write("good.toml", kGood);
  const CliResult r = run_segflow("--case good.toml --out res.h5 --json", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* k : {"IS_steady", "IS_steady_normalized", "t_steady", "mass_error", "c_min", "c_max", "solver",
                        "wall_s", "warnings"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"steps", "rhs_evals", "jac_evals", "nonlinear_iters", "error_test_fails"})
    EXPECT_TRUE(j["solver"].contains(k)) << k;
  EXPECT_GT(j["solver"]["steps"].get<long>(), 0);
  EXPECT_LT(j["mass_error"].get<double>(), 1e-12);
  EXPECT_TRUE(fs::exists(dir_ / "res.h5"));
  // The HDF5 file holds the stable datasets and the provenance attributes.
  const hid_t f = H5Fopen((dir_ / "res.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* d : {"/mesh/y", "/final/c", "/series/t", "/series/IS"}) EXPECT_GT(H5Lexists(f, d, H5P_DEFAULT), 0) << d;
  for (const char* a : {"segflow_version", "case_resolved_toml", "IS_steady"}) EXPECT_GT(H5Aexists(f, a), 0) << a;
  const hid_t d = H5Dopen2(f, "/final/c", H5P_DEFAULT);
  const hid_t sp = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(sp, &n, nullptr);
  EXPECT_EQ(n, 50u);  // numerics.cells
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  // No temporary files are left next to the output.
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos);
}

TEST_F(Cli, NamedCasesResolveAndHelpWorks) {
  const CliResult r = run_segflow("check shear_cell", dir_);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(run_segflow("--help", dir_).status, 0);
  EXPECT_EQ(run_segflow("describe constant", dir_).status, 0);
  const CliResult l = run_segflow("list models", dir_);
  EXPECT_EQ(l.status, 0);
  EXPECT_NE(l.output.find("constant"), std::string::npos);
  EXPECT_EQ(run_segflow("describe nosuchmodel", dir_).status, 2);
}

TEST_F(Cli, NumericalFailureExitsThreeWithFlagAndStatistics) {
  write("good.toml", kGood);
  const CliResult r = run_segflow("--case good.toml --out res.h5 --set numerics.max_steps=10 --set numerics.t_end=1e6", dir_);
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("steps"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "res.h5"));
}

TEST_F(Cli, TumblerMainJobHasTheShearCellKeysAndWritesItsFiles) {
  // `segflow --case tumbler --model rheology`: the user's main job, through the installed front end.
  const CliResult r = run_segflow("--case tumbler --model rheology --out drum.h5 --json", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  write("good.toml", kGood);
  const CliResult s = run_segflow("--case good.toml --out cell.h5 --json", dir_);
  ASSERT_EQ(s.status, 0) << s.output;
  const auto js = nlohmann::json::parse(s.output);
  for (const auto& [k, v] : js.items()) EXPECT_TRUE(j.contains(k)) << "shear-cell key missing in the tumbler: " << k;
  for (const auto& [k, v] : j.items()) EXPECT_TRUE(js.contains(k)) << "tumbler-only key: " << k;
  EXPECT_NE(j["path"].get<std::string>().find("KINSOL"), std::string::npos) << j["path"];
  EXPECT_TRUE(j["newton"]["converged"].get<bool>());
  const double IS = j["IS_steady"].get<double>();
  EXPECT_GT(IS, 0.2);  // glass/steel at density ratio 3.16 segregates strongly
  EXPECT_LT(IS, 0.5);  // IS <= sqrt(C(1-C)) = 0.5 at c0 = 0.5
  EXPECT_LT(j["mass_error"].get<double>(), 1e-12);
  EXPECT_GE(j["c_min"].get<double>(), -1e-12);  // bounds to round-off (bound_repair.hpp tolerance 1e-13)
  EXPECT_LE(j["c_max"].get<double>(), 1.0 + 1e-12);
  EXPECT_GT(j["regime"]["Froude"].get<double>(), 1e-2);  // the thesis drum sits at the rolling edge ...
  bool froude_warned = false;  // ... and says so
  for (const auto& w : j["warnings"]) froude_warned |= w.get<std::string>().find("Froude") != std::string::npos;
  EXPECT_TRUE(froude_warned);
  for (const char* f : {"drum.h5", "drum.xdmf", "drum_concentration.png", "drum_IS.png"}) {
    ASSERT_TRUE(fs::exists(dir_ / f)) << f;
    EXPECT_GT(fs::file_size(dir_ / f), 100u) << f;
  }
  std::ifstream png(dir_ / "drum_concentration.png", std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  const hid_t f = H5Fopen((dir_ / "drum.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const char* d : {"/layer/c", "/bed/mean_concentration", "/boxes/area", "/series/t", "/series/IS"})
    EXPECT_GT(H5Lexists(f, d, H5P_DEFAULT), 0) << d;
  for (const char* a : {"segflow_version", "case_resolved_toml", "IS_steady", "path"}) EXPECT_GT(H5Aexists(f, a), 0) << a;
  H5Fclose(f);
  // The readable summary names the regime and the closure terms.
  const CliResult t = run_segflow("--case tumbler --model rheology --out drum2.h5 --no-plots --quiet", dir_);
  ASSERT_EQ(t.status, 0) << t.output;
  for (const char* k : {"steady IS", "IS within 1 %", "I in [", "Fr = ", "closure terms", "density: Eq. 4-9", "newton"})
    EXPECT_NE(t.output.find(k), std::string::npos) << k << "\n" << t.output;
}

TEST_F(Cli, CheckValidatesContinuumAndDemCases) {
  // Every shipped case passes `segflow check`, DEM cases included (they have a [scene] table);
  // a bad DEM key exits 2 and names the key and the valid tables.
  for (const char* name : {"shear_cell", "tumbler", "tumbler_dem_match", "tumbler_dem", "shear_cell_dem", "impact"}) {
    const auto r = run_segflow(std::string("check ") + name, dir_);
    EXPECT_EQ(r.status, 0) << name << ": " << r.output;
    EXPECT_NE(r.output.find("ok: "), std::string::npos) << name;
  }
  EXPECT_NE(run_segflow("check tumbler_dem", dir_).output.find("DEM scene tumbler"), std::string::npos);
  const auto bad = run_segflow("check tumbler_dem --set drum.rpm=3", dir_);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("'drum.rpm'"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("[tumbler]"), std::string::npos) << bad.output;
  EXPECT_EQ(run_segflow("check tumbler_dem --model rheology", dir_).status, 2);
}

TEST_F(Cli, UnsettledTSteadyIsReportedAsALowerBoundInEveryOutput) {
  // Thesis set at density ratio 5: IS(t) on the t_steady grid keeps a ripple about as large as the
  // 1 % band (validation/tumbler/NOTES.md, session 9), so t_steady is only bounded below. The bound
  // reaches the JSON, the HDF5 and the printed summary; the steady IS itself is exact.
  const std::string sets = "--case tumbler --set closure.parameter_set=thesis --set species1.rho=1580";
  const CliResult r = run_segflow(sets + " --out b.h5 --json", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_TRUE(j["newton"]["converged"].get<bool>());
  ASSERT_TRUE(j["t_steady"].is_null()) << j["t_steady"];
  ASSERT_TRUE(j.contains("t_steady_lower_bound"));
  const double bound = j["t_steady_lower_bound"].get<double>();
  EXPECT_GT(bound, 10.0);  // several revolutions (T = 5 s) were integrated before giving up
  bool warned = false;
  for (const auto& w : j["warnings"]) warned |= w.get<std::string>().find("a lower bound") != std::string::npos;
  EXPECT_TRUE(warned);
  const hid_t f = H5Fopen((dir_ / "b.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  double h5_bound = 0.0;
  const hid_t a = H5Aopen(f, "t_steady_lower_bound_s", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  H5Aread(a, H5T_NATIVE_DOUBLE, &h5_bound);
  H5Aclose(a);
  H5Fclose(f);
  EXPECT_EQ(h5_bound, bound);
  const CliResult t = run_segflow(sets + " --out b2.h5 --no-plots --quiet", dir_);
  ASSERT_EQ(t.status, 0) << t.output;
  EXPECT_NE(t.output.find("IS within 1 %        not by t = "), std::string::npos) << t.output;
  // The default drum settles: no bound is written.
  const CliResult m = run_segflow("--case tumbler --out m.h5 --json", dir_);
  ASSERT_EQ(m.status, 0) << m.output;
  const auto jm = nlohmann::json::parse(m.output);
  EXPECT_FALSE(jm["t_steady"].is_null());
  EXPECT_FALSE(jm.contains("t_steady_lower_bound"));
}
