// Tumbler case keys: see tumbler_settings.hpp.
#include "continuum/tumbler_settings.hpp"

#include <cmath>
#include <stdexcept>

#include "continuum/layer_angle.hpp"
#include "continuum/regime_checks.hpp"
#include "core/case.hpp"
#include "core/resource_budget.hpp"
#include "models/mixture.hpp"

namespace segflow {
namespace {
constexpr double kDeg = M_PI / 180.0;
// flow.angle_law = mu-of-I: theta from the layer's mu(I) balance (continuum/layer_angle.hpp).
void solve_dynamic_angle(const Case& c, double d, double g, TumblerSettings& s) {
  for (const char* k : {"flow.dynamic_angle", "flow.shear_rate"})
    if (c.given(k)) c.fail(k, "is solved with flow.angle_law = \"mu-of-I\"; leave it out or use angle_law = \"given\"");
  if (!c.given("flow.mu_0")) c.fail("flow.mu_0", "flow.angle_law = \"mu-of-I\" needs flow.mu_0 (mu of the layer at I = 0)");
  LayerAngleInputs in;
  in.omega = s.omega;
  in.L = s.sec.L;
  in.d = d;
  in.g = g;
  in.packing = s.packing;
  in.theta_s = s.theta_s;
  in.M = c.real("flow.M");
  in.mu_0 = c.real("flow.mu_0");
  in.mu_slope = c.real("flow.mu_slope");
  try {
    s.theta = solve_layer_angle(in).theta;
  } catch (const std::domain_error& e) {
    c.fail("flow.rpm", std::string("flow.angle_law = \"mu-of-I\" (flow.mu_0, flow.mu_slope): ") + e.what());
  }
}

}  // namespace

void declare_tumbler_keys(Schema& s) {
  s.add(real_key("geometry.diameter", "m", 0.15, 0.0, 100.0, "drum diameter 2R (thesis: 15 cm, §3.3.1)", true));
  s.add(real_key("geometry.fill", "-", 0.5, 0.05, 0.95, "filled area fraction f = (Theta - sin Theta)/(2 pi) of the cross-section"));
  s.add_table_doc("flow", "Rotation and the flowing layer (Khakhar-McCarthy-Ottino thin layer).");
  s.add(real_key("flow.rpm", "1/min", 12.0, 0.0, 1000.0, "rotation rate (thesis: 3-18 RPM)", true));
  s.add(real_key("flow.dynamic_angle", "deg", 28.0, 0.0, 89.0, "dynamic angle of repose theta (g_n = g cos theta)", true));
  s.add(real_key("flow.static_angle", "deg", 24.0, 0.0, 89.0, "static angle of repose theta_s (Eq. 3-3)"));
  s.add(real_key("flow.shear_rate", "1/s", std::nullopt, 0.0, 1e5, "layer shear rate; unset: Eq. 3-3 from the angles", true));
  s.add(real_key("flow.M", "-", 1.36, 0.0, 100.0, "constant M of Eq. 3-3 (Chou & Lee)", true));
  s.add(string_key("flow.angle_law", std::string("given"), {"given", "mu-of-I"},
                   "dynamic angle: given = flow.dynamic_angle at every RPM; mu-of-I = solved from the layer's balance "
                   "tan theta = flow.mu_0 + flow.mu_slope I_mid with Eq. 3-3 and delta0 = L sqrt(omega/gamma_dot), so the "
                   "shear rate rises with RPM (continuum/layer_angle.hpp)"));
  s.add(real_key("flow.mu_0", "-", std::nullopt, 0.0, 10.0, "mu(I) = mu_0 + mu_slope I of the layer (flow.angle_law = mu-of-I)"));
  s.add(real_key("flow.mu_slope", "-", 0.281, 0.0, 10.0,
                 "d mu / d I of the layer (mu-of-I); default: segflow's DEM shear cell, mu_core against I over the 7 "
                 "confined runs of validation/fit/dem (I = 0.06-0.64), validation/matrix/NOTES.md"));
  s.add(string_key("flow.layer_exchange", std::string("mass-consistent"), {"thin-layer", "mass-consistent", "balanced-depth"},
                   "layer-bed exchange (physics.md §8 D2, continuum/layer_exchange.hpp; default: the one the DEM regression matrix "
                   "favours, validation/matrix/NOTES.md): thin-layer = KMO omega x through "
                   "y = -delta, one shear rate; mass-consistent = the layer's bottom stream function equals the bed's "
                   "solid-body one, shear rate gamma_dot s_b/(1 - xi^2) along the layer, bed bands of geometric area; "
                   "balanced-depth = the same bottom stream function at the layer's own shear rate, the depth from "
                   "gamma_dot delta^2/2 = -psi_b (inside the drum at every fill; capped by the thin-layer ellipse, "
                   "i.e. mass-consistent, where fill > 1/2 makes it deeper)"));
  s.add(real_key("flow.packing_fraction", "-", 0.55, 0.3, 0.74, "solid fraction for the lithostatic layer pressure"));
  s.add(int_key("numerics.cells_along", std::nullopt, 4, 100000,
                "layer columns along the surface (equal widths in xi = x/L); a multiple of 2 x cells_across, so that every "
                "streamtube meets the layer bottom at a column face; unset: 2 x cells_across (finer columns barely "
                "change the steady IS, validation/tumbler/NOTES.md)"));
  s.add(int_key("numerics.cells_across", 28, 2, 4000,
                "streamtubes across the layer (cells across it at xi = 0, of equal thickness there)"));
  s.add(int_key("numerics.history_per_revolution", 50, 4, 1000000,
                "largest step = one revolution / this; sets how finely the bed's delay history is sampled in time"));
  s.add_table_doc("output", "What is measured and written.");
  s.add(real_key("output.box_size", "m", 0.01, 0.0, 100.0, "side of the square IS boxes (measure/tumbler_boxes.hpp)", true));
  s.add(string_key("initial.layout", std::string("horizontal"), {"horizontal", "radial", "halves"},
                   "shape of a segregated/inverted start: horizontal (species 1 above a line parallel to the surface), "
                   "radial (species 1 on the outer orbits, species 2 on the inner ones: a steady state of pure transport), "
                   "halves (species 1 upstream of a normal to the surface)"));
}

TumblerSettings read_tumbler_settings(const Case& c, const Mixture& mix) {
  TumblerSettings s;
  s.sec = DrumSection::from_fill(0.5 * c.real("geometry.diameter"), c.real("geometry.fill"));
  s.omega = 2.0 * M_PI * c.real("flow.rpm") / 60.0;
  s.theta = c.real("flow.dynamic_angle") * kDeg;
  s.theta_s = c.real("flow.static_angle") * kDeg;
  s.packing = c.real("flow.packing_fraction");
  const double d = mix.d_mean(mix.c0), g = mix.g;
  s.shear_rate_given = c.given("flow.shear_rate");
  if (c.str("flow.angle_law") == "mu-of-I") solve_dynamic_angle(c, d, g, s);
  if (s.shear_rate_given) {
    s.shear_rate = c.real("flow.shear_rate");
  } else {
    if (!(s.theta > s.theta_s))
      c.fail("flow.dynamic_angle", "Eq. 3-3 needs the dynamic angle above flow.static_angle (" + fmt_sig(s.theta_s / kDeg) +
                                       " deg); or give flow.shear_rate (1/s)");
    s.shear_rate = c.real("flow.M") * std::sqrt(g * std::sin(s.theta - s.theta_s) / (d * std::cos(s.theta_s)));  // Eq. 3-3
  }
  s.delta0 = s.sec.L * std::sqrt(s.omega / s.shear_rate);
  const double depth = s.sec.R - s.sec.h;  // deepest point of the fill below the surface
  if (!(s.delta0 < depth))
    c.fail(s.shear_rate_given ? "flow.shear_rate" : "flow.rpm",
           "the flowing layer (delta0 = L sqrt(omega/gamma_dot) = " + fmt_sig(s.delta0) + " m) would be deeper than the fill (" +
               fmt_sig(depth) + " m): lower the rotation rate, raise the shear rate or the fill");

  s.exchange = LayerExchange::parse(c.str("flow.layer_exchange"));
  const long ny = c.integer("numerics.cells_across");
  const long nx = c.given("numerics.cells_along") ? c.integer("numerics.cells_along") : 2 * ny;
  if (nx % (2 * ny) != 0)
    c.fail("numerics.cells_along",
           "must be a multiple of 2 x numerics.cells_across = " + std::to_string(2 * ny) +
               " (every streamtube must meet the layer bottom at a column face), got " + std::to_string(nx));
  // Measured 2.9-4.0 kB per layer cell in a full run (grid, bed history, Jacobian, KLU), with
  // about nx ny / 2 layer cells: refuse what cannot fit before allocating (core/resource_budget).
  require_memory(c, c.given("numerics.cells_along") ? "numerics.cells_along" : "numerics.cells_across",
                 4e3 * 0.5 * static_cast<double>(nx) * static_cast<double>(ny), "streamtube grid and its solver");
  s.cells_along = static_cast<std::size_t>(nx);
  s.cells_across = static_cast<std::size_t>(ny);
  if (s.exchange == LayerExchange::MassConsistent) {
    const double a0 = s.delta0 / s.sec.L;
    const double xc = a0 < 1.0 ? LayerExchange(s.exchange, a0, s.sec.h / s.sec.L).xi_clipped() : 0.0;
    const std::string why = a0 < 1.0 ? "the layer ellipse leaves the drum at |xi| = " + fmt_sig(xc) + ", inside the outermost streamtube"
                                     : "delta0/L = " + fmt_sig(a0) + " is not below 1";
    if (!(xc > 1.0 - 1.0 / static_cast<double>(ny))) {
      // Asked for: refuse. The default: fall back to the thin layer, and say so in the run's warnings.
      if (c.given("flow.layer_exchange"))
        c.fail("flow.layer_exchange", "mass-consistent: " + why + "; lower numerics.cells_across or use thin-layer");
      s.exchange = LayerExchange::ThinLayer;
      s.exchange_note = "flow.layer_exchange: the default mass-consistent exchange is not possible here (" + why +
                        "): the thin-layer exchange is used";
    }
  }
  s.max_step = (2.0 * M_PI / s.omega) / static_cast<double>(c.integer("numerics.history_per_revolution"));
  s.initial_state = c.str("initial.state");
  s.layout = c.str("initial.layout");
  // The box grid costs time in proportion to the squares it tiles (a 100 m drum in 1 cm boxes
  // took minutes): count them first.
  const double a = c.real("output.box_size"), fill_area = s.sec.area();
  require_at_most(c, "output.box_size", fill_area / (a * a), 1e5, "IS boxes",
                  "give output.box_size >= " + fmt_sig(std::sqrt(fill_area / 1e5)) + " m for this drum");
  try {
    s.boxes = std::make_shared<const TumblerBoxGrid>(s.sec, a);
  } catch (const std::invalid_argument& e) {
    c.fail("output.box_size", e.what());
  }
  return s;
}

}  // namespace segflow
