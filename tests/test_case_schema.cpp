// Case-file schema: unknown keys, types, ranges and positions of errors.
#include <gtest/gtest.h>

#include "continuum/continuum_case.hpp"
#include "continuum/geometry_registry.hpp"
#include "core/case.hpp"

using namespace segflow;

namespace {
const char* kBase = R"(
[geometry]
kind = "shear_cell"
height = 0.135
[closure]
model = "constant"
w_s = 1e-3
)";

std::string error_of(const std::string& text, std::vector<Override> o = {}) {
  try {
    load_continuum_case(RawCase::from_string(text, "case.toml"), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CaseSchema, ValidCaseResolvesDefaults) {
  auto L = load_continuum_case(RawCase::from_string(kBase, "case.toml"), {});
  EXPECT_DOUBLE_EQ(L->resolved.real("geometry.height"), 0.135);
  EXPECT_DOUBLE_EQ(L->resolved.real("flow.pressure"), 78.0);  // default
  EXPECT_EQ(L->resolved.integer("numerics.cells"), 100);
  EXPECT_TRUE(L->resolved.given("geometry.height"));
  EXPECT_FALSE(L->resolved.given("flow.pressure"));
  // The resolved case round-trips through TOML with every key present.
  const std::string toml = L->resolved.to_toml();
  EXPECT_NE(toml.find("pressure = 78"), std::string::npos);
  EXPECT_NE(toml.find("k_D = 0.042"), std::string::npos);
}

TEST(CaseSchema, UnknownKeyListsAllowedKeysWithPosition) {
  const std::string e = error_of(std::string(kBase) + "[flow]\nshear_rat = 3\n");
  EXPECT_NE(e.find("case.toml:9:1"), std::string::npos) << e;
  EXPECT_NE(e.find("flow.shear_rat"), std::string::npos) << e;
  EXPECT_NE(e.find("shear_rate"), std::string::npos) << e;  // the allowed list
}

TEST(CaseSchema, WrongTypeNamesExpectation) {
  const std::string e = error_of(std::string(kBase) + "[flow]\npressure = \"high\"\n");
  EXPECT_NE(e.find("case.toml:9:1"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
}

TEST(CaseSchema, NegativeDiameterRejectedWithRange) {
  const std::string e = error_of(std::string(kBase) + "[species1]\nd = -0.003\n");
  EXPECT_NE(e.find("species1.d"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, 1]"), std::string::npos) << e;
  EXPECT_NE(e.find("case.toml:9:1"), std::string::npos) << e;
}

TEST(CaseSchema, UnknownModelListsValidNames) {
  const std::string e = error_of(kBase, {{"closure.model", "nosuch"}});
  EXPECT_NE(e.find("nosuch"), std::string::npos) << e;
  EXPECT_NE(e.find("constant"), std::string::npos) << e;
}

TEST(CaseSchema, ModelParameterOfAnotherModelIsRejected) {
  const std::string e = error_of(std::string(kBase) + "[diffusion]\nmodel = \"savage\"\nD = 1e-6\n");
  EXPECT_NE(e.find("diffusion.D"), std::string::npos) << e;
  EXPECT_NE(e.find("k_D"), std::string::npos) << e;
}

TEST(CaseSchema, ConcentrationAboveOneRejected) {
  const std::string e = error_of(std::string(kBase) + "[mixture]\nc0 = 1.5\n");
  EXPECT_NE(e.find("mixture.c0"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 1]"), std::string::npos) << e;
}

TEST(CaseSchema, OverridesAreValidatedLikeTheFile) {
  auto L = load_continuum_case(RawCase::from_string(kBase, "case.toml"), {{"flow.pressure", "156"}});
  EXPECT_DOUBLE_EQ(L->resolved.real("flow.pressure"), 156.0);
  const std::string e = error_of(kBase, {{"flow.pressure", "-1"}});
  EXPECT_NE(e.find("command line"), std::string::npos) << e;
  EXPECT_NE(e.find("flow.pressure"), std::string::npos) << e;
}

TEST(CaseSchema, SyntaxErrorHasLineAndColumn) {
  const std::string e = error_of("[geometry]\nkind = = 3\n");
  EXPECT_NE(e.find("case.toml:2:"), std::string::npos) << e;
}

TEST(CaseSchema, EveryKeyOfEveryGeometryAndModelIsDocumented) {
  // The generated reference (`segflow describe-case`) is only useful if no key is bare.
  int keys = 0;
  for (const auto& g : GeometryRegistry::instance().names())
    for (const auto& m : ClosureRegistry::instance().names())
      for (const auto& d : DiffusionRegistry::instance().names()) {
        const Schema schema = continuum_schema(g, m, d);  // keys() refers into it (ASan: use after scope)
        for (const auto& k : schema.keys()) {
          ++keys;
          EXPECT_FALSE(k.doc.empty()) << k.path;
          if (k.type == KeyType::Real) EXPECT_FALSE(k.unit.empty()) << k.path << " has no unit";
        }
      }
  EXPECT_GT(keys, 0);
}
