// rheology-wet (Ch. 7): rheology-density with a wet drag and an adjusted coordination number,
//   w_s / sqrt(g_n d) = z_adj(I) (rho - 1) / (k (beta_dry + beta_wet) sqrt(rho)) I   (Eq. 7-9)
//   z_adj = z (1 - F_c/F_z),  F_c = pi d gamma_lv,  F_z = alpha pi d^2 P / 4         (Eq. 7-10)
// [resolved] Eq. 7-10 was lost in extraction; src/physics.md gives z_adj = z (1 - F_c/F_z).
// z(I) is the [rheology] coordination number of the flow being modelled: a fit on the wet DEM
// then gives z_adj ~ z_dry, the collapse of Fig. 7.6. Granular Bond number Bo_g (Eq. 7-1)
// with the sinking (tracer) species is reported in terms().
// Validity: F_c/F_z < 0.2 (Ch. 7), equal-size spheres, I in [0.1, 1.4].
#include "models/closure.hpp"
#include "models/closure_checks.hpp"
#include "models/rheology_terms.hpp"

namespace segflow {
namespace {

class RheologyWetClosure final : public Closure {
 public:
  RheologyWetClosure(const ParamValues& p, const ClosureContext& ctx)
      : m_(*ctx.mixture),
        term_(*ctx.mixture, ctx.rheology, p["beta"], p["k"], WetCorrection{ctx.mixture->surface_tension, p["alpha"]},
              p["beta_wet"], p["rho_power"]) {}
  double w_s(const FlowState& s) const override { return term_.w_s(s); }
  bool has_dws_dc() const override { return true; }
  double dws_dc(const FlowState&) const override { return 0.0; }
  std::vector<std::string> validity_warnings(const FlowState& s) const override {
    std::vector<std::string> out;
    term_.check(s, "rheology-wet", out);
    check_single_property(m_, true, "rheology-wet", out);
    if (!m_.wet())
      out.push_back("rheology-wet: liquid.surface_tension = 0 (dry): the model is rheology-density with beta_dry");
    return out;
  }
  std::vector<std::string> terms() const override {
    std::string wet = m_.wet() ? "Bo_g = " + format_number(granular_bond_number(m_.surface_tension, m_.s2.d_eff,
                                                                                  m_.s2.rho, m_.g)) +
                                     " (species 2)"
                               : "dry";
    return {"density: rheology-wet (Eq. 7-9, 7-10), " + term_.summary() + ", " + wet};
  }

 private:
  Mixture m_;
  RheologyDensityTerm term_;
};

const ClosureRegistry::Registration registration({
    "rheology-wet",
    "density segregation of wet grains: rheology-density with wet drag and adjusted coordination (Ch. 7)",
    "w_s = sqrt(g_n d) z_adj(I) I (rho - 1) / (k (beta + beta_wet) sqrt(rho)), z_adj = z (1 - F_c/F_z), "
    "F_c/F_z = 4 gamma_lv / (alpha d P); z(I) from [rheology]",
    "Eq. 7-1, 7-9, 7-10 (resolved, src/physics.md §3)",
    "plane shear of wet equal-size spheres differing in density, F_c/F_z < 0.2, I in [0.1, 1.4]",
    {{"beta", "-", 1.0, 0.0, 100.0, "dry drag parameter beta_dry", true},
     {"beta_wet", "-", 0.0, 0.0, 100.0, "wet drag parameter beta_wet (fitted; the thesis gives no value)", false},
     {"k", "-", 6.0, 0.0, 100.0, "constant of Eq. 4-9 (as rheology-density)", true},
     {"rho_power", "-", 0.5, 0.0, 2.0, "density term: exponent q of (rho - 1)/rho^q (Eq. 4-9: 1/2)", false},
     {"alpha", "-", 10.0, 0.0, 1000.0, "collision force F_z = alpha pi d^2 P / 4 (Ch. 7: 10)", true}},
    [](const ParamValues& p, const ClosureContext& ctx) -> std::unique_ptr<Closure> {
      return std::make_unique<RheologyWetClosure>(p, ctx);
    }});

}  // namespace
}  // namespace segflow
