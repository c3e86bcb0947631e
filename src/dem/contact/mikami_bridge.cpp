// Pendular liquid bridge: Mikami capillary force plus normal and tangential lubrication
// (thesis Eqs. 2-8, 2-9, 2-11 / 7-4, 7-5, 7-7; src/physics.md §6).
//   capillary:  F_c = pi R gamma [exp(A S/R + B) + C]   (attractive), V = V_b/R^3, theta in rad
//     sphere-sphere: A = -1.1 V^-0.53, B = (-0.34 ln V - 0.96) theta^2 - 0.019 ln V + 0.48,
//                    C = 0.0042 ln V + 0.078, rupture S_c = (0.62 theta + 0.99) V^0.34 R
//     sphere-plane:  A = -1.9 V^-0.51, B = (-0.016 ln V - 0.76) theta^2 - 0.012 ln V + 1.2,
//                    C = 0.013 ln V + 0.18,  rupture S_c = (0.22 theta + 0.95) V^0.32 R
//   normal lubrication:     F_vn = -6 pi mu_l R*^2 v_n / S           (Reynolds; R* = R for a plane)
//   tangential lubrication: F_vt = -(8/15 ln(R*/S) + 0.9588) 6 pi mu_l R* v_t  (Goldman-Cox-Brenner)
// R in the capillary law is the radius of Mikami's equal spheres, generalised to 2R* (the
// harmonic mean) for unequal ones. A bridge forms when the solids touch and ruptures when S
// exceeds S_c; the lubrication terms use max(S, s_min R*) so that they stay finite at contact
// (s_min models surface roughness; 1e-3 by default). While the solids overlap, S is taken as 0 for
// the capillary force.
// Reference: Mikami, Kamiya & Horio, Chem. Eng. Sci. 53 (1998) 1927; Goldman, Cox & Brenner (1967).
// Regime: pendular bridges, V in [1e-5, 0.1], theta in [0, 50] deg (range of Mikami's fits);
// lubrication valid for S << R*.
#include <algorithm>
#include <cmath>

#include "dem/contact_law.hpp"

namespace segflow::dem {
namespace {

class MikamiBridge final : public LiquidBridgeLaw {
 public:
  explicit MikamiBridge(const ParamValues& p)
      : gamma_(p["surface_tension"]),
        mu_l_(p["viscosity"]),
        theta_(p["contact_angle"] * M_PI / 180.0),
        V_(p["volume"]),
        s_min_(p["min_separation"]) {
    const double lv = std::log(V_), t2 = theta_ * theta_;
    pp_ = {-1.1 * std::pow(V_, -0.53), (-0.34 * lv - 0.96) * t2 - 0.019 * lv + 0.48,
           0.0042 * lv + 0.078, (0.62 * theta_ + 0.99) * std::pow(V_, 0.34)};
    pw_ = {-1.9 * std::pow(V_, -0.51), (-0.016 * lv - 0.76) * t2 - 0.012 * lv + 1.2,
           0.013 * lv + 0.18, (0.22 * theta_ + 0.95) * std::pow(V_, 0.32)};
  }

  double rupture_distance(double R_cap, bool wall) const override {
    return (wall ? pw_ : pp_).rupture * R_cap;
  }

  BridgeForce force(const BridgeInput& in) const override {
    const Coeffs& c = in.wall ? pw_ : pp_;
    const double S_hat = std::max(in.S, 0.0) / in.R_cap;
    const double f_cap = M_PI * in.R_cap * gamma_ * (std::exp(c.A * S_hat + c.B) + c.C);
    const double S_lub = std::max(in.S, s_min_ * in.R_eff);
    const double f_vn = 6.0 * M_PI * mu_l_ * in.R_eff * in.R_eff * in.vn / S_lub;
    const double kt = std::max(0.0, (8.0 / 15.0) * std::log(in.R_eff / S_lub) + 0.9588);
    BridgeForce out;
    out.fn = f_cap - f_vn;
    out.ft = (-kt * 6.0 * M_PI * mu_l_ * in.R_eff) * in.vt;
    return out;
  }

 private:
  struct Coeffs {
    double A, B, C, rupture;
  };
  double gamma_, mu_l_, theta_, V_, s_min_;
  Coeffs pp_{}, pw_{};
};

const BridgeLawRegistry::Registration reg({
    "mikami",
    "Pendular liquid bridge: Mikami capillary force, Reynolds and Goldman-Cox-Brenner lubrication",
    "F_c = pi R gamma [exp(A S/R + B) + C]; F_vn = -6 pi mu R*^2 v_n/S; F_vt = -(8/15 ln(R*/S)+0.9588) 6 pi mu R* v_t",
    "thesis Eqs. 2-8, 2-9, 2-11 (7-4, 7-5, 7-7); Mikami et al. (1998) Chem. Eng. Sci. 53:1927",
    "pendular bridges, V/R^3 in [1e-5, 0.1], contact angle 0-50 deg, S << R for lubrication",
    {{"surface_tension", "N/m", 0.072, 0.0, 10.0, "liquid-vapour surface tension gamma (water: 0.072)"},
     {"viscosity", "Pa s", 1.0e-3, 0.0, 1.0e4, "liquid viscosity mu_l (water: 1e-3)"},
     {"contact_angle", "deg", 0.0, 0.0, 50.0, "solid-liquid contact angle theta"},
     {"volume", "-", 1.0e-3, 1.0e-5, 0.1, "bridge volume over R^3 (Mikami's V*)"},
     {"min_separation", "-", 1.0e-3, 0.0, 0.1,
      "smallest separation over R* in the lubrication terms (roughness scale)", true}},
    [](const ParamValues& p) { return std::make_unique<MikamiBridge>(p); }});

}  // namespace
}  // namespace segflow::dem
