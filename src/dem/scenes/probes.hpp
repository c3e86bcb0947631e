// Measurements on a running DEM engine, shared by the shear-cell and tumbler scenes (src/physics.md §6
// "Measurements"): packing fraction in a slab, contacts and coordination (with rattlers),
// velocity profiles and granular temperature against the local mean profile, straight-line fits,
// and steady-window averages with standard errors from batch means.
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "dem/engine.hpp"

namespace segflow::dem::scenes {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// --- statistics ---------------------------------------------------------------------------

struct LinearFit {
  double slope = kNaN, intercept = kNaN;
  double slope_se = kNaN;  // ordinary least-squares standard error (independent residuals)
  long n = 0;
};
// Weighted least squares y = a + b x (weights w >= 0; empty w = all 1).
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& w = {});

// Mean over the samples with t >= t_start, and its standard error from `batches` contiguous batch
// means: successive DEM samples are correlated, so the naive sigma/sqrt(n) would be too small;
// batches much longer than the correlation time are nearly independent (Flyvbjerg & Petersen 1989).
struct SteadyStat {
  double mean = kNaN, se = kNaN, stddev = kNaN;
  double t_start = kNaN, t_end = kNaN;
  long samples = 0;
};
SteadyStat steady_average(const std::vector<double>& t, const std::vector<double>& x, double t_start,
                          int batches = 8);

// --- geometry -----------------------------------------------------------------------------

// Volume of a sphere (centre c, radius r, along one axis) inside the slab a <= s <= b.
double sphere_slab_volume(double c, double r, double a, double b);

// --- contacts -----------------------------------------------------------------------------

// Touching neighbours of every particle (geometric overlap > 0; pairs of one wall body excluded),
// plus contacts with the engine's analytic walls.
struct ContactGraph {
  std::vector<std::vector<std::uint32_t>> partners;  // particle indices
  std::vector<int> wall_contacts;                     // analytic-wall contacts per particle
  int degree(std::size_t i) const { return static_cast<int>(partners[i].size()) + wall_contacts[i]; }
};
ContactGraph contact_graph(const Engine& e);

// Rattlers: free particles with fewer than 2 force-bearing contacts cannot carry load (one contact
// cannot be balanced); removing them can strip their neighbours below 2 too, so removal is
// iterated until no free particle changes (the usual definition, e.g. Silbert, Soft Matter 2010).
// Wall particles are never rattlers. Returns the rattler flag of every particle.
std::vector<std::uint8_t> find_rattlers(const Engine& e, const ContactGraph& g);

struct Coordination {
  double z = kNaN;            // mean contacts over the selected particles (all of them)
  double z_nonrattler = kNaN; // mean over non-rattlers, counting only contacts with non-rattlers
  double rattler_fraction = kNaN;
  long count = 0;
};
Coordination coordination(const ContactGraph& g, const std::vector<std::uint8_t>& rattler,
                          const std::vector<std::uint8_t>& selected);

// --- velocity profiles --------------------------------------------------------------------

// Bins along one axis; each bin holds the particle count and mean velocity of the particles whose
// centres fall in it.
struct Profile {
  int axis = 1;
  double lo = 0.0, width = 1.0;
  std::vector<double> count;
  std::vector<Vec3> mean_v;
  double centre(int b) const { return lo + (b + 0.5) * width; }
  int bin_of(double s) const;  // -1 outside
  // Mean velocity at s, linear between bin centres (bins with < 2 particles are skipped): the
  // gradient inside a bin must not count as fluctuation (it adds (gamma_dot w)^2/12 to T).
  Vec3 at(double s) const;
};
Profile velocity_profile(const Engine& e, const std::vector<std::uint8_t>& selected, int axis, double lo,
                         double hi, double width);

// Granular temperature T = (1/3) <|v - v_mean(y)|^2> (src/physics.md §6) of the selected particles,
// against the profile's local mean; the bias of estimating each bin mean from its own n particles
// is removed with n/(n-1).
double granular_temperature(const Engine& e, const std::vector<std::uint8_t>& selected, const Profile& p);

// --- stress inside the bed ----------------------------------------------------------------

// Stress across the horizontal planes of the slab a <= y <= b (area A of each plane), averaged over
// the planes (the method of planes, Todd et al. 1995): every contact whose branch segment crosses
// part of the slab adds the force of its upper particle on its lower one, weighted by the crossed
// fraction; the selected particles' velocity fluctuations against the profile add the kinetic
// part. Pair forces are re-evaluated from the engine's contact history (dry contacts only).
// Compressive sigma_yy is positive; tau_xy > 0 when the upper side drags the lower side along +x.
struct SlabStress {
  double sigma_yy = kNaN, tau_xy = kNaN;            // total, Pa
  double sigma_yy_kinetic = kNaN, tau_xy_kinetic = kNaN;  // kinetic parts, Pa
};
SlabStress slab_stress(const Engine& e, const ContactGraph& g, const std::vector<std::uint8_t>& selected,
                       const Profile& p, double a, double b, double area);

}  // namespace segflow::dem::scenes
