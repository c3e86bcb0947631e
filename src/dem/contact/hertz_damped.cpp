// Hertz normal contact with a Tsuji dashpot set from a target coefficient of restitution e.
//   F_n = k_n alpha + eta_n v_n,   k_n = (4/3) E* a,  a = sqrt(R* alpha),
//   eta_n = A(e) sqrt(m* k_n)      (so eta_n ~ alpha^{1/4}: e does not depend on the impact speed),
//   optional tangential damping eta_t = x_t eta_n, applied inside the Coulomb cap (walton_braun).
// m* is the reduced mass (a wall, frozen or prescribed body counts as infinitely heavy), v_n > 0
// while the bodies approach. The damping part may make F_n attractive at the very end of a contact
// (as in Tsuji's model and LAMMPS without `limit_damping`); the Coulomb cap uses |F_n|.
// This is the form of LAMMPS `pair_style granular`, `hertz/material E e nu ... damping tsuji`
// (LAMMPS 20220106, doc page pair_granular: eta_n = alpha (m_eff k_n)^{1/2}).
// A(e): the exact root of e(A) = e for the damped Hertz oscillator
//   x'' = -x^{3/2} - A x^{1/4} x',  x(0) = 0, x'(0) = 1   (units with m* = (4/3)E* sqrt(R*) = v_0 = 1),
// e = -x'(t_c) at the end of contact, solved once per law by bisection on an RK4 integration.
// Tsuji's polynomial A_T(e) = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5
// + 4.8218 e^6 (the one LAMMPS 20220106 uses) is fitted for the particle mass m = 2 m*, so with
// m* it gives A_T ~ A / sqrt(2) and a restitution well above e (0.62 for e = 0.5, 0.93 for 0.9,
// measured with LAMMPS itself). `alpha_from = 1` uses A_T literally, to reproduce a LAMMPS input
// that says `damping tsuji`; lammps_restitution_for() gives the e to put in a LAMMPS input so that
// it runs this law's exact A.
// Reference: Tsuji, Tanaka & Ishida, Powder Technol. 71 (1992) 239; Hertz (1882); Johnson (1985).
// Regime: elastic spheres with rate-dependent dissipation, alpha << R*, e in [0.05, 1].
#include <cmath>
#include <stdexcept>

#include "dem/contact/hertz_damped.hpp"
#include "dem/pair_kernel.hpp"

namespace segflow::dem {

TsujiCollision tsuji_collision(double A) {
  // RK4 in the dimensionless units above; the contact lasts ~3.2 of them.
  const double h = 2.0e-4;
  auto acc = [A](double x, double v) { return x > 0.0 ? -x * std::sqrt(x) - A * std::sqrt(std::sqrt(x)) * v : 0.0; };
  double x = 0.0, v = 1.0, t = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && k > 0) {  // linear interpolation to the crossing of x = 0
      const double f = x / (x - xn);
      return {-(v + (vn - v) * f), (t + f * h)};
    }
    x = xn;
    v = vn;
    t += h;
  }
  throw std::logic_error("tsuji_collision: contact did not end");
}

double tsuji_alpha_exact(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 4.0;  // e(4) ~ 0.02
  for (int it = 0; it < 48; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_collision(mid).restitution > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double tsuji_alpha_polynomial(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

double lammps_restitution_for(double e) {
  const double A = tsuji_alpha_exact(e);
  double lo = 0.0, hi = 1.0;  // the polynomial falls monotonically on [0, 1]
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha_polynomial(mid) > A ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

class HertzDampedLaw final : public InlinedNormalLaw<HertzDampedLaw> {
 public:
  static constexpr bool kNoHistory = true;  // NormalHistory unused
  HertzDampedLaw(double A, double xt) : A_(A), xt_(xt) {}
  NormalForce force(const PairMaterial& m, const NormalInput& in, NormalHistory&) const final {
    NormalForce out;
    out.a = std::sqrt(in.R * in.alpha);
    const double kn = (4.0 / 3.0) * m.E_star * out.a;
    const double eta = A_ * std::sqrt(in.m_eff * kn);
    out.fn = kn * in.alpha + eta * in.vn;
    out.eta_t = xt_ * eta;
    return out;
  }
  double stored_energy(const PairMaterial& m, double R, double alpha, const NormalHistory&) const final {
    return alpha > 0.0 ? (8.0 / 15.0) * m.E_star * std::sqrt(R) * alpha * alpha * std::sqrt(alpha) : 0.0;
  }

 private:
  double A_, xt_;
};

std::unique_ptr<NormalContactLaw> make(const ParamValues& p) {
  const double e = p["restitution"], from = p["alpha_from"];
  if (from != 0.0 && from != 1.0)
    throw InputError(p.where("alpha_from"), "alpha_from", "must be 0 (exact) or 1 (Tsuji/LAMMPS polynomial)");
  const double A = from == 0.0 ? tsuji_alpha_exact(e) : tsuji_alpha_polynomial(e);
  return std::make_unique<HertzDampedLaw>(A, p["tangential_damping"]);
}

const NormalLawRegistry::Registration reg({
    "hertz_damped",
    "Hertz normal contact with a Tsuji dashpot set from a target restitution (LAMMPS hertz/material, damping tsuji)",
    "F = 4/3 E* a alpha + A(e) sqrt(m* 4/3 E* a) v_n, a = sqrt(R* alpha); eta_t = x_t eta_n",
    "Tsuji, Tanaka & Ishida (1992) Powder Technol. 71:239; LAMMPS pair_style granular (damping tsuji)",
    "elastic spheres with viscous loss, alpha << R*; e velocity-independent; material keys E, nu, mu",
    {{"restitution", "-", 0.9, 0.05, 1.0, "target normal coefficient of restitution e"},
     {"tangential_damping", "-", 0.0, 0.0, 10.0, "tangential damping over normal damping, eta_t / eta_n (LAMMPS x_gamma,t)"},
     {"alpha_from", "-", 0.0, 0.0, 1.0,
      "0: A(e) exact for the damped Hertz oscillator (e is met); 1: Tsuji's polynomial as LAMMPS 20220106 (e is not met)"}},
    make});

}  // namespace
}  // namespace segflow::dem
