// Intensity of segregation (Eq. 3-20) and automatic detection of the flat part of IS(t) (§5).
// Shared by the continuum and the DEM so that both measure on the same boxes the same way.
#pragma once
#include <vector>

namespace segflow {

struct Intensity {
  double IS = 0.0;          // [1/(N-1) sum (C_i - <C>)^2]^(1/2)
  double normalized = 0.0;  // IS / sqrt(<C>(1 - <C>))
  double mean = 0.0;        // <C>
};
Intensity intensity_of_segregation(const std::vector<double>& box_concentrations);

struct Plateau {
  bool found = false;
  double t_start = 0.0, t_end = 0.0;  // s, the detected flat window
  double mean = 0.0, stddev = 0.0;    // of the samples in the window
  long samples = 0;
};
// Finds the flat tail of a (possibly noisy, possibly non-uniformly sampled) series with the
// MSER rule (White 1997) on a uniform resampling: the truncation point d minimises
// var(x[d:]) / (n - d)^2, searched over the first half of the record.
Plateau detect_plateau(const std::vector<double>& t, const std::vector<double>& x, int resample = 200);

}  // namespace segflow
