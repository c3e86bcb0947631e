// Work units of an MPI sweep: contiguous, in grid order, covering every point once, whole lines
// along the last axis when there are enough of them, and each unit's sub-grid holding exactly its
// points' values.
#include <gtest/gtest.h>

#include "parallel/mpi_sweep.hpp"
#include "parallel/sweep_units.hpp"

using namespace segflow;
using namespace segflow::parallel;

namespace {

void expect_partition(const std::vector<SweepAxis>& axes, std::size_t min_units) {
  const auto units = sweep_units(axes, min_units);
  SweepTable grid;
  grid.axes = axes;
  std::size_t total = 1;
  for (const auto& a : axes) total *= a.values.size();
  std::size_t at = 0;
  for (const auto& u : units) {
    ASSERT_EQ(u.begin, at);
    ASSERT_GT(u.end, u.begin);
    SweepTable sub;
    sub.axes = u.axes;
    for (std::size_t k = u.begin; k < u.end; ++k) EXPECT_EQ(sub.values(k - u.begin), grid.values(k)) << k;
    at = u.end;
  }
  EXPECT_EQ(at, total);
  EXPECT_GE(units.size(), std::min(min_units, total));
}

}  // namespace

TEST(SweepUnits, WholeLinesWhenThereAreEnough) {
  const std::vector<SweepAxis> axes = {{"a", {"1", "2", "3", "4", "5", "6", "7", "8"}}, {"b", {"x", "y", "z"}}};
  const auto units = sweep_units(axes, 8);
  ASSERT_EQ(units.size(), 8u);
  for (const auto& u : units) EXPECT_EQ(u.end - u.begin, 3u);
  expect_partition(axes, 8);
}

TEST(SweepUnits, LinesAreCutWhenTooFew) {
  expect_partition({{"a", {"1", "2"}}, {"b", {"1", "2", "3", "4", "5", "6", "7"}}}, 8);
  expect_partition({{"w", {"1", "2", "3", "4", "5", "6", "7", "8", "9", "10", "11"}}}, 4);
  expect_partition({{"w", {"1", "2", "3"}}}, 8);  // never below one point per unit
  EXPECT_EQ(sweep_units({{"w", {"1", "2", "3"}}}, 8).size(), 3u);
}
