// The `hertz_damped` normal law (issue 15): Hertz with a Tsuji dashpot set from a target
// restitution. Binary collisions in the engine meet the target e within 1 % for e = 0.5..0.95 at
// three speeds (the law is velocity-independent), last as long as the damped Hertz oscillator,
// and with Tsuji's polynomial (alpha_from = 1) reproduce what LAMMPS 20220106 `damping tsuji`
// gives for the same input (measured with LAMMPS: e_in = 0.5 -> 0.6161, 0.9 -> 0.9283).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/contact/hertz_damped.hpp"
#include "dem/impact.hpp"

using namespace segflow;
using namespace segflow::dem;

namespace {

Material soft() {  // the shear-cell particles: d = 9 mm, E = 1e7 Pa
  Material m;
  m.E = 1.0e7;
  m.nu = 0.3;
  m.rho = 2500.0;
  m.mu = 0.0;
  return m;
}

ImpactResult collide(double e, double v, bool wall, double alpha_from = 0.0) {
  ImpactSetup s;
  s.material = soft();
  s.wall_target = wall;
  s.diameter = 0.009;
  s.velocity = v;
  s.normal_law = "hertz_damped";
  s.normal_params.set("restitution", e);
  s.normal_params.set("alpha_from", alpha_from);
  return run_impact(s);
}

// The damped Hertz oscillator x'' = -x^{3/2} - A x^{1/4} x' integrated here independently of the
// law (explicit midpoint on a fine grid): contact duration in units of (m*^2/(K^2 v))^{1/5}.
double oscillator_duration(double A) {
  const double h = 1e-5;
  double x = 0, v = 1, t = 0;
  auto acc = [A](double x, double v) { return x > 0 ? -std::pow(x, 1.5) - A * std::pow(x, 0.25) * v : 0.0; };
  for (;;) {
    const double xm = x + 0.5 * h * v, vm = v + 0.5 * h * acc(x, v);
    const double xn = x + h * vm, vn = v + h * acc(xm, vm);
    if (xn <= 0 && t > 0) return t + h * x / (x - xn);
    x = xn;
    v = vn;
    t += h;
  }
}

}  // namespace

// Undamped limit of the law's own oscillator: the Hertz contact time 2 I (5/4)^{2/5}, I = 1.47161.
TEST(HertzDamped, OscillatorMatchesHertzWhenUndamped) {
  const TsujiCollision c = tsuji_collision(0.0);
  EXPECT_NEAR(c.restitution, 1.0, 1e-6);
  EXPECT_NEAR(c.duration, 2.0 * 1.47161 * std::pow(1.25, 0.4), 1e-4);
}

TEST(HertzDamped, BinaryCollisionMeetsTargetRestitutionAtEverySpeed) {
  for (double e : {0.5, 0.6, 0.7, 0.8, 0.9, 0.95})
    for (double v : {0.05, 0.5, 5.0})
      for (bool wall : {false, true}) {
        const ImpactResult r = collide(e, v, wall);
        EXPECT_NEAR(r.restitution_normal, e, 0.01 * e) << "e = " << e << ", v = " << v << ", wall = " << wall;
      }
}

TEST(HertzDamped, ContactTimeMatchesTheDampedHertzOscillator) {
  for (double e : {0.5, 0.8, 0.95})
    for (double v : {0.05, 5.0}) {
      const ImpactResult r = collide(e, v, false);
      const double K = 4.0 / 3.0 * r.E_star * std::sqrt(r.R_star);
      const double T = std::pow(r.m_star * r.m_star / (K * K * v), 0.2);
      const double tc = oscillator_duration(tsuji_alpha_exact(e)) * T;
      EXPECT_NEAR(r.contact_time, tc, 0.01 * tc) << "e = " << e << ", v = " << v;
    }
}

// alpha_from = 1: Tsuji's polynomial with the reduced mass, as LAMMPS uses it; the restitution
// LAMMPS itself gave for this input (two 9 mm spheres, E = 1e7, 1 m/s, dt = 1e-7).
TEST(HertzDamped, TsujiPolynomialReproducesLammps) {
  EXPECT_NEAR(collide(0.5, 1.0, false, 1.0).restitution_normal, 0.6161, 0.005);
  EXPECT_NEAR(collide(0.9, 1.0, false, 1.0).restitution_normal, 0.9283, 0.005);
  // and the input that makes LAMMPS run the exact A(e) inverts the polynomial
  EXPECT_NEAR(tsuji_alpha_polynomial(lammps_restitution_for(0.7)), tsuji_alpha_exact(0.7), 1e-9);
}
