// Scene tumbler: the report of a finished rotation (the random-mixing IS on the same boxes, the
// flowing layer, the HDF5 datasets, the JSON summary).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dem/scenes/tumbler/drive.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::dem::scenes::tumbler {

// Random mixing on the same boxes: the final particles relabelled at random, keeping the counts.
std::pair<double, double> random_mixing_is(const Case& c, const Drum& dr, const Observer& obs, const Frame& f,
                                           Rng& rng);

// Flowing layer at the chord centre, from the scene's own record (Record::lay_u / lay_n: the
// particle-count mean downstream lab-frame velocity in kLayerBin-d bins of depth below the CHORD,
// the fitted equivalent-filled-height line at h from the axis, over |xi| <= kLayerStrip d;
// particles above the chord are not counted). Not the phase average's thickness, which is measured
// from the phi_bed/2 free surface (above the chord by phase.surface_centre), volume-weighted, in
// the 1-d column centred at xi = +d/2 (validation/dem_scenes/NOTES.md, Session 9).
//  delta: depth below the chord where the mean speed first turns non-positive (linear between
//         bin centres; the bed moves upstream under the chord);
//  gd:    OLS slope -du/d(depth) over the bins whose centres lie in [0.2, 0.8] delta. With fewer
//         than kLayerFitMinBins there (a layer thinner than about 2.2 d), the fit is widened to
//         every bin lying wholly above delta; with fewer still it is degenerate: gd and gd_se NaN.
//  gd_se: the OLS residual standard error over those bins (n - 2 dof). The bins are time
//         averages, so it measures the profile's departure from a line, not sampling noise (on 3
//         bins it is up to 10x below the seed-to-seed spread, on 4-5 bins above it; NOTES
//         Session 9, validation/matrix/layer_fit_check.md). Residuals at rounding level
//         (SE <= 1e-9 |gd|) or n < 3 give NaN, never 0.
//  status: "ok", "widened" or "degenerate: <why>", so that a bad fit says so.
constexpr int kLayerFitMinBins = 3;
struct Layer {
  std::vector<double> depth, u;
  double delta = kNaN, gd = kNaN, gd_se = kNaN, u_surf = kNaN;
  double fit_from = kNaN, fit_to = kNaN;  // depth range of the bin centres fitted, m
  long fit_bins = 0;
  std::string status = "degenerate: no zero crossing of the mean downstream speed";
};
Layer flowing_layer(const Record& rec, double d);

void write_outputs(const Record& rec, const Observer& obs, const Layer& L, Hdf5File& out);

nlohmann::json summary(const Record& rec, const Observer& obs, const Layer& L, const Drum& dr, const Spec& s,
                       const Outcome& o);

}  // namespace segflow::dem::scenes::tumbler
