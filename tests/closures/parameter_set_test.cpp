// Named closure parameter sets (src/physics.md §8 D1): the shipped `dem-fit` (default, with
// provenance) and `thesis` (the declared defaults), case selection, precedence of the case's own
// keys, what a run reports, and the rejections.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "continuum/continuum_case.hpp"
#include "core/case_paths.hpp"
#include "models/parameter_set.hpp"
#include "models/rheology_functions.hpp"

namespace segflow {
namespace {

const std::vector<ParamSpec>& specs(const std::string& model) { return ClosureRegistry::instance().get(model).params; }

double spec_default(const std::vector<ParamSpec>& s, const std::string& name) {
  for (const auto& p : s)
    if (p.name == name) return p.default_value;
  throw std::logic_error(name);
}

TEST(ParameterSet, ShippedSetsCarryProvenanceAndStandardErrors) {
  const auto names = builtin_parameter_set_names();
  ASSERT_NE(std::find(names.begin(), names.end(), "dem-fit"), names.end());
  ASSERT_NE(std::find(names.begin(), names.end(), "thesis"), names.end());
  const ParameterSet& d = builtin_parameter_set("dem-fit");
  EXPECT_EQ(d.name, "dem-fit");
  ASSERT_FALSE(d.dem.empty());
  for (const auto& src : d.dem) {
    EXPECT_FALSE(src.dem_case.empty());
    EXPECT_FALSE(src.commit.empty());
    EXPECT_FALSE(src.seeds.empty());
    EXPECT_FALSE(src.runs.empty());
  }
  // The stored DEM points the set was fitted to (validation/fit/run_calibration.sh).
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(SEGFLOW_SOURCE_DIR) / "validation/fit/dem_calibration_points.csv"));
  // Every [rheology] value is given, and each fitted one has an SE > 0.
  for (const auto& s : rheology_param_specs()) {
    ASSERT_TRUE(d.rheology.has(s.name)) << s.name;
    const std::string key = "rheology." + s.name;
    if (d.se.count(key)) EXPECT_GT(d.se.at(key), 0.0) << s.name;
    else EXPECT_TRUE(s.name == "I_c" || d.notes.count(key)) << s.name << ": neither fitted nor noted as held";
  }
  for (const char* k : {"closure.k", "closure.A", "closure.C", "rheology.z_c", "rheology.T0"}) EXPECT_GT(d.se.at(k), 0.0) << k;
  // The thesis set is the declared defaults: it gives no values of its own.
  const ParameterSet& t = builtin_parameter_set("thesis");
  EXPECT_TRUE(t.rheology.all().empty());
  EXPECT_TRUE(t.closure.all().empty());
}

TEST(ParameterSet, CaseValuesWinOverTheSet) {
  const ParameterSet& d = builtin_parameter_set("dem-fit");
  ParamValues rh, cl;
  rh.set("z_c", 5.0);
  cl.set("beta", 2.0);
  const ClosureInputs in = apply_parameter_set(d, specs("rheology-density"), rh, cl);
  EXPECT_EQ(in.rheology["z_c"], 5.0);
  EXPECT_EQ(in.rheology["a_low"], d.rheology["a_low"]);
  EXPECT_EQ(in.closure["k"], d.closure["k"]);
  EXPECT_EQ(in.closure["beta"], 2.0);
  EXPECT_FALSE(in.closure.has("A"));  // rheology-density does not declare the size constants
  ASSERT_EQ(in.choice.from_case.size(), 2u);
  EXPECT_EQ(in.choice.from_case[0], "rheology.z_c");
  EXPECT_EQ(in.choice.from_case[1], "closure.beta");
}

