// Mean concentration in each IS box of the tumbler (measure/tumbler_boxes.hpp, Eq. 3-20), from
// the layer cells, the bed bands and the core. A fixed quadrature: 16 x 16 points per box square,
// each assigned once to its source (a layer cell, a (band, s) bin of the bed, or a core point).
#pragma once
#include <cstddef>
#include <vector>

#include "continuum/bed_delay_line.hpp"
#include "continuum/streamtube_grid.hpp"
#include "continuum/tumbler_initial.hpp"
#include "measure/tumbler_boxes.hpp"

namespace segflow {

class TumblerBoxSampler {
 public:
  TumblerBoxSampler(const StreamtubeGrid& grid, const TumblerBoxGrid& boxes);

  // Box concentrations for state c (layer cells first) at time t, the bed read from `bed` and the
  // core from `initial`. steady: the bed has held the current outflow forever (bed unused).
  std::vector<double> concentrations(const double* c, double t, const BedDelayLine& bed, const TumblerInitialState& initial,
                                     bool steady) const;

 private:
  struct LayerWeight { int box; std::size_t cell; double w; };
  struct BedWeight { int box; std::size_t bin; double w; };
  struct CoreSample { int box; double x, y, w; };

  const StreamtubeGrid& g_;
  std::vector<LayerWeight> layer_w_;
  std::vector<std::vector<double>> bin_s_;     // per band: bin centres in s
  std::vector<std::vector<BedWeight>> bed_w_;  // per band
  std::vector<CoreSample> core_w_;
  std::vector<double> box_w_;
};

}  // namespace segflow
