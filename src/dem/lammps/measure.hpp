// `segflow dem measure --lammps-dump DUMP... --case CASE`: segflow's own measurements of a LAMMPS
// run of an exported scene (export.hpp), written as `segflow dem` writes them (same HDF5 groups,
// same JSON keys), so that fit/calibrate and the regression matrix take LAMMPS data unchanged.
// Each frame is loaded into the scene's own engine (positions, velocities, spins, forces) and the
// scene measures it with its own code (SceneContext::replay).
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "dem/scene.hpp"
#include "dem/lammps/dump_reader.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::dem::lammps {

// Throws InputError when the dumps do not belong to the case (atom count, radii, types).
nlohmann::json measure_lammps(const Case& c, const std::vector<std::string>& dumps, Hdf5File& out,
                              const std::string& scratch_dir);

// Per scene (measure_shear_cell.cpp, ...): the scene run in replay mode on the frames.
struct BuiltScene;
nlohmann::json measure_shear_cell(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames,
                                  const std::string& first_dump, Hdf5File& out);
nlohmann::json measure_tumbler(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames,
                               const std::string& first_dump, Hdf5File& out);

// A replay context (SceneContext::replay) that loads the frames in turn into the scene's engine:
// positions, velocities, spins and forces (engine index = LAMMPS id - 1), t = timestep dt. The
// first frame's atom types must be the scene's (`type_of`, named in `legend`), the timesteps must
// increase. `frames` and `b` must outlive the context.
SceneContext replay_frames(const BuiltScene& b, const std::vector<DumpFrame>& frames, const std::string& first_dump,
                           const std::function<int(const Engine&, int)>& type_of, const std::string& legend);

}  // namespace segflow::dem::lammps
