// The resolved case stored with every output (HDF5 attribute and JSON `case_resolved_toml`) must
// reload and reproduce the run. It did not: it stated the thesis' declared constants for the keys
// that the default parameter set (dem-fit) supplies, and `species1.shape_method` for spheres, so a
// reload was refused or ran other physics (IS 0.429 instead of 0.389 on the main job).
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/cli_run.hpp"
#include "core/case.hpp"

namespace segflow::test {
namespace {

class ResolvedReload : public TempDirTest {
 protected:
  nlohmann::json run(const std::string& case_arg, const std::string& out, const std::string& coarse) {
    const CliResult r = run_segflow("--case " + case_arg + " --json --quiet --no-plots --out " + out + " --set " + coarse, dir_);
    EXPECT_EQ(r.status, 0) << r.output;
    const auto brace = r.output.find('{');  // warnings may precede the JSON object
    return nlohmann::json::parse(r.output.substr(brace == std::string::npos ? 0 : brace));
  }
  void expect_reload_reproduces(const std::string& name, const std::string& coarse) {
    const nlohmann::json first = run(name, "a.h5", coarse);
    std::ofstream(dir_ / "resolved.toml") << first.at("case_resolved_toml").get<std::string>();
    const nlohmann::json again = run("resolved.toml", "b.h5", coarse);
    for (const char* k : {"IS_steady", "t_steady", "mass_error", "c_min", "c_max"})
      EXPECT_EQ(first.at(k).get<double>(), again.at(k).get<double>()) << name << ": " << k;
    EXPECT_EQ(first.at("case_resolved_toml"), again.at("case_resolved_toml")) << name;
  }
};

TEST_F(ResolvedReload, TumblerMainJobIsReproducedBitForBit) { expect_reload_reproduces("tumbler", "numerics.cells_across=14"); }
TEST_F(ResolvedReload, ShearCellIsReproducedBitForBit) { expect_reload_reproduces("shear_cell", "numerics.cells=40"); }

TEST(RestateDefault, ReplacesOnlyDefaultedRealKeys) {
  Schema s;
  s.add(real_key("closure.k", "-", 6.0, 0.0, 100.0, "k"));
  s.add(real_key("closure.A", "-", 1.0, 0.0, 100.0, "A"));
  Case c = Case::resolve(RawCase::from_string("[closure]\nA = 2\n", "t.toml"), s);
  c.restate_default("closure.k", 40.0);  // defaulted: the value the run used is stated
  c.restate_default("closure.A", 9.0);   // given by the user: untouched
  c.restate_default("closure.none", 1.0);  // unknown: ignored
  EXPECT_DOUBLE_EQ(c.real("closure.k"), 40.0);
  EXPECT_DOUBLE_EQ(c.real("closure.A"), 2.0);
  EXPECT_FALSE(c.given("closure.k"));
  EXPECT_NE(c.to_toml().find("k = 40"), std::string::npos) << c.to_toml();
}

}  // namespace
}  // namespace segflow::test
