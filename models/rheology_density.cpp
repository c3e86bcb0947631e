// rheology-density (Liu & McCarthy 2017): density segregation tied to the flow rheology through
// the coordination number ("frustrated free fall", Eq. 4-8):
//   w_s / sqrt(g_n d) = z(I) (rho - 1) / (k beta sqrt(rho)) I,  rho = rho_heavy/rho_light > 1
// (Eq. 4-9 with k = 6; Eq. 5-1 / 7-8 print k = 1). [resolved] k is a parameter, default 6 as
// fitted with beta = 1 (Fig. 4.5). z(I) from [rheology]: w_s ~ I^(2/3) below I_c, flat above.
// Validity: plane shear of equal-size spheres, I in [0.1, 1.4], dry.
#include "models/closure.hpp"
#include "models/closure_checks.hpp"
#include "models/rheology_terms.hpp"

namespace segflow {
namespace {

class RheologyDensityClosure final : public Closure {
 public:
  RheologyDensityClosure(const ParamValues& p, const ClosureContext& ctx)
      : m_(*ctx.mixture), term_(*ctx.mixture, ctx.rheology, p["beta"], p["k"], WetCorrection{}, 0.0, p["rho_power"]) {}
  double w_s(const FlowState& s) const override { return term_.w_s(s); }
  bool has_dws_dc() const override { return true; }
  double dws_dc(const FlowState&) const override { return 0.0; }
  std::vector<std::string> validity_warnings(const FlowState& s) const override {
    std::vector<std::string> out;
    term_.check(s, "rheology-density", out);
    check_single_property(m_, true, "rheology-density", out);
    if (m_.wet()) out.push_back("rheology-density: the mixture is wet; rheology-wet (Ch. 7) includes the capillary correction");
    return out;
  }
  std::vector<std::string> terms() const override { return {"density: rheology-density (Eq. 4-9), " + term_.summary()}; }

 private:
  Mixture m_;
  RheologyDensityTerm term_;
};

const ClosureRegistry::Registration registration({
    "rheology-density",
    "density segregation from the rheology: coordination number times inertia number (Liu & McCarthy 2017)",
    "w_s = sqrt(g_n d) z(I) I (rho - 1) / (k beta rho^q),  q = rho_power (Eq. 4-9: 1/2), rho = rho_heavy/rho_light, d = d_large; z(I) from [rheology]",
    "Eq. 4-9 / 5-1 / 7-8",
    "plane shear of dry equal-size spheres differing in density, I in [0.1, 1.4]",
    {{"beta", "-", 1.0, 0.0, 100.0, "drag fitting parameter beta (Fig. 4.5: 1)", true},
     {"k", "-", 6.0, 0.0, 100.0, "constant of Eq. 4-9 (6; Eq. 5-1/7-8 print 1) [resolved: default 6]", true},
     {"rho_power", "-", 0.5, 0.0, 2.0, "density term: exponent q of (rho - 1)/rho^q (Eq. 4-9: 1/2)", false}},
    [](const ParamValues& p, const ClosureContext& ctx) -> std::unique_ptr<Closure> {
      return std::make_unique<RheologyDensityClosure>(p, ctx);
    }});

}  // namespace
}  // namespace segflow
