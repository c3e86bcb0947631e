// The baffled drum's flowing layer with storage (issue 13 §2): a time-dependent, depth-averaged
// thin-layer model in which the layer's depth and flux vary with the baffle's phase, so that a
// baffle crossing the whole layer (a full cut) is a dam: the layer upstream of it fills, the one
// downstream drains, and the stored material surges on when the plate leaves. Derivation and
// assumptions: validation/baffle/STORAGE.md.
//
// Per unit drum length, on x in [-L, L] along the chord (surface frame of measure/tumbler_boxes.hpp):
//   d_t + q_x = -omega x,   q = (gamma_dot d^2 / 2) G(theta_loc),   theta_loc = theta - atan(s_x),
// d the layer depth (bulk), s = d - d_ss the surface's rise over the steady surface, d_ss the
// steady thin-layer depth L sqrt(omega/gamma_dot) sqrt(1 - x^2/L^2) (physics.md §2.2), -omega x the
// rigid bed's exchange through the steady layer bottom, G = sqrt(sin(theta_loc - theta_s) /
// sin(theta - theta_s)) the shear rate's dependence on the local slope (Eq. 3-3), linear below
// G = 0.2 and 0 at or below the static angle. d < 0 is a hollow of the bed surface below the
// steady bottom (no flow, but its volume counts, so mass is exact when the layer runs dry).
// The plate obstructs the column face nearest to its inside points (and the next one in part, so
// that the flow is continuous in time as the plate moves): the flow passes only
// through the openings above and below it, each with the uniform-shear profile,
// q = (gamma_dot d_up^2 / 2) G (f_lo^2 + f_hi^2) (f the openings as shares of the upstream
// depth, 0 where the plate reaches the layer's bottom or its current surface): a weir, a sluice
// gate, or, across the whole layer, a wall (q = 0). Finite volumes (upwind in d, central in s_x,
// a monotone flux), Heun steps under the explicit stability limit; every face flux leaves one
// cell and enters the next and the cell exchanges are exact integrals summing to zero, so the
// layer volume is conserved to round-off through every cut.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "continuum/baffle_kinematics.hpp"
#include "measure/tumbler_boxes.hpp"

namespace segflow {

struct LayerStorageSpec {
  DrumSection sec;
  double theta = 0.0, theta_s = 0.0;  // rad: dynamic (the chord's) and static angles of repose
  double omega = 0.0;                 // rad/s
  double shear_rate = 0.0;            // 1/s, of the steady layer (gamma_dot)
  BaffleSpec baffle;                  // length 0: no baffle (the steady thin layer)
  double plate_thickness = 0.0;       // m: the plate obstructs its line +- half of this, vertically
  int cells = 48;
  // The plate's load (STORAGE.md "The plate's load"): when a wall at the upstream end opens, the plate
  // lifts what the wall held above the steady surface, up to what a heap at theta_s can rest on it
  // against the drum wall, and spills the excess over its tip as it tilts. false: the session-8 model.
  bool plate_load = false;
  // m: the DEM scene's surface columns for measured_angle (its particle diameter); 0: the plate
  // thickness, or L/10 without one.
  double column_width = 0.0;
};

struct LayerStorageOptions {
  // periodic: max |d(t + T) - d(t)| / delta0. The flux law is not smooth (it stops at the static angle,
  // the plate walls a face), and the period map can keep an orbit of period 2-4 at ~1e-4.
  double tol = 1e-3;
  long max_periods = 60;
  long bins = 12;     // phase bins of the baffle angle, the DEM's convention
};

// The plate at one instant: which face it obstructs and what it leaves open there.
struct StorageObstruction {
  bool present = false, full = false;
  std::size_t face = 0;               // 1..cells-1: the face nearest to the plate (fully obstructed)
  double pos = 0.0;                   // the plate's x in face units (x_face[k] at k); the next face is obstructed in part
  double x = 0.0;                     // m, mean x of the plate's points inside the layer
  double open_lo = 1.0, open_hi = 0.0;  // openings below / above the plate, shares of the upstream depth
};

struct LayerStorageResult {
  long periods = 0, steps = 0;
  bool converged = false;
  std::vector<double> change_per_period;  // max |d(nT) - d((n-1)T)| / delta0
  double mass_error_max = 0.0;            // max |V(t) - V(0)| / V(0) over the whole run
  double full_cut_fraction = 0.0;         // last period: share of the time the plate walls the layer
  double min_depth_over_delta0 = 0.0;     // last period: deepest hollow (< 0) or thinnest layer
  std::vector<double> x, steady_depth;    // cell centres (m), d_ss (m)
  // Last period, per phase bin: time means of the depth (m), the flux at the cell centres (m^2/s),
  // the surface's rise over the steady surface less its least-squares line (the DEM's fitted-chord
  // frame, m), the tilt of that line (deg, + steeper), the flux over |x| < L/2 over its period mean,
  // the share of the bin with a full cut and the plate's mean x while it obstructs (NaN: never).
  std::vector<std::vector<double>> depth, flux, surface;
  std::vector<double> tilt_deg, mid_flux_ratio, full_cut, plate_x;
  // Per phase bin: the surface angle as the DEM scene measures it (deg; measured_angle), the same
  // of the steady surface d_ss with the plate where it is (what the quasi-steady layer would read), the
  // mean load on the plate (m^2). Last period: the largest load, the volume lifted onto the plate and
  // spilled back (m^2, equal over a period); the load at the end of the run.
  std::vector<double> measured_angle_deg, measured_angle_flat_deg, load;
  double load_max = 0.0, load_captured = 0.0, load_released = 0.0, load_end = 0.0;
};

class LayerStorageModel {
 public:
  // Throws std::invalid_argument for cells < 8, omega or shear rate <= 0, theta <= theta_s,
  // or a baffle length outside [0, R].
  explicit LayerStorageModel(const LayerStorageSpec& spec);