std::string shear_cell_text() {
  std::ifstream f(resolve_case_path("shear_cell"));
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(ParameterSet, ACaseDefaultsToDemFitAndCanChooseThesis) {
  const ParameterSet& d = builtin_parameter_set("dem-fit");
  auto L = load_continuum_case(RawCase::from_string(shear_cell_text(), "shear_cell.toml"), {});
  EXPECT_EQ(L->parameter_set.name, "dem-fit");
  for (const auto& s : rheology_param_specs()) EXPECT_EQ(L->closure_context.rheology[s.name], d.rheology[s.name]);
  EXPECT_EQ(L->parameter_set.json()["name"], "dem-fit");
  EXPECT_NE(L->parameter_set.summary_line().find("dem-fit"), std::string::npos);
  auto T = load_continuum_case(RawCase::from_string(shear_cell_text(), "shear_cell.toml"),
                               {{"closure.parameter_set", "thesis"}});
  EXPECT_EQ(T->parameter_set.name, "thesis");
  for (const auto& s : rheology_param_specs()) EXPECT_EQ(T->closure_context.rheology[s.name], s.default_value);
  EXPECT_TRUE(T->parameter_set.from_set.empty());
}

TEST(ParameterSet, AUserSetFileIsLoadedRelativeToTheCase) {
  const auto dir = std::filesystem::temp_directory_path() / ("segflow_pset_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "mine.toml") << "[parameter_set]\nname = \"mine\"\ndescription = \"test\"\n"
                                      "[rheology]\nz_c = 4.5\n[closure]\nk = 12.0\n[standard_error.closure]\nk = 1.5\n";
  std::ofstream(dir / "case.toml") << shear_cell_text();
  auto L = load_continuum_case(RawCase::from_file((dir / "case.toml").string()),
                               {{"closure.parameter_set", "mine.toml"}, {"closure.model", "rheology-density"}});
  EXPECT_EQ(L->parameter_set.name, "mine");
  EXPECT_EQ(L->closure_context.rheology["z_c"], 4.5);
  EXPECT_EQ(L->closure_context.rheology["a_low"], spec_default(rheology_param_specs(), "a_low"));
  ASSERT_EQ(L->parameter_set.from_set.size(), 2u);
  EXPECT_EQ(L->parameter_set.from_set[1], "closure.k = 12 +- 1.5");
  std::filesystem::remove_all(dir);
}

void expect_input_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one mentioning '" << needle << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ParameterSet, RejectsUnknownSetsKeysAndRanges) {
  expect_input_error(
      [] { load_continuum_case(RawCase::from_string(shear_cell_text(), "s.toml"), {{"closure.parameter_set", "dem"}}); },
      "unknown parameter set 'dem'; allowed: dem-fit, thesis");
  expect_input_error([] { load_parameter_set("nope.toml", "", {}, kParameterSetKey); }, "cannot open");
  const std::string head = "[parameter_set]\nname = \"x\"\ndescription = \"y\"\n";
  expect_input_error([&] { parse_parameter_set(head + "[rheology]\nzc = 1\n", "set.toml"); }, "set.toml:5");
  expect_input_error([&] { parse_parameter_set(head + "[rheology]\nz_c = 99\n", "set.toml"); }, "outside the declared range");
  expect_input_error([&] { parse_parameter_set(head + "[closure]\nfoo = 1\n", "set.toml"); }, "no closure declares");
  expect_input_error([&] { parse_parameter_set("[rheology]\nz_c = 1\n", "set.toml"); }, "[parameter_set]");
  expect_input_error([&] { parse_parameter_set(head + "[standard_error.closure]\nk = 1\n", "set.toml"); },
                     "does not give");
}

TEST(ParameterSet, DescribeShowsBothSets) {
  const std::string s = describe_parameter_sets(specs("rheology"), true);
  EXPECT_NE(s.find("dem-fit (default)"), std::string::npos);
  EXPECT_NE(s.find("thesis"), std::string::npos);
  EXPECT_NE(s.find("rheology.z_c"), std::string::npos);
  EXPECT_NE(s.find("closure.k"), std::string::npos);
  EXPECT_NE(s.find("commit"), std::string::npos);
}

}  // namespace
}  // namespace segflow
