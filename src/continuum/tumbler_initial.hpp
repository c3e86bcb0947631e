// Initial states of the tumbler (initial.state = mixed | segregated | inverted, initial.layout =
// horizontal | radial | halves): the concentration at every point of the filled section, its
// average over every layer cell, and the initial bed along every band.
//
// The split (y*, x* or the orbit radius r*) first gives species 1 the area fraction c0 of the
// geometric section. The model's bed volume (the delay line: Q tau per band) differs from the
// geometric bed area by O(delta0/L), so balance() re-places the split until the model's own mean
// concentration is c0: every start then carries the same mass and reaches the same steady state.
#pragma once
#include <string>
#include <vector>

#include "continuum/streamtube_grid.hpp"

namespace segflow {

class TumblerInitialState {
 public:
  // state: "mixed", "segregated" or "inverted"; layout: "horizontal", "radial" or "halves".
  TumblerInitialState(const StreamtubeGrid& grid, std::string state, std::string layout, double c0);

  bool mixed() const { return state_ == "mixed"; }
  double split() const { return split_; }
  // Concentration at (x, y) of the filled section (surface frame) at t = 0.
  double at(double x, double y) const;
  // The never-visited core turns rigidly: the value at (x, y) at time t.
  double core_at(double x, double y, double t) const;
  // Per band, the initial bed at s / tau = 0 .. 1 (uniform samples).
  const std::vector<std::vector<double>>& bed_profiles() const { return bands_; }
  // The state vector: area-weighted layer cell averages, then the band means.
  std::vector<double> state() const;
  // Moves the split so that sum w_i c_i / sum w_i of state() is c0 (weights: layer cells, then bands).
  void balance(const std::vector<double>& weights);

 private:
  void place_geometric_split();
  void fill_bands();

  const StreamtubeGrid& g_;
  std::string state_, layout_;
  double c0_ = 0.0, split_ = 0.0;
  std::vector<std::vector<double>> bands_;
};

}  // namespace segflow
