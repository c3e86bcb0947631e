// rheology: the family of rheology closures, composed from what the case's mixture differs in
// ("model only what the scene requires", src/physics.md §3):
//   densities differ -> density term (Eq. 4-9)         sizes differ -> size term (Eq. 6-9)
//   both             -> w_s = w_density + w_size (the fluxes w_s c(1-c) add)
//   liquid present   -> wet correction: z -> z_adj (Eq. 7-10) in every term, beta -> beta + beta_wet
//                       in the density term (Eq. 7-9; Ch. 7 studies density only, so z_adj in
//                       the size term is an extrapolation and is reported as such)
//   neither          -> w_s = 0: identical species do not segregate.
// Each term keeps its own sign: a larger but heavier species 1 gets competing terms.
#include <optional>

#include "models/closure.hpp"
#include "models/closure_checks.hpp"
#include "models/rheology_terms.hpp"

namespace segflow {
namespace {

class RheologyFamilyClosure final : public Closure {
 public:
  RheologyFamilyClosure(const ParamValues& p, const ClosureContext& ctx) : m_(*ctx.mixture) {
    const WetCorrection wet = m_.wet() ? WetCorrection{m_.surface_tension, p["alpha"]} : WetCorrection{};
    if (m_.differs_in_density()) {
      density_.emplace(m_, ctx.rheology, p["beta"], p["k"], wet, p["beta_wet"], p["rho_power"]);
      terms_.push_back("density: Eq. 4-9" + std::string(wet.active() ? "/7-9" : "") + ", because the densities differ: " + density_->summary());
    }
    if (m_.differs_in_size()) {
      size_.emplace(m_, ctx.rheology, RheologySizeTerm::Constants::from(p), wet);
      terms_.push_back("size: Eq. 6-9, because the sizes differ: " + size_->summary());
    }
    if (density_ && size_) terms_.push_back("sum: w_s = w_density + w_size (fluxes add)");
    if (wet.active() && (density_ || size_))
      terms_.push_back("wet: z -> z_adj = z (1 - F_c/F_z), alpha = " + format_number(p["alpha"]) +
                       ", because liquid.surface_tension = " + format_number(m_.surface_tension) + " N/m > 0; Bo_g = " +
                       format_number(granular_bond_number(m_.surface_tension, m_.s2.d_eff, m_.s2.rho, m_.g)) +
                       " (species 2)" + (size_ ? "; z_adj in the size term extrapolates Ch. 7" : ""));
    if (!density_ && !size_) terms_.push_back("none: the species are identical in density and size, w_s = 0");
  }
  double w_s(const FlowState& s) const override {
    return (density_ ? density_->w_s(s) : 0.0) + (size_ ? size_->w_s(s) : 0.0);
  }
  bool has_dws_dc() const override { return true; }
  double dws_dc(const FlowState&) const override { return 0.0; }
  std::vector<std::string> validity_warnings(const FlowState& s) const override {
    std::vector<std::string> out;
    if (density_) density_->check(s, "rheology/density", out);
    if (size_) size_->check(s, "rheology/size", out);
    if (density_ && size_ && density_sign(m_) != size_sign(m_))
      out.push_back("rheology: size and density terms compete (species 1 is larger and heavier); w_s may change sign");
    return out;
  }
  std::vector<std::string> terms() const override { return terms_; }

 private:
  Mixture m_;
  std::optional<RheologyDensityTerm> density_;
  std::optional<RheologySizeTerm> size_;
  std::vector<std::string> terms_;
};

const ClosureRegistry::Registration registration({
    "rheology",
    "rheology family: density and/or size terms plus the wet correction, as the mixture requires",
    "w_s = [rho differs] w_density(Eq. 4-9/7-9) + [d differs] w_size(Eq. 6-9, net passage), z -> z_adj when wet (Eq. 7-10)",
    "Eq. 4-9, 6-9, 7-9, 7-10",
    "plane shear or thin flowing layers, I in [0.1, 1.4]; each term within its own regime (see terms)",
    {{"beta", "-", 1.0, 0.0, 100.0, "density term: drag parameter beta (beta_dry when wet)", true},
     {"k", "-", 6.0, 0.0, 100.0, "density term: constant of Eq. 4-9", true},
     {"rho_power", "-", 0.5, 0.0, 2.0, "density term: exponent q of (rho - 1)/rho^q (Eq. 4-9: 1/2)", false},
     {"beta_wet", "-", 0.0, 0.0, 100.0, "density term, wet: beta_wet (Eq. 7-9)", false},
     {"alpha", "-", 10.0, 0.0, 1000.0, "wet: F_z = alpha pi d^2 P / 4", true},
     {"A", "-", 2.6, 0.0, 100.0, "size term: Stokes drag correction", true},
     {"C", "-", 2.7, 1.0, 10.0, "size term: hole size / mean radial separation", true},
     {"phi0", "-", 0.74, 0.5, 1.0, "size term: maximum packing fraction", false},
     {"lambda_power", "-", 2.0, 0.0, 4.0, "size term: exponent m of (1/lambda)^m (Eq. 6-7/6-9 print 2)", false},
     {"A_I", "-", 0.0, 0.0, 1000.0, "size term: free-fall saturation, A -> A / (1 + A_I I) (thesis: 0)", false}},
    [](const ParamValues& p, const ClosureContext& ctx) -> std::unique_ptr<Closure> {
      return std::make_unique<RheologyFamilyClosure>(p, ctx);
    }});

}  // namespace
}  // namespace segflow
