#include "dem/contact_law.hpp"

#include <algorithm>

#include "dem/pair_kernel.hpp"

namespace segflow::dem {

// `segflow list contact|tangential|bridge` and `segflow describe NAME`.
const bool normal_listed = add_to_catalogue<NormalLawRegistry>("contact");
const bool tangential_listed = add_to_catalogue<TangentialLawRegistry>("tangential");
const bool bridge_listed = add_to_catalogue<BridgeLawRegistry>("bridge");

PairMaterial combine(const Material& a, const Material& b) {
  // A rigid body (E = inf) contributes zero compliance: 1/inf = 0.
  PairMaterial p;
  p.E_star = 1.0 / ((1.0 - a.nu * a.nu) / a.E + (1.0 - b.nu * b.nu) / b.E);
  p.G_star = 1.0 / ((2.0 - a.nu) / a.G() + (2.0 - b.nu) / b.G());
  p.yield_stress = std::min(a.yield_stress, b.yield_stress);
  p.mu = std::min(a.mu, b.mu);
  p.wet = a.wet || b.wet;
  return p;
}

// Any law not derived from InlinedNormalLaw: both laws through their virtual interface.
std::unique_ptr<ForceKernel> NormalContactLaw::make_kernel(const TangentialContactLaw& t) const {
  return std::make_unique<PairKernel<NormalContactLaw, TangentialContactLaw>>(*this, t);
}

}  // namespace segflow::dem
