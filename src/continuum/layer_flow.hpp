// A time-dependent flow of the tumbler's flowing layer on the fixed streamtube grid (the baffled
// drum, baffle_kinematics.hpp): the advective fluxes through every face at time t, given as the
// differences of a discrete stream function at the grid's vertices, so that every cell is
// exactly divergence-free and the bottom fluxes (the bed's delay line) are untouched. The
// operator (tumbler.cpp) uses it in place of the steady fluxes when flow_at() returns true.
#pragma once
#include <vector>

namespace segflow {

struct LayerFlow {
  std::vector<double> U;      // per column face along the tubes (StreamtubeGrid::face_flux order), >= 0
  std::vector<double> G;      // per face across the layer (vface order): advective flux up through it
  std::vector<double> shear;  // per vface: factor on the layer shear rate; 0 = sheltered (no segregation, no diffusion)
};

class LayerFlowModel {
 public:
  virtual ~LayerFlowModel() = default;
  // Fills `out` with the flow at time t; false: the grid's steady flow holds at t (out untouched).
  virtual bool flow_at(double t, LayerFlow& out) const = 0;
};

}  // namespace segflow
