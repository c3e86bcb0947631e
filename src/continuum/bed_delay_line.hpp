// The tumbler's bed as a delay line per band (src/physics.md §2.2): material that leaves the
// layer through the outflow face of band k re-enters at the mirror face after the arc time
// tau_k, unchanged (solid-body rotation). The inflow concentration is the recorded outflow at
// t - tau, linearly interpolated in time between accepted steps. No grid carries the bed, so it
// adds no numerical diffusion; the interpolation error is bounded by the step.
//
// When t - tau lies inside the current step (short delays near xi = 0) the value interpolates
// between the last accepted outflow and the current one, which the caller passes in (an
// implicit term). Times before the start read the initial bed along the band, sampled
// uniformly in s in [0, tau].
#pragma once
#include <cstddef>
#include <vector>

namespace segflow {

class BedDelayLine {
 public:
  // tau: transit time per band (s); initial: per band, the initial bed at s = 0 .. tau (uniform,
  // at least two samples), s the time since the material left the layer.
  BedDelayLine(std::vector<double> tau, std::vector<std::vector<double>> initial);

  std::size_t bands() const { return tau_.size(); }
  const std::vector<double>& transit() const { return tau_; }
  const std::vector<std::vector<double>>& initial() const { return initial_; }

  // Starts a history at t = 0 with these outflow concentrations (one per band).
  void rewind(const std::vector<double>& outflow);
  // Appends an accepted step (ignored unless t is later than the last record).
  void record(double t, const std::vector<double>& outflow);
  // A history that has held these outflows forever, up to t (a steady bed).
  void hold(double t, const std::vector<double>& outflow);

  // Concentration of band k that left the layer at time tq, seen at time t when the current
  // (not yet accepted) outflow of the band is c_out_now.
  double value(std::size_t k, double tq, double t, double c_out_now) const;
  // value(k, t - s[n], t, c_out_now) for bin offsets s ascending (times descending), walking the
  // history backwards instead of searching it; out is resized to s.size().
  void along_band(std::size_t k, double t, const std::vector<double>& s, double c_out_now, std::vector<double>& out) const;

  const std::vector<double>& history_t() const { return t_; }
  const std::vector<double>& history_c() const { return c_; }  // row-major: record x band

 private:
  std::vector<double> tau_;
  std::vector<std::vector<double>> initial_;
  std::vector<double> t_, c_;
};

}  // namespace segflow
