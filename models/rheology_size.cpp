// rheology-size (Liu & McCarthy 2018): size segregation as frustrated free fall (Eq. 6-8) times
// the passage through a hole (Eq. 6-5...6-7), in the form of src/physics.md §8 D1:
//   w_s / sqrt(g_n d_l) = A/(1 + A_I I) lambda^-m Z_s sqrt(T_bar) I [P(r) - P(1)],   P(r) = exp(-(r/L)^2),
//   L = (C phi0/phi)^(1/3) - 1 (hole size), Z_s = r^2 z(I), lambda = (phi0/phi)^(1/3) - 1 (Eq. 6-6),
//   phi = phi(I), T_bar = T0 I^-n_T; m = lambda_power.
// [resolved] Eq. 6-9 as printed puts r inside the cube root; the Eq. 6-7 form is used.
// Why this form (DEM size intruders r = 0.5, 0.6, 0.75, 0.9, 1 at I = 0.34 under full gravity,
// validation/fit/NOTES.md "Size term"):
//  - The thesis' structure is kept: coordination r^2 z(I), sqrt(T_bar), I and the hole factor.
//  - r -> 1: a hole passes a small grain with P(r) and an equal one with P(1); only the difference
//    is a net flux, so the term vanishes continuously (linearly in 1 - r) at r = 1. The printed
//    r^2 P(r) is still 2.1 m/s at r = 0.99; the DEM's r = 1 control reads +0.0011 +- 0.0022 m/s.
//  - m: the printed (1/lambda)^2 makes the "probability" 40-100 (src/physics.md D1). The dem-fit set
//    uses m = 0, so the factor is a probability in [0, 1] and A an O(1) drag correction; the
//    thesis set keeps m = 2 (the DEM then needs A ~ 600x below 2.6: size_intruder_check.md).
//  - C is fitted with A: C sets how fast the passage falls with r. The DEM's V_s drops ~3x from
//    r = 0.5 to 0.75, steeper than C = 2.7 gives (hole L = 0.53): the fit gives C ~ 2.3 (L ~ 0.45).
//    A form linear in (1 - r) (Hajra) with the r^2 coordination rises from r = 0.5 to 0.75 and
//    cannot follow that drop.
//  - I-dependence (session 8): A -> A / (1 + A_I I), the free fall's saturation. The shear-cell
//    intruders sit at one I (0.34), so they fix A there but not the I-dependence. The DEM baffled
//    drum (r = 0.75, 8 / 16 / 32 RPM, mid-layer I 0.30 / 0.46 / 0.57) needs A = 0.99 / 0.68 / 0.57
//    at the thesis' dependence, A ~ I^-0.85 over that range: the segregation flux grows far less
//    with I than r^2 z(I) I sqrt(T_bar) ~ I^0.66 says. Why this form and not a power of I: the
//    time a small grain has to fall through a hole is the collision time 1/gdot at small I (the
//    thesis' factor I, w ~ gdot d), but at large I it is bounded by the fall itself, ~sqrt(d/g), so
//    the factor I saturates at I ~ 1/A_I; A / (1 + A_I I) keeps the thesis' form as I -> 0, stays
//    finite everywhere (a power I^-0.85 diverges at the layer's base, where I -> 0) and needs one
//    constant. A_I comes from the drum (validation/fit/size_drum.py), A and C are then refitted to
//    the shear cell at that A_I (segflow calibrate --fix A_I=...). The thesis set has A_I = 0.
// Validity: plane shear of a small tracer in large spheres, r in [0.35, 0.75] (thesis; the DEM fit
// covers 0.5-1), I in [0.1, 1.4]; A_I from drum flows with mid-layer I 0.30-0.57.
#include "models/closure.hpp"
#include "models/closure_checks.hpp"
#include "models/rheology_terms.hpp"

namespace segflow {
namespace {

class RheologySizeClosure final : public Closure {
 public:
  RheologySizeClosure(const ParamValues& p, const ClosureContext& ctx)
      : m_(*ctx.mixture), term_(*ctx.mixture, ctx.rheology, RheologySizeTerm::Constants::from(p), WetCorrection{}) {}
  double w_s(const FlowState& s) const override { return term_.w_s(s); }
  bool has_dws_dc() const override { return true; }
  double dws_dc(const FlowState&) const override { return 0.0; }
  std::vector<std::string> validity_warnings(const FlowState& s) const override {
    std::vector<std::string> out;
    term_.check(s, "rheology-size", out);
    check_single_property(m_, false, "rheology-size", out);
    if (m_.wet()) out.push_back("rheology-size: the mixture is wet; the `rheology` family applies z_adj (Ch. 7)");
    return out;
  }
  std::vector<std::string> terms() const override { return {"size: rheology-size (Eq. 6-9), " + term_.summary()}; }

 private:
  Mixture m_;
  RheologySizeTerm term_;
};

const ClosureRegistry::Registration registration({
    "rheology-size",
    "size segregation from the rheology: free fall limited by collisions, temperature and percolation (Liu & McCarthy 2018)",
    "w_s = sqrt(g_n d_l) A/(1 + A_I I) (1/lambda)^m r^2 z(I) sqrt(T_bar(I)) I [exp(-(r/L)^2) - exp(-(1/L)^2)], "
    "L = (C phi0/phi)^(1/3) - 1, lambda = (phi0/phi)^(1/3) - 1, d_l = d_large; z(I), phi(I), T_bar(I) from [rheology]",
    "Eq. 6-5...6-9 (resolved, src/physics.md §3; net passage, §8 D1)",
    "plane shear of small spheres in large ones of equal density, r = d_small/d_large in [0.35, 0.75], I in [0.1, 1.4]",
    {{"A", "-", 2.6, 0.0, 100.0, "drag correction to Stokes' law (Ch. 6: 2.6)", true},
     {"C", "-", 2.7, 1.0, 10.0, "ratio of hole size to mean radial separation (Ch. 6: 2.7)", true},
     {"phi0", "-", 0.74, 0.5, 1.0, "maximum packing fraction in lambda(phi) (Ch. 6: 0.74)", false},
     {"lambda_power", "-", 2.0, 0.0, 4.0, "exponent m of (1/lambda)^m (Eq. 6-7/6-9 print 2)", false},
     {"A_I", "-", 0.0, 0.0, 1000.0, "size term: free-fall saturation, A -> A / (1 + A_I I) (thesis: 0)", false}},
    [](const ParamValues& p, const ClosureContext& ctx) -> std::unique_ptr<Closure> {
      return std::make_unique<RheologySizeClosure>(p, ctx);
    }});

}  // namespace
}  // namespace segflow
