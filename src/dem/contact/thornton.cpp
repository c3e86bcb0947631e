// Thornton (1997) elastic-perfectly-plastic normal contact (thesis Eqs. 2-7, 7-3; src/physics.md §6).
//   Loading, alpha <= alpha_y:  F = (4/3) E* sqrt(R*) alpha^{3/2}   (Hertz; dF = 2 a E* d alpha, a = sqrt(R* alpha))
//   yield:                       alpha_y = pi^2 p_y^2 R* / (4 E*^2),  F_y = pi^3 p_y^3 R*^2 / (6 E*^2)
//   plastic loading:             F = F_y + pi p_y R* (alpha - alpha_y)
//   elastic unloading/reloading: F = (4/3) E* sqrt(R_p) (alpha - alpha_res)^{3/2},
//                                R_p = 4 E* a_p^3 / (3 F_max),  a_p^2 = R* alpha_max = (2 F_max + F_y)/(2 pi p_y)
// Reference: C. Thornton, J. Appl. Mech. 64 (1997) 383; thesis §2.3.2.1.
// Regime: quasi-static Hertzian contact of spheres, small strain (alpha << R*), no rate effects;
// p_y is the limiting contact pressure (~2.8 x uniaxial yield stress for metals).
// Parameters (per material, not per law): E (Pa), nu (-), yield_stress p_y (Pa; inf = elastic).
// The incremental law of the thesis is integrated exactly: the force is a function of the overlap
// and of the stored unloading curve, so it has no drift from the step size.
#include <cmath>

#include "dem/pair_kernel.hpp"

namespace segflow::dem {
namespace {

class ThorntonLaw final : public InlinedNormalLaw<ThorntonLaw> {
 public:
  NormalForce force(const PairMaterial& m, const NormalInput& in, NormalHistory& h) const final {
    const double E = m.E_star, Y = m.yield_stress, R = in.R, alpha = in.alpha;
    NormalForce out;
    if (alpha >= h.alpha_max) {  // on the virgin loading curve
      const double alpha_y = std::isfinite(Y) ? M_PI * M_PI * Y * Y * R / (4.0 * E * E)
                                              : std::numeric_limits<double>::infinity();
      double F;
      h.alpha_max = alpha;
      out.a = std::sqrt(R * alpha);
      const double a = out.a;
      if (alpha <= alpha_y) {
        F = (4.0 / 3.0) * E * a * alpha;  // sqrt(R) alpha^{3/2} = a alpha
        h.r_p = R;
        h.alpha_res = 0.0;
      } else {
        const double F_y = M_PI * M_PI * M_PI * Y * Y * Y * R * R / (6.0 * E * E);
        F = F_y + M_PI * Y * R * (alpha - alpha_y);
        h.r_p = 4.0 * E * a * a * a / (3.0 * F);
        h.alpha_res = alpha - std::cbrt(std::pow(3.0 * F / (4.0 * E * std::sqrt(h.r_p)), 2));
      }
      h.f_max = F;
      out.fn = F;
      return out;
    }
    const double d = alpha - h.alpha_res;  // elastic unloading/reloading curve
    if (d <= 0.0) return out;
    out.a = std::sqrt(h.r_p * d);
    out.fn = (4.0 / 3.0) * E * out.a * d;
    return out;
  }

  double stored_energy(const PairMaterial& m, double R, double alpha, const NormalHistory& h) const final {
    const double rp = h.r_p > 0.0 ? h.r_p : R;
    const double d = alpha - h.alpha_res;
    return d > 0.0 ? (8.0 / 15.0) * m.E_star * std::sqrt(rp) * d * d * std::sqrt(d) : 0.0;
  }
};

const NormalLawRegistry::Registration reg({
    "thornton",
    "Thornton elastic-perfectly-plastic normal contact (Hertz loading, plastic past F_y, elastic unloading on R_p)",
    "F = 4/3 E* sqrt(R*) a^1.5 (a<=a_y); F = F_y + pi p_y R* (a-a_y); unload 4/3 E* sqrt(R_p)(a-a_res)^1.5",
    "thesis Eqs. 2-7, 7-3; Thornton (1997) J. Appl. Mech. 64:383",
    "spheres, alpha << R*, quasi-static contact, rate-independent plasticity; material keys E, nu, yield_stress",
    {},
    [](const ParamValues&) { return std::make_unique<ThorntonLaw>(); }});

}  // namespace
}  // namespace segflow::dem
