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

// Flowing layer: depth where the mean downstream speed first turns negative (the bed moves
// upstream under the chord), and the slope du/dy over its middle 60 %.
struct Layer {
  std::vector<double> depth, u;
  double delta = kNaN, gd = kNaN, gd_se = kNaN, u_surf = kNaN;
};
Layer flowing_layer(const Record& rec, double d);

void write_outputs(const Record& rec, const Observer& obs, const Layer& L, Hdf5File& out);

nlohmann::json summary(const Record& rec, const Observer& obs, const Layer& L, const Drum& dr, const Spec& s,
                       const Outcome& o);

}  // namespace segflow::dem::scenes::tumbler
