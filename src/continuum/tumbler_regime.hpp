// Where the tumbler's thin-layer model (src/physics.md §2.2) is stretched: Froude number outside
// the rolling regime, a layer that is not thin against the chord or the fill depth, a layer
// bottom that leaves the drum at low fill. Geometry only; closure checks live with the operator.
#pragma once
#include <string>
#include <vector>

#include "continuum/streamtube_grid.hpp"

namespace segflow {

struct TumblerRegime {
  double froude = 0.0;  // omega^2 R / g
  std::vector<std::string> warnings;  // each says what is stretched and what it means
};

TumblerRegime check_tumbler_regime(const StreamtubeGrid& grid, double gravity);

}  // namespace segflow
