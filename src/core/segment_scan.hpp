// Where a straight segment (a baffle plate) lies inside a band (the flowing layer): the segment
// sampled at evenly spaced points, the extent of those inside. One definition for the continuum
// drum's cut (continuum/baffle_kinematics.cpp) and the DEM's measured one (dem tumbler phase.cpp),
// so the two are compared on the same footing.
#pragma once
#include <algorithm>
#include <cmath>

namespace segflow {

struct SegmentBandScan {
  int n = 0;                                // samples inside the band
  double x_from = 0.0, x_to = 0.0;          // their x range (meaningful when n > 0)
  double y_lo = INFINITY, y_hi = -INFINITY;  // their y range
  double x_sum = 0.0;                        // for their mean x: x_sum / n
};

// Samples (x0, y0) -> (x1, y1) at samples + 1 points, both ends included; `inside(x, y)` says
// whether a point is in the band (it may also record what it sees of the others).
template <class Inside>
SegmentBandScan scan_segment(double x0, double y0, double x1, double y1, int samples, Inside&& inside) {
  SegmentBandScan s;
  for (int k = 0; k <= samples; ++k) {
    const double a = static_cast<double>(k) / samples;
    const double x = x0 + a * (x1 - x0), y = y0 + a * (y1 - y0);
    if (!inside(x, y)) continue;
    s.x_from = s.n == 0 ? x : std::min(s.x_from, x);
    s.x_to = s.n == 0 ? x : std::max(s.x_to, x);
    s.y_lo = std::min(s.y_lo, y);
    s.y_hi = std::max(s.y_hi, y);
    s.x_sum += x;
    ++s.n;
  }
  return s;
}

}  // namespace segflow
