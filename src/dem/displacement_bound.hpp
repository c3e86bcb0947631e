// When must the Verlet list be rebuilt? A pair left out of the list was farther apart than
// r_i + r_j + skin at the build, so the list stays valid while no pair's separation has changed by
// more than the skin, i.e. while |d_i - d_j| <= skin for the displacements d since the build.
// Two bounds of max |d_i - d_j|, each sufficient on its own, are kept in one pass:
//   2 max |d_i|            the usual test (every particle within skin/2 of where it was);
//   |hi - lo|              the diagonal of the box holding every d_i: it does not grow under a
//                          common translation, so a shear flow with one wall at rest and one at U
//                          rebuilds half as often (its displacements span [0, U t], not [-U t, U t]).
// The list is rebuilt only when both exceed the skin, so this never rebuilds more than the first.
// Analytic walls do not move, so a particle's gap to a wall changes by up to |d_i|: with walls
// the second bound also needs every |d_i| <= skin (the walls' particle lists use the same reach).
#pragma once
#include <algorithm>
#include <limits>

#include "dem/vec3.hpp"

namespace segflow::dem {

struct DisplacementBound {
  double max2 = 0.0;  // max |d|^2
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};

  void add(const Vec3& d) {
    max2 = std::max(max2, dot(d, d));
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], d[a]);
      hi[a] = std::max(hi[a], d[a]);
    }
  }
  void merge(const DisplacementBound& o) {
    max2 = std::max(max2, o.max2);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], o.lo[a]);
      hi[a] = std::max(hi[a], o.hi[a]);
    }
  }
  // True while every pair's separation has changed by at most `skin`.
  bool within(double skin, bool walls) const {
    if (!(lo.x <= hi.x)) return true;  // nothing moved or nothing added
    if (4.0 * max2 <= skin * skin) return true;
    if (walls && max2 > skin * skin) return false;
    const Vec3 w = hi - lo;
    return dot(w, w) <= skin * skin;
  }
};

}  // namespace segflow::dem
