// The tumbler's case keys (geometry, flow, numerics, output, initial layout) and what they
// resolve to: the drum section, rotation, shear rate (Eq. 3-3 unless given), layer depth delta0,
// grid size and IS boxes. Every bad value fails here, naming its key.
#pragma once
#include <memory>
#include <string>

#include "continuum/layer_exchange.hpp"
#include "measure/tumbler_boxes.hpp"

namespace segflow {

class Case;
class Schema;
struct Mixture;

void declare_tumbler_keys(Schema& s);

struct TumblerSettings {
  DrumSection sec;
  double omega = 0.0;                         // rad/s
  double theta = 0.0, theta_s = 0.0;          // rad: dynamic and static angles of repose
  double packing = 0.0;                       // solid fraction for the lithostatic pressure
  double shear_rate = 0.0;                    // 1/s
  bool shear_rate_given = false;              // false: Eq. 3-3
  double delta0 = 0.0;                        // m, L sqrt(omega / gamma_dot)
  LayerExchange::Kind exchange = LayerExchange::ThinLayer;  // flow.layer_exchange (physics.md §8 D2)
  std::string exchange_note;                  // non-empty: why the default exchange fell back to thin-layer
  std::size_t cells_along = 0, cells_across = 0;
  double max_step = 0.0;                      // s, one revolution / numerics.history_per_revolution
  std::string initial_state, layout;
  std::shared_ptr<const TumblerBoxGrid> boxes;
};

// Throws InputError naming the key on any inconsistent value.
TumblerSettings read_tumbler_settings(const Case& c, const Mixture& mix);

}  // namespace segflow
