// Walton-Braun incremental tangential force (thesis Eqs. 2-10, 7-6; src/physics.md §6).
//   F_t^N = F_t^{N-1} - k_t Ds,  k_t = 8 G* a (Mindlin no-slip stiffness, Thornton & Yin 1991),
//   |F_t| <= mu F_n (Coulomb; on sliding the force is scaled back onto the cone).
// Ds is the relative tangential displacement of the contact point in the step; the engine rotates
// the stored F_t into the current contact plane (keeping its magnitude) before this update.
// When the normal law asks for tangential damping (hertz_damped), -eta_t v_t is added inside the
// Coulomb cap (see IncrementalSpring in dem/contact_law.hpp).
// Reference: Walton & Braun, J. Rheol. 30 (1986) 949; Thornton & Yin, Powder Technol. 65 (1991) 153.
// Regime: spheres, small tangential displacement between updates (|Ds| << a), quasi-static friction.
// Parameters (per material): G from E and nu (Pa), mu (-).
#include "dem/contact_law.hpp"

namespace segflow::dem {
namespace {

class WaltonBraunLaw final : public TangentialContactLaw {
 public:
  Vec3 update(const PairMaterial& m, const NormalForce& nf, const Vec3& vt, double dt,
              Vec3& spring) const override {
    return form_.update(m, nf, vt, dt, spring);
  }
  const IncrementalSpring* as_incremental_spring() const override { return &form_; }

 private:
  IncrementalSpring form_{8.0};
};

const TangentialLawRegistry::Registration reg({
    "walton_braun",
    "Walton-Braun incremental tangential force, k_t = 8 G* a, Coulomb cap mu F_n",
    "F_t^N = F_t^{N-1} - 8 G* a Ds, |F_t| <= mu F_n",
    "thesis Eqs. 2-10, 7-6; Walton & Braun (1986); Thornton & Yin (1991)",
    "spheres, |Ds| << a per step; material keys E, nu, mu",
    {},
    [](const ParamValues&) { return std::make_unique<WaltonBraunLaw>(); }});

}  // namespace
}  // namespace segflow::dem
