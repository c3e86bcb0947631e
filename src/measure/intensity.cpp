#include "measure/intensity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace segflow {

Intensity intensity_of_segregation(const std::vector<double>& C) {
  if (C.size() < 2) throw std::invalid_argument("the intensity of segregation needs at least 2 boxes");
  Intensity r;
  for (double x : C) r.mean += x;
  r.mean /= static_cast<double>(C.size());
  double s = 0.0;
  for (double x : C) s += (x - r.mean) * (x - r.mean);
  r.IS = std::sqrt(s / static_cast<double>(C.size() - 1));
  const double scale = std::sqrt(std::max(0.0, r.mean * (1.0 - r.mean)));
  r.normalized = scale > 0 ? r.IS / scale : 0.0;
  return r;
}

Plateau detect_plateau(const std::vector<double>& t, const std::vector<double>& x, int resample) {
  Plateau p;
  if (t.size() != x.size() || t.size() < 3 || !(t.back() > t.front())) return p;
  // Uniform resampling by linear interpolation: non-uniform CVODE steps must not weight the tail.
  const int n = std::max(resample, 10);
  std::vector<double> tu(n), xu(n);
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    tu[i] = t.front() + (t.back() - t.front()) * i / (n - 1);
    while (k + 2 < t.size() && t[k + 1] < tu[i]) ++k;
    const double a = (tu[i] - t[k]) / std::max(t[k + 1] - t[k], 1e-300);
    xu[i] = x[k] + std::clamp(a, 0.0, 1.0) * (x[k + 1] - x[k]);
  }
  // MSER over suffixes: running sums from the end.
  double best = INFINITY;
  int best_d = 0;
  double s = 0.0, s2 = 0.0;
  std::vector<double> score(n, INFINITY);
  for (int d = n - 1; d >= 0; --d) {
    s += xu[d];
    s2 += xu[d] * xu[d];
    const int m = n - d;
    if (m < 5) continue;
    const double var = std::max(0.0, s2 / m - (s / m) * (s / m));
    score[d] = var / (static_cast<double>(m) * m);
  }
  for (int d = 0; d <= n / 2; ++d)
    if (score[d] < best) { best = score[d]; best_d = d; }
  double mean = 0.0, var = 0.0;
  const int m = n - best_d;
  for (int i = best_d; i < n; ++i) mean += xu[i];
  mean /= m;
  for (int i = best_d; i < n; ++i) var += (xu[i] - mean) * (xu[i] - mean);
  var /= std::max(m - 1, 1);
  p.found = true;
  p.t_start = tu[best_d];
  p.t_end = tu[n - 1];
  p.mean = mean;
  p.stddev = std::sqrt(var);
  p.samples = m;
  return p;
}

}  // namespace segflow
