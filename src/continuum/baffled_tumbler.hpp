// The baffled drum (issue 13 §2, physics.md §8 D4): the tumbler of tumbler.hpp with one radial
// baffle of geometry.baffle_length x R turning with the drum. The baffle's kinematics
// (baffle_kinematics.hpp, validation/baffle/continuum/DERIVATION.md) make the layer flow
// time-periodic with the period of one revolution; the operator, the bed's delay line, the
// closures and the IS boxes are the tumbler's own. The solution is periodic, not steady:
// baffle_periodic.hpp integrates it to its periodic state (no Newton steady solve).
//
// Case keys: the tumbler's, plus geometry.baffle_length, geometry.baffle_angle,
// numerics.periodic_tol, numerics.max_periods, output.phase_bins, output.layer_storage,
// numerics.layer_storage_cells, geometry.baffle_thickness and geometry.baffle_carries_load.
#pragma once
#include <memory>
#include <mutex>

#include "continuum/baffle_kinematics.hpp"
#include "continuum/tumbler.hpp"

namespace segflow {

struct BaffleSettings {
  BaffleSpec spec;
  double periodic_tol = 1e-4;  // max |c(t + T) - c(t)| of a periodic state
  long max_periods = 200;
  long phase_bins = 12;
  bool layer_storage = false;  // also solve the layer-storage model (baffle_layer_storage.hpp) and report it
  long storage_cells = 48;
  double plate_thickness = 0.0;  // m, geometry.baffle_thickness (the storage model's plate)
  bool plate_load = false;       // geometry.baffle_carries_load (the storage model's plate load)
};

class BaffledTumblerProblem final : public TumblerProblem {
 public:
  explicit BaffledTumblerProblem(const ProblemInputs& in);
  BaffledTumblerProblem(const ProblemInputs& in, TumblerSettings settings, BaffleSettings baffle);

  std::string name() const override { return "tumbler_baffle"; }
  double period() const override { return kin_->period(); }
  FvSystem* steady_system() override { return nullptr; }
  std::string steady_unavailable() const override {
    return "the baffle makes the flow time-periodic: the drum has a periodic state, not a steady one";
  }
  double newton_warmup() const override { return 0.0; }
  nlohmann::json regime() const override;
  std::unique_ptr<ContinuumProblem> at_resolution(std::size_t n) const override;

  const BaffleKinematics& kinematics() const { return *kin_; }
  // The layer-storage model's periodic kinematics (baffle_layer_storage.hpp), solved once.
  nlohmann::json layer_storage() const;
  const BaffleSettings& baffle() const { return baffle_; }

 private:
  BaffledTumblerProblem(const ProblemInputs& in, const TumblerSettings& settings);

  BaffleSettings baffle_;
  std::shared_ptr<const BaffleKinematics> kin_;
  mutable std::once_flag storage_once_;
  mutable nlohmann::json storage_;
};

void declare_baffle_keys(Schema& s);
BaffleSettings read_baffle_settings(const Case& c, const TumblerSettings& t);

}  // namespace segflow
