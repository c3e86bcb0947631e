// Scene tumbler: the built drum (the wall ring, the optional baffle, the analytic backstop, the
// bed on its filling lattice, or poured in settled batches) and the settled bed's solid fraction and fill.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem/engine.hpp"
#include "dem/scenes/scene_common.hpp"
#include "dem/scenes/tumbler/spec.hpp"

namespace segflow::dem::scenes::tumbler {

struct Drum {
  std::unique_ptr<Engine> eng;
  std::vector<int> wall, ids, baffle;  // baffle: its particles (also in wall)
  std::vector<std::uint8_t> sp;  // per bed particle: 0 species 1, 1 species 2
  int grp = -1;
};

// Loose body-centred lattice inside R - d_max/2, bottom up (tumbler.filling = "lattice": every
// particle, failing when they do not fit; "poured": the first batch, after checking that the
// particles fit the drum at random close packing; build_drum pours the rest, build.cpp says how).
std::vector<Vec3> fill_sites(const Case& c, const Spec& sp);

// The drum with its wall and its bed, initialised (warnings: the engine's).
Drum build_drum(const Case& c, const Spec& s, Rng& rng, std::vector<std::string>& warnings);

// Solid fraction of the settled bed and its fill: the flat surface is where the particle volume,
// packed at phi_bed, fills the circular segment; phi_bed over the segment below y_ref, three
// diameters below the highest particle.
std::pair<double, double> settled_bed(const Drum& dr, const Spec& s);

}  // namespace segflow::dem::scenes::tumbler
