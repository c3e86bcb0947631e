// Walton-Braun incremental tangential force (thesis Eqs. 2-10, 7-6; src/physics.md §6).
//   F_t^N = F_t^{N-1} - k_t Ds,  k_t = 8 G* a (Mindlin no-slip stiffness, Thornton & Yin 1991),
//   |F_t| <= mu F_n (Coulomb; on sliding the force is scaled back onto the cone).
// Ds is the relative tangential displacement of the contact point in the step; the engine rotates
// the stored F_t into the current contact plane (keeping its magnitude) before this update.
// Reference: Walton & Braun, J. Rheol. 30 (1986) 949; Thornton & Yin, Powder Technol. 65 (1991) 153.
// Regime: spheres, small tangential displacement between updates (|Ds| << a), quasi-static friction.
// Parameters (per material): G from E and nu (Pa), mu (-).
#pragma once
#include <cmath>

#include "dem/contact_law.hpp"

namespace segflow::dem {

// In a header so that the engine can inline it in its specialised pair loop.
class WaltonBraunLaw final : public TangentialContactLaw {
 public:
  void update(const PairMaterial& m, double a, double fn, const Vec3& ds,
              Vec3& ft) const override {
    ft -= (8.0 * m.G_star * a) * ds;
    const double cap = m.mu * fn;
    const double f2 = dot(ft, ft);
    if (f2 > cap * cap) ft *= f2 > 0.0 ? cap / std::sqrt(f2) : 0.0;
  }
};

}  // namespace segflow::dem
