// The DEM shear cell (issue 6): constant pressure reaches the set pressure, mu_eff and phi follow
// I, heavy intruders sink and light ones rise, CV at the CP state gives the same I.
// Small soft systems (stiffness.factor 1e-4: E = 0.2 MPa, overlaps ~1 % of d at 117 Pa) keep each
// run to seconds; every tolerance is either the requirement's or the run's own standard error.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>

#include "scene_runner.hpp"

using segflow::test::run_scene;

namespace {

std::vector<std::string> small_cell(std::vector<std::string> more) {
  std::vector<std::string> s = {"stiffness.factor=1e-4", "shear.length_x=6", "shear.length_z=5", "shear.depth=12",
                                "shear.core_margin=3", "shear.sample_strain=0.05", "intruder.count=0"};
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

double num(const nlohmann::json& j, const char* k) { return j.at(k).get<double>(); }

}  // namespace

// Constant pressure: the normal stress measured inside the core (method of planes, independent of
// the lid's applied force) settles to P. No intruders, so nothing else loads the bed. Then a
// constant-volume run at the CP run's mean gap reproduces its state: the same I within the two
// runs' combined uncertainty (2 sigma).
TEST(ShearCellDem, ConstantPressureSettlesAndConstantVolumeAtItsGapMatches) {
  const double d = 0.009;
  const auto cp = run_scene("shear_cell_dem.toml",
                            small_cell({"shear.wall_velocity=1.0", "shear.strain=30", "shear.settle_strain=6"}));
  const double P = num(cp, "pressure_core"), se = num(cp, "pressure_core_se"), Pset = num(cp, "pressure_set");
  // The 2 % requirement is only meaningful if the measurement resolves it.
  EXPECT_LT(se, 0.01 * Pset);
  EXPECT_NEAR(P, Pset, 0.02 * Pset);
  // The bottom wall carries the same load (modified gravity, no intruders): within 3 of its SEs.
  EXPECT_NEAR(num(cp, "pressure_bottom"), Pset, 3.0 * num(cp, "pressure_bottom_se"));

  const double gap_d = num(cp, "gap") / d;
  const auto cv = run_scene("shear_cell_dem.toml",
                            small_cell({"shear.boundary=\"volume\"", "shear.cv_depth=" + std::to_string(gap_d),
                                        "shear.wall_velocity=1.0", "shear.strain=30", "shear.settle_strain=6"}));
  const double I1 = num(cp, "inertia_number"), I2 = num(cv, "inertia_number");
  const double sI = std::hypot(num(cp, "inertia_number_se"), num(cv, "inertia_number_se"));
  EXPECT_NEAR(I1, I2, 2.0 * sI) << "CP I = " << I1 << ", CV I = " << I2;
  // (Its pressure is not compared: at fixed gap P is steep in phi, so the CP gap's own 0.1 %
  // uncertainty alone moves the CV pressure by several per cent.)
}

// mu_eff(I) rises and phi(I) falls (the mu(I) rheology, thesis Fig. 4.5(a) and inset): three wall
// speeds at one pressure span I ~ 0.2-0.65. Each step must exceed twice its combined standard error.
TEST(ShearCellDem, MuRisesAndPhiFallsWithInertiaNumber) {
  std::vector<nlohmann::json> r;
  for (const char* U : {"0.5", "1.2", "2.4"})
    r.push_back(run_scene("shear_cell_dem.toml", small_cell({std::string("shear.wall_velocity=") + U,
                                                             "shear.strain=16", "shear.settle_strain=5"})));
  // Each run must be a confined flow near the set pressure (a lid that lifts off would make any
  // trend meaningless); I itself uses the measured core stress, so 10 % is a guard, not physics.
  for (const auto& j : r) EXPECT_NEAR(num(j, "pressure_core"), num(j, "pressure_set"), 0.1 * num(j, "pressure_set"));
  for (int k = 0; k + 1 < 3; ++k) {
    const auto &a = r[k], &b = r[k + 1];
    EXPECT_GT(num(b, "inertia_number"), num(a, "inertia_number"));
    // The core's tau/sigma (method of planes: hundreds of contacts, small errors) at every step.
    EXPECT_GT(num(b, "mu_core") - num(a, "mu_core"), 2.0 * std::hypot(num(a, "mu_core_se"), num(b, "mu_core_se")));
    EXPECT_GT(num(a, "phi") - num(b, "phi"), 2.0 * std::hypot(num(a, "phi_se"), num(b, "phi_se")));
  }
  // The wall-force mu_eff (the definition) is noisier (a few dozen lid contacts): it must
  // rise across the whole range.
  EXPECT_GT(num(r[2], "mu_eff") - num(r[0], "mu_eff"), 2.0 * std::hypot(num(r[0], "mu_eff_se"), num(r[2], "mu_eff_se")));
}

// Modified gravity: a heavy intruder (4x the bulk density) sinks and a light one (1/4) rises; the
// fitted speed (mean of the eight in-core slopes) is at least 3 standard errors from zero.
TEST(ShearCellDem, HeavyIntrudersSinkLightOnesRise) {
  for (const char* rho : {"5200", "325"}) {
    const auto j = run_scene("shear_cell_dem.toml",
                             small_cell({"intruder.count=8", std::string("intruder.rho=") + rho, "shear.depth=15",
                                         "shear.wall_velocity=2.0", "shear.strain=30", "shear.settle_strain=5",
                                         "intruder.fit_from_strain=4"}));
    const double w = num(j, "segregation_velocity"), se = num(j, "segregation_velocity_se");
    EXPECT_GE(num(j, "intruders_fitted"), 4);
    if (std::string(rho) == "5200") EXPECT_LT(w, -3.0 * se) << "heavy: w = " << w << " +- " << se;
    else EXPECT_GT(w, 3.0 * se) << "light: w = " << w << " +- " << se;
    // The fixed-window estimator (every intruder, 10 strains) sees the same drift.
    const double ww = num(j, "segregation_velocity_window"), wse = num(j, "segregation_velocity_window_se");
    std::printf("rho %s: in-core tracks %.4g +- %.2g m/s, fixed window %.4g +- %.2g m/s\n", rho, w, se, ww, wse);
    if (std::string(rho) == "5200") EXPECT_LT(ww, -3.0 * wse);
    else EXPECT_GT(ww, 3.0 * wse);
  }
}

// A concentrated mixture (session 9, validation/fit/run_concentration.sh): half the grains heavy
// (intruder.fraction = 0.5 sets their count from the bed's solid volume), force "mixture" from
// strain 5. The body forces sum to zero (rho_mean from the drawn volumes), so the bottom wall's
// expected load is the lid's to round-off, and the heavy half sinks (the scene's in-core
// estimator, many tracks, >= 3 SE).
TEST(ShearCellDem, ConcentratedMixtureCarriesTheLidLoadAndItsHeavyHalfSinks) {
  const auto j = run_scene("shear_cell_dem.toml",
                           small_cell({"intruder.fraction=0.5", "intruder.force=\"mixture\"",
                                       "intruder.force_from_strain=5", "intruder.rho=4108",
                                       "shear.wall_velocity=1.2", "shear.strain=9", "shear.settle_strain=5",
                                       "intruder.fit_from_strain=5.5"}));
  const double P = num(j, "pressure");
  EXPECT_NEAR(num(j, "pressure_bottom_expected"), P, 1e-9 * P);
  // 0.58 * (6 x 5 x 12 d^3) solid, half of it in grains of d: lround(0.5 * 0.58 * 360 / (pi/6)) = 199.
  EXPECT_GE(num(j, "intruders_fitted"), 100);
  EXPECT_LT(num(j, "segregation_velocity"), -3.0 * num(j, "segregation_velocity_se"));
  EXPECT_THROW(run_scene("shear_cell_dem.toml", {"intruder.force=\"mixture\"", "shear.gravity=\"full\""}),
               segflow::InputError);
  EXPECT_THROW(run_scene("shear_cell_dem.toml", {"intruder.force_from_strain=5", "shear.gravity=\"full\""}),
               segflow::InputError);
}

// Bad input fails before anything runs, naming the key (the CLI turns this into exit status 2
// with file:line:col).
TEST(ShearCellDem, InconsistentKeysAreInputErrors) {
  EXPECT_THROW(run_scene("shear_cell_dem.toml", {"shear.core_margin=7"}), segflow::InputError);
  EXPECT_THROW(run_scene("shear_cell_dem.toml", {"shear.settle_strain=50", "shear.strain=40"}), segflow::InputError);
  EXPECT_THROW(run_scene("shear_cell_dem.toml", {"intruder.wet=\"true\""}), segflow::InputError);  // no bridge law
  EXPECT_THROW(run_scene("tumbler_dem.toml", {"tumbler.particles=100000"}), segflow::InputError);  // does not fit
}

// The adaptive Verlet skin (dem.skin = 0) grows in a fast cell, where the list would otherwise be
// rebuilt every few steps, and changes no bit of the physics: listed pairs that do not touch add
// exact zeros. Compared with a fixed skin at the adaptive range's floor (0.2 r_min).
TEST(ShearCellDem, AdaptiveSkinRebuildsLessAndGivesTheSameBits) {
  const std::vector<std::string> fast = small_cell({"shear.wall_velocity=2", "shear.strain=2", "shear.settle_strain=0.5",
                                                    "shear.compress_strain=1", "shear.polydispersity=0"});
  auto adaptive = run_scene("shear_cell_dem.toml", fast);
  const double r_min = 0.0045;  // particle.d = 9 mm, monodisperse
  auto fixed = run_scene("shear_cell_dem.toml", [&] {
    auto s = fast;
    s.push_back("dem.skin=" + std::to_string(0.2 * r_min));
    return s;
  }());
  const auto na = adaptive.at("neighbour"), nf = fixed.at("neighbour");
  EXPECT_NEAR(nf.at("skin_final").get<double>(), 0.2 * r_min, 1e-12);
  EXPECT_GT(na.at("skin_final").get<double>(), 0.2 * r_min * 1.2);  // grew at least once
  EXPECT_LT(na.at("rebuilds").get<double>(), 0.7 * nf.at("rebuilds").get<double>());
  for (auto* j : {&adaptive, &fixed}) {
    j->erase("neighbour");
    j->erase("wall_time");
    j->erase("case_resolved_toml");
  }
  EXPECT_EQ(adaptive.dump(), fixed.dump());
}