  std::size_t cells() const { return xc_.size(); }
  const std::vector<double>& x_faces() const { return xf_; }
  const std::vector<double>& x_centres() const { return xc_; }
  const std::vector<double>& steady_depth() const { return dss_; }
  double delta0() const { return delta0_; }
  double volume(const std::vector<double>& d) const;  // m^2: sum of d dx (bulk, per unit drum length)

  // What the plate can hold at time t (m^2 per unit drum length): a heap on its upper face against
  // the drum wall with its free surface at the static angle from the tip, (l^2/2) tan(theta_s - a),
  // a the plate's descent below the horizontal towards its tip (capped at 45 deg, the wall's height
  // then l); 0 unless the plate is at the upstream end (its root at x < 0) with a < theta_s.
  double plate_capacity(double t) const;
  // The surface angle (deg) as the DEM scene measures it (src/dem/scenes/tumbler/record.cpp,
  // Observer::surface): vertical laboratory columns of ~column_width over |x_lab| < 0.6 L, each
  // column's height from the particle volume it holds, a least-squares line. The plate's solid is
  // not particle volume: its area below the surface comes off its columns (plate_thickness x length);
  // a load on the plate is particle volume in the columns under the plate.
  double measured_angle(double t, const std::vector<double>& d, double load) const;

  StorageObstruction obstruction(double t, const std::vector<double>& d) const;
  // Face fluxes q_0..q_N (q_0 = q_N = 0), m^2/s, and the rates d d/dt, m/s.
  void fluxes(double t, const std::vector<double>& d, std::vector<double>& q) const;
  void rates(double t, const std::vector<double>& d, std::vector<double>& r) const;
  double stable_step(const std::vector<double>& d) const;  // s

  LayerStorageResult run_periodic(const LayerStorageOptions& opt) const;

 private:
  struct PhaseSums;
  void face_fluxes(const std::vector<double>& d, const StorageObstruction& o, std::vector<double>& q) const;
  void divergence(const std::vector<double>& q, std::vector<double>& r) const;
  void summarise(const PhaseSums& sums, double min_depth, LayerStorageResult& res) const;
  bool load_step(double t, const StorageObstruction& o, bool wall_up, std::size_t wall_face, std::vector<double>& d, double& load,
                 PhaseSums& sums) const;
  double slope_factor(double s_x) const;               // G
  double slope_factor_derivative(double s_x) const;    // |dG/ds_x|
  double interp(const std::vector<double>& v, double x) const;  // linear between centres

  LayerStorageSpec spec_;
  double delta0_ = 0.0, sin_excess_ = 0.0, dss_max_ = 0.0;
  std::vector<double> xf_, xc_, dx_, dss_, exch_;  // exch_: -omega integral of x over the cell (m^2/s)
};

nlohmann::json layer_storage_json(const LayerStorageResult& r);

}  // namespace segflow
