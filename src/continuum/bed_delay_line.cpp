// Delay-line bed of the tumbler: see bed_delay_line.hpp.
#include "continuum/bed_delay_line.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace segflow {

BedDelayLine::BedDelayLine(std::vector<double> tau, std::vector<std::vector<double>> initial)
    : tau_(std::move(tau)), initial_(std::move(initial)) {
  if (initial_.size() != tau_.size()) throw std::invalid_argument("bed delay line: one initial profile per band");
  for (const auto& v : initial_)
    if (v.size() < 2) throw std::invalid_argument("bed delay line: an initial profile needs at least two samples");
  rewind(std::vector<double>(tau_.size(), 0.0));
}

void BedDelayLine::rewind(const std::vector<double>& outflow) {
  t_.assign(1, 0.0);
  c_ = outflow;
}

void BedDelayLine::record(double t, const std::vector<double>& outflow) {
  if (!(t > t_.back())) return;
  t_.push_back(t);
  c_.insert(c_.end(), outflow.begin(), outflow.end());
}

void BedDelayLine::hold(double t, const std::vector<double>& outflow) {
  t_ = {-std::numeric_limits<double>::max(), t};
  c_ = outflow;
  c_.insert(c_.end(), outflow.begin(), outflow.end());
}

double BedDelayLine::value(std::size_t k, double tq, double t, double c_out_now) const {
  const std::size_t nb = tau_.size();
  if (tq < t_.front()) {  // still material that was in the bed at t = 0
    const auto& band = initial_[k];
    const std::size_t ns = band.size();
    const double u = std::clamp(-tq / tau_[k], 0.0, 1.0) * static_cast<double>(ns - 1);
    const auto m = std::min(ns - 2, static_cast<std::size_t>(u));
    const double a = u - static_cast<double>(m);
    return (1.0 - a) * band[m] + a * band[m + 1];
  }
  const std::size_t n = t_.size();
  const double t_last = t_[n - 1], h_last = c_[(n - 1) * nb + k];
  if (tq >= t_last) {
    // Inside the current step: interpolate towards the current outflow (implicit, in the Jacobian).
    if (!(t > t_last)) return h_last;
    const double a = std::min(1.0, (tq - t_last) / (t - t_last));
    return h_last + a * (c_out_now - h_last);
  }
  const auto it = std::upper_bound(t_.begin(), t_.end(), tq);
  const std::size_t m = static_cast<std::size_t>(it - t_.begin());  // t_[m-1] <= tq < t_[m]
  const double t0 = t_[m - 1], t1 = t_[m];
  const double a = (tq - t0) / (t1 - t0);
  return (1.0 - a) * c_[(m - 1) * nb + k] + a * c_[m * nb + k];
}

void BedDelayLine::along_band(std::size_t k, double t, const std::vector<double>& s, double c_out_now,
                              std::vector<double>& out) const {
  const std::size_t nb = tau_.size();
  out.resize(s.size());
  std::size_t m = t_.size() - 1;
  for (std::size_t n = 0; n < s.size(); ++n) {
    const double tq = t - s[n];
    if (tq < t_.front() || tq >= t_[m] || m == 0) {
      out[n] = value(k, tq, t, c_out_now);
      continue;
    }
    while (m > 1 && t_[m - 1] > tq) --m;  // now t_[m-1] <= tq < t_[m]
    const double a = (tq - t_[m - 1]) / (t_[m] - t_[m - 1]);
    out[n] = (1.0 - a) * c_[(m - 1) * nb + k] + a * c_[m * nb + k];
  }
}

}  // namespace segflow
