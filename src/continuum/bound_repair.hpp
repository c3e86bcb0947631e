// Conservative repair of bound violations after a time step. The semi-discrete scheme keeps
// 0 <= c <= 1 (LED reconstruction, clipped Godunov flux), but BDF steps can overshoot by up to
// the local error tolerance. Cells outside [0, 1] are set to the bound and the excess or deficit
// is exchanged with the cells of their stencil in proportion to the room (or mass) each has, so
// total species mass is unchanged to round-off. Whatever a stencil cannot absorb is spread over
// the whole domain the same way.
#pragma once
#include <vector>

#include "time/fv_system.hpp"

namespace segflow {

struct RepairReport {
  long cells = 0;              // cells that were outside [0, 1]
  double max_violation = 0.0;  // largest distance outside [0, 1] before the repair
};

// Violations below `tolerance` (round-off) are left alone. Returns what was repaired.
RepairReport repair_bounds(std::vector<double>& c, const std::vector<double>& weights, const SparsityPattern& stencil,
                           double tolerance = 1e-13);

}  // namespace segflow
