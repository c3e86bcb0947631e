// The baffle of the baffled drum (issue 13 §2, physics.md §8 D4) and what it does to the thin
// flowing layer. Derivation and assumptions: validation/baffle/continuum/DERIVATION.md.
//
// The baffle is a radial plate from the wall (r = R) to r = R - l that turns with the drum. In
// the surface frame (measure/tumbler_boxes.hpp; axis at (0, h)) its direction is
// phi(t) = 3 pi/2 + theta - beta(t), beta = beta0 + omega t the angle from the bottom of the drum
// counted with the rotation (the DEM scene's phase angle, src/dem/scenes/tumbler_phase.hpp).
//
// Kinematics (thin layer, quasi-steady, leading order in delta0/L): the plate is part of the
// rigid bed, which near the chord moves normal to it with the exchange velocity, so where the
// plate lies inside the layer region at column x (depth y_p in (-delta, 0)) it is the layer's
// bottom: the material between it and -delta moves with the bed (no shear: no segregation, no
// diffusion) and the column's flux q(x), which the bed exchange fixes, passes above the plate
// with the same uniform-shear profile, i.e. psi(y) = psi_b(x) (1 - ((y - y_p)/y_p)^2) above the
// plate and psi_b(x) below it, and the shear rate there is gamma_dot (delta / y_p)^2. The
// stream function on the layer's own boundary (surface 0, bottom psi_b) never changes, so the
// bed's delay line is untouched, every cell stays divergence-free and mass is conserved exactly
// as the plate cuts in and out. The discrete flow is the differences of psi at the grid's
// vertices (column faces x streamlines), so it is divergence-free cell by cell.
#pragma once
#include <vector>

#include "continuum/layer_flow.hpp"
#include "continuum/streamtube_grid.hpp"

namespace segflow {

struct BaffleSpec {
  double length = 0.0;  // m, radial, from the wall inwards (0 < length <= R)
  double angle0 = 0.0;  // rad, beta at t = 0 (0: at the bottom of the drum)
  double theta = 0.0;   // rad, dynamic angle: the surface frame in the laboratory
  double omega = 0.0;   // rad/s
};

// The plate's geometry, shared by the quasi-steady kinematics below and the layer-storage model
// (baffle_layer_storage.hpp): beta(t) in [0, 2 pi), and the plate's point at radius r (surface frame).
struct PlatePoint {
  double x = 0.0, y = 0.0;
};
double baffle_angle(const BaffleSpec& s, double t);
PlatePoint baffle_point(const DrumSection& sec, const BaffleSpec& s, double beta, double r);

// Where the plate lies inside the layer region y in (-delta(x), 0), sampled from root to tip the
// way the DEM scene measures its cut (tumbler_phase.cpp): the x range (m) and the share of the
// local layer depth the inside points span (0: not inside). `full`: the plate crosses the layer
// from its bottom to the surface (the model then squeezes the column flux through the top tube).
struct BaffleCut {
  double x_from = 0.0, x_to = 0.0, depth_fraction = 0.0;
  bool full = false;
};

class BaffleKinematics final : public LayerFlowModel {
 public:
  using Point = PlatePoint;
  // Throws std::invalid_argument for a length outside (0, R] or omega <= 0.
  BaffleKinematics(const StreamtubeGrid& grid, const BaffleSpec& spec);

  const BaffleSpec& spec() const { return spec_; }
  double period() const;                      // s, one revolution
  double angle(double t) const;               // beta(t) in [0, 2 pi)
  Point root(double beta) const;              // on the wall, surface frame (m)
  Point tip(double beta) const;               // at r = R - l
  // y of the plate at x for baffle angle beta (NaN where the plate does not reach x).
  double plate_y(double beta, double x) const;
  // The plate at beta inside the layer region, or a segment (e.g. a phase-mean baffle).
  BaffleCut cut(double beta) const { return cut_of(root(beta), tip(beta)); }
  BaffleCut cut_of(const Point& root, const Point& tip) const;
  // Depth of the flowing layer at x for baffle angle beta: delta(x), or -y_p where the plate
  // lies inside the layer (the rigid pocket below it is not flowing).
  double flowing_depth(double beta, double x) const;

  // LayerFlowModel: false while the plate is outside the layer at every column face and centre.
  bool flow_at(double t, LayerFlow& out) const override;

 private:
  // Inside-layer plate depth at x, or NaN (outside, or the plate does not reach x).
  double inside_y(double beta, double x) const;

  const StreamtubeGrid& g_;
  BaffleSpec spec_;
  double k_psi_ = 0.0;
  // Per column face i: vertex stream function (scaled by 1/L like the grid's fluxes), from the
  // surface (0) through the streamlines present to the bottom (psi_b); and the vertices' y.
  std::vector<std::vector<double>> psi0_, y0_;
};

}  // namespace segflow
