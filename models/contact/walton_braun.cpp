// Walton-Braun incremental tangential force (thesis Eqs. 2-10, 7-6; src/physics.md §6).
//   F_t^N = F_t^{N-1} - k_t Ds,  k_t = 8 G* a (Mindlin no-slip stiffness, Thornton & Yin 1991),
//   |F_t| <= mu F_n (Coulomb; on sliding the force is scaled back onto the cone).
// Ds is the relative tangential displacement of the contact point in the step; the engine rotates
// the stored F_t into the current contact plane (keeping its magnitude) before this update.
// Reference: Walton & Braun, J. Rheol. 30 (1986) 949; Thornton & Yin, Powder Technol. 65 (1991) 153.
// Regime: spheres, small tangential displacement between updates (|Ds| << a), quasi-static friction.
// Parameters (per material): G from E and nu (Pa), mu (-).
// The class lives in walton_braun.hpp so that the engine can inline it; this file registers it.
#include <cmath>

#include "models/contact/walton_braun.hpp"

namespace segflow::dem {
namespace {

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
