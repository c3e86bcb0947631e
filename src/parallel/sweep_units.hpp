// How a sweep grid is cut into work units for MPI ranks: each unit is a contiguous run of points
// along the last --vary axis (the fastest index of the row-major grid), so that a rank runs a
// whole line, or a contiguous piece of one, in order: continuation from a neighbour's solution
// stays possible inside a unit, and the units' rows, concatenated in unit order, are the serial CSV.
#pragma once
#include <cstddef>
#include <vector>

#include "continuum/sweep.hpp"

namespace segflow::parallel {

struct SweepUnit {
  std::size_t begin = 0, end = 0;  // point indices [begin, end) of the full grid
  std::vector<SweepAxis> axes;     // the sub-grid: one value per leading axis, a range of the last
};

// Whole lines when there are at least `min_units` of them; otherwise each line is cut into
// nearly equal pieces so that there are at least `min_units` units (never below one point).
std::vector<SweepUnit> sweep_units(const std::vector<SweepAxis>& axes, std::size_t min_units);

}  // namespace segflow::parallel
