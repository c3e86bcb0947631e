// The poured fill of the DEM drum (tumbler.filling = "poured", src/dem/scenes/tumbler/build.cpp):
// the loose filling lattice holds at most 192 particles in an R = 6 d, 3 d slice drum (the
// lattice run refuses more and points to the poured fill); poured, 260 particles go in (two
// batches) and the settled bed fills more of the drum than the full lattice does. Up to the
// lattice's capacity the poured fill is the lattice fill (one batch, nothing settled before the
// run): the same run to the last digit.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "scene_runner.hpp"

using segflow::test::run_scene;

namespace {
std::vector<std::string> drum(const std::string& filling, long n) {
  return {"species2.rho=2500", "stiffness.factor=1e-5", "tumbler.radius=6", "tumbler.depth=3",
          "tumbler.particles=" + std::to_string(n), "tumbler.rpm=22", "tumbler.box_size=2", "tumbler.revolutions=0.02",
          "tumbler.samples_per_revolution=10", "tumbler.settle_time=0.3", "dem.dt=5e-5", "tumbler.random_mixing_samples=2",
          "tumbler.filling=\"" + filling + "\""};
}
}  // namespace

TEST(TumblerPoured, HoldsMoreThanTheLatticeAndEqualsItBelowItsCapacity) {
  try {
    run_scene("tumbler_dem.toml", drum("lattice", 260));
    ADD_FAILURE() << "the lattice took 260 particles";
  } catch (const segflow::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poured"), std::string::npos) << e.what();
  }
  const auto full = run_scene("tumbler_dem.toml", drum("lattice", 192));
  const auto poured = run_scene("tumbler_dem.toml", drum("poured", 260));
  EXPECT_EQ(poured.at("particles").get<long>(), 260);
  // 260/192 of the solid at a similar packing: the fill rises by ~1.35x (fill is area, so by the
  // solid volume over phi_bed); asserted as 1.25x, far above the packing's spread (0.54-0.64).
  EXPECT_GT(poured.at("fill").get<double>(), 1.25 * full.at("fill").get<double>());
  EXPECT_LT(poured.at("fill").get<double>(), 0.99);
  const auto same = run_scene("tumbler_dem.toml", drum("poured", 192));
  EXPECT_EQ(same.at("IS_final").get<double>(), full.at("IS_final").get<double>());
  EXPECT_EQ(same.at("fill").get<double>(), full.at("fill").get<double>());
}
