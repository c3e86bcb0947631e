// Hertz elastic normal contact: F = (4/3) E* sqrt(R*) alpha^{3/2}, energy (8/15) E* sqrt(R*) alpha^{5/2}.
// Reference: Hertz (1882); Johnson, Contact Mechanics (1985) §4.2; thesis Eq. 2-7 with k_n = 2 a E*.
// Regime: frictionless elastic spheres, alpha << R*, impact speed well below the yield velocity.
// Parameters (per material): E (Pa), nu (-). The same as `thornton` with yield_stress = inf,
// kept separate so that purely elastic runs need no yield stress and do no yield checks.
#include <cmath>

#include "dem/pair_kernel.hpp"

namespace segflow::dem {
namespace {

class HertzLaw final : public InlinedNormalLaw<HertzLaw> {
 public:
  static constexpr bool kNoHistory = true;  // NormalHistory unused
  NormalForce force(const PairMaterial& m, const NormalInput& in, NormalHistory&) const final {
    NormalForce out;
    out.a = std::sqrt(in.R * in.alpha);
    out.fn = (4.0 / 3.0) * m.E_star * out.a * in.alpha;  // sqrt(R) alpha^{3/2} = a alpha
    return out;
  }
  double stored_energy(const PairMaterial& m, double R, double alpha, const NormalHistory&) const final {
    return alpha > 0.0 ? (8.0 / 15.0) * m.E_star * std::sqrt(R) * alpha * alpha * std::sqrt(alpha) : 0.0;
  }
};

const NormalLawRegistry::Registration reg({
    "hertz",
    "Hertz elastic normal contact",
    "F = 4/3 E* sqrt(R*) alpha^1.5",
    "thesis Eq. 2-7 (k_n = 2 a E*); Johnson (1985) Contact Mechanics §4.2",
    "elastic spheres, alpha << R*, V_i < V_y; material keys E, nu",
    {},
    [](const ParamValues&) { return std::make_unique<HertzLaw>(); }});

}  // namespace
}  // namespace segflow::dem
