// Phase averaging of the rotating drum (issue 13 §1, physics.md §8 D4): with a baffle the flow is
// periodic, not steady, so every sample is binned by the baffle's angle modulo one revolution and
// each phase bin averages its own fields. All coordinates are in the sample's surface frame (the
// frame of the IS boxes, measure/tumbler_boxes.hpp): xi along the chord (downstream), eta up from
// the chord; the drum axis is at eta = h.
// Per phase: the solid fraction and the solid (volume-weighted) velocity on an xi-eta grid; from
// them the free-surface profile (where phi falls to half the bed's), the flowing-layer thickness
// (depth below that surface where the downstream velocity first turns negative) and the layer's
// downstream solid flux per unit axial length; the IS of the phase's samples; and where the
// baffle stands in that frame, so that where it cuts the layer follows from the measured surface.
// With no baffle one phase bin gives the steady fields of the plain drum the same way.
#pragma once
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace segflow {
class Hdf5File;
}

namespace segflow::dem::scenes {

struct PhaseLayout {
  int phases = 1;            // bins over one revolution
  int columns = 0;           // xi bins over [-xi_half, xi_half]
  double xi_half = 0;        // m
  int rows = 0;              // eta bins over [eta_lo, eta_hi]
  double eta_lo = 0, eta_hi = 0;  // m
  double slice = 0;          // axial length of the periodic slice, m
  double phi_ref = 0;        // solid fraction of the settled bed: the surface is where phi = phi_ref / 2
};

// Phase bin of a drum rotated by `angle` (rad, any real; 0 = the start) with `phases` bins.
int phase_bin(double angle, int phases);

struct PhaseLayer {
  std::vector<double> xi;        // column centres, m
  std::vector<double> surface;   // eta of the free surface per column (NaN: no material), m
  std::vector<double> thickness; // layer thickness per column (NaN: no sign change), m
  std::vector<double> flux;      // downstream solid flux above the layer base, m^2/s
};

// Where the baffle crosses the phase's flowing layer (between its surface and its base): the xi
// range of the baffle's points inside it, and the share of the local layer depth the baffle
// spans there (1: the layer is cut through). NaN, 0: the baffle does not touch the layer.
struct BaffleCut {
  double xi_from = 0, xi_to = 0, depth_fraction = 0;
  bool cuts() const { return depth_fraction > 0; }
};

struct PeriodIS {
  double mean = 0, min = 0, max = 0;  // over the phase bins holding samples (equal weight each)
  int phases_used = 0;
};

class PhaseAverage {
 public:
  explicit PhaseAverage(const PhaseLayout& layout);
  const PhaseLayout& layout() const { return l_; }

  // One sample in phase p: its IS, its surface angle (deg), and the baffle's tip and root in its
  // frame (pass NaN without a baffle).
  void add_sample(int p, double IS, double angle, double tip_xi, double tip_eta, double root_xi, double root_eta);
  // One particle of the current sample in phase p: position in the frame, velocity (u downstream,
  // w along eta), volume. Outside the grid: ignored.
  void add_particle(int p, double xi, double eta, double u, double w, double volume);

  long samples(int p) const { return n_[p]; }
  double cell_width() const { return 2.0 * l_.xi_half / l_.columns; }
  double cell_height() const { return (l_.eta_hi - l_.eta_lo) / l_.rows; }
  double xi_centre(int i) const { return -l_.xi_half + (i + 0.5) * cell_width(); }
  double eta_centre(int k) const { return l_.eta_lo + (k + 0.5) * cell_height(); }
  // Fields of phase p, row-major (column i, row k) -> i * rows + k; NaN where no solid.
  std::vector<double> phi(int p) const;
  std::vector<double> u(int p) const;
  std::vector<double> w(int p) const;
  PhaseLayer layer(int p) const;
  double is_mean(int p) const;
  double angle_mean(int p) const;
  // Mean baffle tip and root (xi, eta) in phase p, and where it crosses the phase's layer.
  std::vector<double> baffle(int p) const;
  BaffleCut cut(int p) const;
  PeriodIS period_is() const;

  // Checkpoint: every sum, flat; load checks the size against the layout.
  std::vector<double> save() const;
  void load(const std::vector<double>& v);

 private:
  std::vector<double> per_volume(int p, const std::vector<double>& sums) const;  // sums / vol_, NaN where empty
  std::size_t cell(int p, int i, int k) const { return (static_cast<std::size_t>(p) * l_.columns + i) * l_.rows + k; }
  PhaseLayout l_;
  std::vector<double> vol_, uvol_, wvol_;       // per cell
  std::vector<double> n_, is_, ang_, baf_;      // per phase (baf_: 4 sums + their count)
};

}  // namespace segflow::dem::scenes

// Outputs of the phase averages (tumbler_phase_io.cpp): HDF5 under `group`, and the JSON summary
// (per phase: samples, IS, angle, layer thickness and flux at the chord centre, where the baffle
// cuts the layer; the period-averaged IS with its range; centre_column: the centre column's eta,
// and phi and u by row per phase, [] for a phase without samples).
namespace segflow::dem::scenes {
void write_phase_average(const PhaseAverage& pa, const std::string& group, Hdf5File& out);
nlohmann::json phase_summary(const PhaseAverage& pa);
// Mean of x over each complete revolution (t in [k T, (k+1) T)); T > 0.
std::vector<double> revolution_means(const std::vector<double>& t, const std::vector<double>& x, double T);
}  // namespace segflow::dem::scenes
