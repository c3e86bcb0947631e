// Issue 11.7: switching a model with --set on a shipped case dropped nothing, so the file's keys
// for the old model became unknown keys (exit 2). They are now dropped, with a warning naming
// each and its position; keys the user sets on the command line are still checked.
#include <string>

#include "tests/cli_run.hpp"
#include "core/case.hpp"

namespace segflow {
namespace {

Schema diffusion_schema(const std::string& model) {
  Schema s;
  s.add(string_key("diffusion.model", std::string("savage"), {"savage", "constant"}, "model"));
  if (model == "savage") s.add(real_key("diffusion.k_D", "-", 0.042, 0.0, 10.0, "k_D"));
  else s.add(real_key("diffusion.D", "m^2/s", 1e-6, 0.0, 1.0, "D"));
  s.add(real_key("flow.rpm", "1/min", 12.0, 0.0, 100.0, "rpm"));
  return s;
}

const char* kFile = "[flow]\nrpm = 6\n[diffusion]\nmodel = \"savage\"\nk_D = 0.05\n[diffusion.extra]\nq = 1\n";

TEST(ModelSwitch, FileKeysOfTheReplacedModelAreDroppedWithAWarning) {
  RawCase raw = RawCase::from_string(kFile, "t.toml");
  raw.apply({{"diffusion.model", "constant"}});
  const Case c = Case::resolve(raw, diffusion_schema("constant"));
  EXPECT_DOUBLE_EQ(c.real("diffusion.D"), 1e-6);
  EXPECT_DOUBLE_EQ(c.real("flow.rpm"), 6.0);
  ASSERT_EQ(c.warnings().size(), 1u);
  const std::string& w = c.warnings()[0];
  EXPECT_NE(w.find("diffusion.k_D (t.toml:5:1)"), std::string::npos) << w;
  EXPECT_NE(w.find("[diffusion.extra] (t.toml:6:"), std::string::npos) << w;
  EXPECT_NE(w.find("\"savage\""), std::string::npos) << w;
}

TEST(ModelSwitch, UnknownKeysAreStillErrorsOtherwise) {
  // Same model: nothing is dropped, the unknown table is reported.
  RawCase same = RawCase::from_string(kFile, "t.toml");
  same.apply({{"diffusion.model", "savage"}});
  EXPECT_THROW(Case::resolve(same, diffusion_schema("savage")), InputError);
  // A key of the old model given on the command line is the user's own mistake.
  RawCase cli = RawCase::from_string("[diffusion]\nmodel = \"savage\"\n", "t.toml");
  cli.apply({{"diffusion.model", "constant"}, {"diffusion.k_D", "0.1"}});
  EXPECT_THROW(Case::resolve(cli, diffusion_schema("constant")), InputError);
  // Keys outside the selector's table are not touched.
  RawCase other = RawCase::from_string("[flow]\nrpm = 6\nbogus = 1\n[diffusion]\nmodel = \"savage\"\n", "t.toml");
  other.apply({{"diffusion.model", "constant"}});
  EXPECT_THROW(Case::resolve(other, diffusion_schema("constant")), InputError);
}

class ModelSwitchCli : public test::TempDirTest {};

TEST_F(ModelSwitchCli, ShippedTumblerTakesConstantDiffusionFromTheCommandLine) {
  const auto r = test::run_segflow("check tumbler --set diffusion.model=constant --set diffusion.D=1e-7", dir_);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warning: --set diffusion.model=\"constant\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("diffusion.k_D (" SEGFLOW_SOURCE_CASES "/tumbler.toml:"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace segflow
