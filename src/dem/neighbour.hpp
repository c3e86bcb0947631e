// Neighbour search: a cell list rebuilt into a Verlet pair list (half list, i < j, sorted by
// (i, j)) that holds every pair closer than r_i + r_j + reach. The sorted order is what makes the
// force sums reproducible and lets contact history be carried across rebuilds by a merge.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace segflow::dem {

struct PhaseProfile;

// Loops shorter than this run serially: for a handful of particles an OpenMP fork/join costs
// more than the work (and results do not depend on the thread count either way).
inline constexpr std::size_t kParallelMin = 256;
// Streaming loops over particles (integration, displacement check) do a few flops per particle:
// threads pay off only for large systems, below this a barrier costs more than the loop.
inline constexpr std::size_t kParallelStream = 50000;

struct Domain {
  Vec3 lo, hi;  // box, m: the cell-grid extent, and the period of each periodic axis
  std::array<bool, 3> periodic{false, false, false};
  Vec3 length() const { return hi - lo; }
};

// x_j - x_i with the minimum-image convention on periodic axes (positions wrapped into the box).
inline Vec3 min_image(const Domain& d, Vec3 s) {
  for (int a = 0; a < 3; ++a) {
    if (!d.periodic[a]) continue;
    const double L = d.hi[a] - d.lo[a];
    if (s[a] > 0.5 * L) s[a] -= L;
    else if (s[a] < -0.5 * L) s[a] += L;
  }
  return s;
}

struct NeighbourList {
  std::vector<std::uint32_t> pi, pj;    // pair k = (pi[k], pj[k]), sorted, pi < pj
  std::vector<std::uint32_t> start;     // pairs with first particle i: [start[i], start[i+1])
  std::vector<std::uint32_t> jstart;    // pairs with second particle j: jpairs[jstart[j] ..]
  std::vector<std::uint32_t> jpairs;    //   (ascending first particle)
  std::size_t size() const { return pi.size(); }

  // `body[i]` = -1 for a free particle; particles sharing another value (all frozen ones, or one
  // prescribed group) never move relative to each other, so their pairs are left out.
  void build(const Domain& dom, const std::vector<Vec3>& x, const std::vector<double>& r,
             const std::vector<std::int32_t>& body, double reach, int threads = 1,
             PhaseProfile* prof = nullptr);  // prof: per-phase work (dem/phase_profile.hpp)
  void index_by_first(std::size_t n);   // fills start from pi
  void index_by_second(std::size_t n);  // fills jstart/jpairs from pj

 private:
  std::array<int, 3> grid_{0, 0, 0};  // cached cell stencil of the last grid
  std::array<bool, 3> grid_periodic_{false, false, false};
  std::vector<std::uint32_t> nb_start_, nb_cells_;
  // Scratch of build(), kept so that a rebuild in the steady state allocates nothing.
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_list_, fill_;
  // Position, radius and body of each particle in cell order: the candidate scan of a build reads
  // each neighbour cell as one contiguous run instead of gathering particles from all over x.
  struct Packed {
    double x, y, z, r;
  };
  std::vector<Packed> packed_;
  std::vector<std::int32_t> packed_body_;
  // Scanned pairs (lower, higher index) of one thread. A cache line each: the two threads'
  // push_backs write their vectors' end pointers, which shared one line when the vectors were
  // adjacent (false sharing; the scan's CPU at two threads was 1.6x one thread's).
  struct alignas(64) ThreadPairs {
    std::vector<std::uint32_t> lo, hi;
  };
  std::vector<ThreadPairs> tp_;
  void sort_pairs(std::size_t n, int nthreads, PhaseProfile* prof);  // pi, pj, start from tp_
};

}  // namespace segflow::dem
