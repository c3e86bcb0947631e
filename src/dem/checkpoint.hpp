// DEM checkpoint/restart in HDF5 (C API): positions, velocities, spins, the forces of the current
// state, driven-group state and every contact history, so that a run restarted at step N is
// bit-for-bit the run that went on. Written to `path.tmp` and renamed: never a partial file.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "dem/engine.hpp"

namespace segflow::dem {

// What a scene accumulates besides the engine (sample series, control state), by name; stored in
// the checkpoint's group /scene so that a restarted run continues its measurements exactly.
using SceneState = std::map<std::string, std::vector<double>>;

void write_checkpoint(const Engine& engine, const std::string& path, const SceneState& scene = {});
// The engine must be built and initialized from the same case (same particles, walls, groups).
// Returns the scene state stored with it (empty for a checkpoint written without one).
SceneState read_checkpoint(Engine& engine, const std::string& path);

}  // namespace segflow::dem
