// Checks on the tumbler's streamtube grid shared by the test groups (continuum/, matrix/).
#pragma once
#include <cmath>
#include <cstddef>

#include "continuum/streamtube_grid.hpp"

namespace segflow::test {

// The layer cell with the largest net outflow of the discrete flow (right face - left face -
// bottom inflow), relative to omega L: zero to round-off for a divergence-free flow.
struct CellDivergence {
  double worst = 0.0;
  std::size_t i = 0, j = 0;
};

inline CellDivergence worst_divergence(const StreamtubeGrid& g) {
  const double scale = g.omega() * g.section().L;
  const auto& U = g.face_flux();
  CellDivergence d;
  for (std::size_t i = 0; i < g.cells_along(); ++i)
    for (std::size_t j = 0; j < g.cells_per_column()[i]; ++j) {
      const std::size_t n = g.cell(i, j), lf = g.left_face()[n], rf = g.right_face()[n];
      const double out = (rf == StreamtubeGrid::kNone ? 0.0 : U[rf]) - (lf == StreamtubeGrid::kNone ? 0.0 : U[lf]) -
                         (j == 0 ? g.bottom_flux()[i] : 0.0);
      if (std::abs(out) / scale > d.worst) d = {std::abs(out) / scale, i, j};
    }
  return d;
}

}  // namespace segflow::test
