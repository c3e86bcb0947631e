// The dynamic angle from the layer's mu(I) balance (continuum/layer_angle.hpp, flow.angle_law =
// mu-of-I): the balance holds at the root, the calibration state comes back, the shear rate rises
// with omega, b = 0 gives tan theta = mu_0, and the case keys refuse what cannot be solved.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "continuum/layer_angle.hpp"
#include "continuum/tumbler.hpp"
#include "continuum/continuum_case.hpp"
#include "core/case.hpp"
#include "core/error.hpp"

using namespace segflow;

namespace {
constexpr double kDeg = M_PI / 180.0;

// The matrix drum: R = 30 mm half full (L = R), 3 mm spheres, theta_s of validation/matrix.
LayerAngleInputs drum(double rpm) {
  LayerAngleInputs in;
  in.omega = 2.0 * M_PI * rpm / 60.0;
  in.L = 0.03;
  in.d = 0.003;
  in.theta_s = 26.265 * kDeg;
  in.mu_slope = 0.281;
  return in;
}

// mu_0 that makes theta_c the root at rpm: tan theta_c - b I_mid(theta_c).
double mu0_for(double theta_c, double rpm) {
  LayerAngleInputs in = drum(rpm);
  return std::tan(theta_c) - in.mu_slope * layer_state_at(in, theta_c).I_mid;
}
}  // namespace

TEST(LayerAngle, RootSatisfiesBalanceFluxAndEq33) {
  LayerAngleInputs in = drum(17);
  in.mu_0 = mu0_for(27.23 * kDeg, 10);
  const LayerAngle a = solve_layer_angle(in);
  EXPECT_NEAR(std::tan(a.theta), in.mu_0 + in.mu_slope * a.I_mid, 1e-12);
  EXPECT_NEAR(a.shear_rate * a.delta0 * a.delta0, in.omega * in.L * in.L, 1e-14);  // gamma_dot delta0^2 = omega L^2
  EXPECT_NEAR(a.shear_rate, 1.36 * std::sqrt(9.81 * std::sin(a.theta - in.theta_s) / (in.d * std::cos(in.theta_s))), 1e-12);
  // I at mid-depth by hand: gamma_dot d / sqrt(phi g cos theta delta0 / 2).
  EXPECT_NEAR(a.I_mid, a.shear_rate * in.d / std::sqrt(0.55 * 9.81 * std::cos(a.theta) * 0.5 * a.delta0), 1e-14);
}

TEST(LayerAngle, CalibrationStateComesBackAndShearRateRisesWithRpm) {
  const double th_c = 27.23 * kDeg, mu0 = mu0_for(th_c, 10);
  LayerAngleInputs in = drum(10);
  in.mu_0 = mu0;
  EXPECT_NEAR(solve_layer_angle(in).theta, th_c, 1e-12);
  double prev_theta = 0, prev_rate = 0, prev_delta = 0;
  for (double rpm : {3.0, 5.0, 7.0, 10.0, 14.0, 17.0}) {
    in = drum(rpm);
    in.mu_0 = mu0;
    const LayerAngle a = solve_layer_angle(in);
    EXPECT_GT(a.theta, prev_theta) << rpm;
    EXPECT_GT(a.shear_rate, prev_rate) << rpm;
    EXPECT_GT(a.delta0, prev_delta) << rpm;
    prev_theta = a.theta;
    prev_rate = a.shear_rate;
    prev_delta = a.delta0;
  }
  // delta0 grows much more slowly than Eq. 3-3 at fixed theta (sqrt(omega): x1.30 from 10 to 17 RPM).
  LayerAngleInputs a10 = drum(10), a17 = drum(17);
  a10.mu_0 = a17.mu_0 = mu0;
  EXPECT_LT(solve_layer_angle(a17).delta0 / solve_layer_angle(a10).delta0, 1.2);
}

TEST(LayerAngle, FlatMuGivesTanThetaEqualMu0) {
  LayerAngleInputs in = drum(12);
  in.mu_slope = 0.0;
  in.mu_0 = std::tan(27.0 * kDeg);
  in.theta_s = 25.0 * kDeg;
  EXPECT_NEAR(solve_layer_angle(in).theta, 27.0 * kDeg, 1e-12);
}

TEST(LayerAngle, NoSteadyLayerAboveTheLargestRotationRate) {
  // f(theta) = tan theta - mu_0 - b I_mid stays positive at 25 RPM in the matrix drum (minimum
  // +0.0076 near 29 deg by hand), while 17 RPM has its root.
  LayerAngleInputs in = drum(25);
  in.mu_0 = mu0_for(27.23 * kDeg, 10);
  EXPECT_THROW(solve_layer_angle(in), std::domain_error);
  in = drum(17);
  in.mu_0 = mu0_for(27.23 * kDeg, 10);
  EXPECT_NO_THROW(solve_layer_angle(in));
}

TEST(LayerAngle, CaseKeysRefuseWhatCannotBeSolved) {
  const std::string head = "[closure]\nmodel = \"rheology\"\n[species1]\nd = 0.003\n[species2]\nd = 0.003\nrho = 7900\n[geometry]\nkind = \"tumbler\"\n"
                           "diameter = 0.06\nfill = 0.5\n[flow]\nstatic_angle = 26.265\nangle_law = \"mu-of-I\"\n";
  // mu-of-I without mu_0, with a given dynamic angle or shear rate, and above the largest RPM: errors naming the key.
  for (const auto& [extra, key] : {std::pair<std::string, std::string>{"rpm = 17\n", "flow.mu_0"},
                                   {"rpm = 17\nmu_0 = 0.4548\ndynamic_angle = 28\n", "flow.dynamic_angle"},
                                   {"rpm = 17\nmu_0 = 0.4548\nshear_rate = 12\n", "flow.shear_rate"},
                                   {"rpm = 25\nmu_0 = 0.4548\n", "flow.rpm"}}) {
    try {
      (void)load_continuum_case(RawCase::from_string(head + extra, "test.toml"), {});
      ADD_FAILURE() << "accepted: " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(LayerAngle, CaseSolvesTheAngle) {
  // The case's dynamic angle is the solver's root, and with it Eq. 3-3 gives the case's shear rate.
  const double mu0 = mu0_for(27.23 * kDeg, 10);
  const std::string text = "[closure]\nmodel = \"rheology\"\n[geometry]\nkind = \"tumbler\"\ndiameter = 0.06\nfill = 0.5\n[flow]\nrpm = 17\n"
                           "static_angle = 26.265\nangle_law = \"mu-of-I\"\nmu_0 = " + std::to_string(mu0) + "\n"
                           "[species1]\nd = 0.003\n[species2]\nd = 0.003\nrho = 7900\n";
  auto L = load_continuum_case(RawCase::from_string(text, "test.toml"), {});
  LayerAngleInputs in = drum(17);
  in.mu_0 = std::stod(std::to_string(mu0));
  in.L = 0.03 * std::sin(0.5 * M_PI);  // fill 0.5: Theta = pi
  const LayerAngle a = solve_layer_angle(in);
  const auto* T = dynamic_cast<const TumblerProblem*>(L->problem.get());
  ASSERT_NE(T, nullptr);
  EXPECT_NEAR(T->settings().theta, a.theta, 1e-12);
  EXPECT_NEAR(T->settings().shear_rate, a.shear_rate, 1e-9);
  EXPECT_NEAR(T->settings().delta0, a.delta0, 1e-12);
}
