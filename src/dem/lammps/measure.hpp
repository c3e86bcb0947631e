// `segflow dem measure --lammps-dump DUMP... --case CASE`: segflow's own measurements of a LAMMPS
// run of an exported scene (export.hpp), written as `segflow dem` writes them (same HDF5 groups,
// same JSON keys), so that fit/calibrate and the regression matrix take LAMMPS data unchanged.
// Each frame is loaded into a segflow Engine (positions, radii, velocities, walls) and measured
// with the scenes' probes (dem/scenes/probes.hpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "dem/lammps/dump_reader.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::dem::lammps {

// Throws InputError when the dumps do not belong to the case (atom count, radii, types).
nlohmann::json measure_lammps(const Case& c, const std::vector<std::string>& dumps, Hdf5File& out,
                              const std::string& scratch_dir);

// Per scene (measure_shear_cell.cpp, ...).
struct BuiltScene;
nlohmann::json measure_shear_cell(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames, Hdf5File& out);
nlohmann::json measure_tumbler(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames,
                               const std::string& first_dump, Hdf5File& out);

}  // namespace segflow::dem::lammps
