// The free-fall check (continuum/regime_checks.hpp): V_s = |w_s|/sqrt(g_n d_large) > 1 warns, and
// for the thesis' size term the warning points to the DEM-fitted parameter set.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum/regime_checks.hpp"

namespace segflow {
namespace {

TEST(FreeFallWarning, SilentUpToOneGrainOfFreeFall) {
  const double g = 9.81, d = 6e-3, v1 = std::sqrt(g * d);  // V_s = 1 exactly
  EXPECT_TRUE(free_fall_warning({0.1 * v1, -v1}, g, d, {"density: Eq. 4-9"}).empty());
  const std::string w = free_fall_warning({0.0, -2.0 * v1}, g, d, {"density: Eq. 4-9"});
  EXPECT_NE(w.find("V_s = |w_s|/sqrt(g_n d_large) = 2 > 1"), std::string::npos) << w;
  EXPECT_EQ(w.find("dem-fit"), std::string::npos) << w;  // the hint is for the size term only
}

TEST(FreeFallWarning, SizeTermOfTheThesisPointsToTheDemFittedSet) {
  const double g = 9.81, d = 6e-3;
  const std::string w = free_fall_warning({5.29}, g, d, {"size: Eq. 6-9, because the sizes differ: A = 2.6"});
  EXPECT_NE(w.find("V_s = |w_s|/sqrt(g_n d_large) = 21.8"), std::string::npos) << w;
  EXPECT_NE(w.find("closure.parameter_set = \"dem-fit\""), std::string::npos) << w;
}

}  // namespace
}  // namespace segflow
