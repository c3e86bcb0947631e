// The balanced-depth layer exchange (continuum/layer_exchange.hpp, validation/matrix/NOTES.md
// Session 9) through a whole case, at the matrix's lowest fill (s50_r17_f20, fill 0.20), where the
// mass-consistent exchange is refused: it runs, conserves mass, says which exchange it used, and its
// layer stays inside the drum (the thin layer's regime check flags the part outside the wall).
#include <gtest/gtest.h>

#include <string>

#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"

using namespace segflow;

namespace {
std::string source(const std::string& rel) { return std::string(SEGFLOW_SOURCE_DIR) + "/" + rel; }

bool flags_layer_outside_wall(const std::vector<std::string>& w) {
  for (const auto& s : w)
    if (s.find("outside the drum wall") != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(BalancedDepthCase, RunsAtLowFillWhereMassConsistentIsRefused) {
  const auto raw = [] { return RawCase::from_file(source("cases/matrix_s50_r17_f20.toml")); };
  EXPECT_ANY_THROW(load_continuum_case(raw(), {parse_override("flow.layer_exchange=mass-consistent")}));
  auto thin = load_continuum_case(raw(), {parse_override("flow.layer_exchange=thin-layer"), parse_override("numerics.cells_across=8")});
  EXPECT_TRUE(flags_layer_outside_wall(thin->problem->warnings()));
  auto L = load_continuum_case(raw(), {parse_override("flow.layer_exchange=balanced-depth"), parse_override("numerics.cells_across=8")});
  EXPECT_EQ(L->problem->regime().at("layer_exchange").get<std::string>(), "balanced-depth");
  EXPECT_FALSE(flags_layer_outside_wall(L->problem->warnings()));
  const auto r = run_continuum(*L->problem, L->numerics);
  ASSERT_TRUE(r.newton.converged) << r.newton.message;
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_GT(r.IS_steady, 0.0);
}
