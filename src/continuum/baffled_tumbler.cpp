// The baffled drum: see baffled_tumbler.hpp.
#include "continuum/baffled_tumbler.hpp"

#include <cmath>

#include "continuum/baffle_layer_storage.hpp"
#include "continuum/regime_checks.hpp"
#include "core/case.hpp"

namespace segflow {
namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr int kRegimeAngles = 720;  // half-degree scan of one revolution for the cut statistics

void declare_all_keys(Schema& s) {
  declare_tumbler_keys(s);
  declare_baffle_keys(s);
}
}  // namespace

void declare_baffle_keys(Schema& s) {
  s.add(real_key("geometry.baffle_length", "-", 0.5, 0.05, 1.0,
                 "radial baffle from the wall inwards, as a fraction of the drum radius R (as the DEM's tumbler.baffle_length)"));
  s.add(real_key("geometry.baffle_angle", "deg", 0.0, 0.0, 360.0,
                 "baffle angle at t = 0, from the bottom of the drum in the direction of rotation (the DEM's phase angle)"));
  s.add(real_key("numerics.periodic_tol", "-", 1e-4, 1e-12, 0.1,
                 "periodic state: max |c(t + T) - c(t)| over one revolution T below this (layer cells and bed bands)"));
  s.add(int_key("numerics.max_periods", 200, 1, 100000, "give up the periodic search after this many revolutions"));
  s.add(int_key("output.phase_bins", 12, 1, 3600, "bins of the baffle angle for the phase-resolved IS (the DEM's tumbler.phase_bins)"));
  s.add(bool_key("output.layer_storage", false,
                 "also solve the time-varying layer-storage model (the baffle as weir / gate / wall; validation/baffle/STORAGE.md) "
                 "to its periodic state and report its phase-binned depth, flux and surface under periodic.layer_storage "
                 "(kinematics only: the segregation runs on the quasi-steady layer)"));
  s.add(real_key("geometry.baffle_thickness", "m", 0.0, 0.0, 0.1,
                 "the plate's thickness, for the layer-storage model only (it obstructs its line +- half of it; the DEM's "
                 "baffle is a row of particles of the particle diameter)"));
  s.add(int_key("numerics.layer_storage_cells", 48, 8, 4000, "cells along the chord of the layer-storage model"));
  s.add(bool_key("geometry.baffle_carries_load", false,
                 "layer-storage model only: the plate lifts what its wall held at the upstream end out of the layer, up to a heap "
                 "at flow.static_angle on it, and spills it over its tip as it tilts (validation/baffle/STORAGE.md; off by "
                 "default: against the DEM it changes nothing at fill 0.5 and little at fill 0.345, not for the better)"));
}

BaffleSettings read_baffle_settings(const Case& c, const TumblerSettings& t) {
  BaffleSettings b;
  b.spec.length = c.real("geometry.baffle_length") * t.sec.R;
  b.spec.angle0 = c.real("geometry.baffle_angle") * kDeg;
  b.spec.theta = t.theta;
  b.spec.omega = t.omega;
  b.periodic_tol = c.real("numerics.periodic_tol");
  b.max_periods = c.integer("numerics.max_periods");
  b.phase_bins = c.integer("output.phase_bins");
  b.layer_storage = c.boolean("output.layer_storage");
  b.storage_cells = c.integer("numerics.layer_storage_cells");
  b.plate_thickness = c.real("geometry.baffle_thickness");
  b.plate_load = c.boolean("geometry.baffle_carries_load");
  if (b.layer_storage && !(t.theta > t.theta_s))
    c.fail("flow.static_angle", "output.layer_storage: the layer's slope law (Eq. 3-3) needs flow.static_angle below flow.dynamic_angle (" +
                                    fmt_sig(t.theta / kDeg) + " deg)");
  return b;
}

BaffledTumblerProblem::BaffledTumblerProblem(const ProblemInputs& in)
    : BaffledTumblerProblem(in, read_tumbler_settings(*in.c, *in.mixture)) {}

BaffledTumblerProblem::BaffledTumblerProblem(const ProblemInputs& in, const TumblerSettings& settings)
    : BaffledTumblerProblem(in, settings, read_baffle_settings(*in.c, settings)) {}

BaffledTumblerProblem::BaffledTumblerProblem(const ProblemInputs& in, TumblerSettings settings, BaffleSettings baffle)
    : TumblerProblem(in, std::move(settings)),
      baffle_(baffle),
      kin_(std::make_shared<const BaffleKinematics>(grid(), baffle_.spec)) {
  set_layer_flow(kin_);
}

std::unique_ptr<ContinuumProblem> BaffledTumblerProblem::at_resolution(std::size_t n) const {
  const std::size_t per = settings().cells_along / (2 * settings().cells_across);
  if (n < 2) return nullptr;
  TumblerSettings s = settings();
  s.cells_across = n;
  s.cells_along = 2 * n * per;
  ProblemInputs in = inputs();
  in.warnings.clear();
  return std::make_unique<BaffledTumblerProblem>(in, std::move(s), baffle_);
}

nlohmann::json BaffledTumblerProblem::regime() const {
  nlohmann::json j = TumblerProblem::regime();
  // How much of a revolution the plate spends inside the layer, and how deep it reaches.
  int inside = 0, full = 0;
  double deepest = 0.0;
  for (int k = 0; k < kRegimeAngles; ++k) {
    const BaffleCut c = kin_->cut(2.0 * M_PI * (k + 0.5) / kRegimeAngles);
    inside += c.depth_fraction > 0.0;
    full += c.full;
    deepest = std::max(deepest, c.depth_fraction);
  }
  j["baffle_length_m"] = baffle_.spec.length;
  j["baffle_period_s"] = kin_->period();
  j["baffle_in_layer_fraction_of_period"] = static_cast<double>(inside) / kRegimeAngles;
  j["baffle_full_cut_fraction_of_period"] = static_cast<double>(full) / kRegimeAngles;
  j["baffle_max_depth_fraction"] = deepest;
  return j;
}

nlohmann::json BaffledTumblerProblem::layer_storage() const {
  std::call_once(storage_once_, [&] {
    LayerStorageSpec s;
    s.sec = settings().sec;
    s.theta = settings().theta;
    s.theta_s = settings().theta_s;
    s.omega = settings().omega;
    s.shear_rate = settings().shear_rate;
    s.baffle = baffle_.spec;
    s.cells = static_cast<int>(baffle_.storage_cells);
    s.plate_thickness = baffle_.plate_thickness;
    s.plate_load = baffle_.plate_load;
    LayerStorageOptions o;
    o.bins = baffle_.phase_bins;
    storage_ = layer_storage_json(LayerStorageModel(s).run_periodic(o));
  });
  return storage_;
}

namespace {
const GeometryRegistry::Registration registration({
    "tumbler_baffle",
    "rotating drum with one radial baffle turning with it: the tumbler's layer, bed and closures, the layer flow "
    "time-periodic where the baffle cuts it; solved to its periodic state (validation/baffle/continuum/DERIVATION.md)",
    declare_all_keys,
    [](const ProblemInputs& in) -> std::unique_ptr<ContinuumProblem> { return std::make_unique<BaffledTumblerProblem>(in); }});
}  // namespace

}  // namespace segflow
