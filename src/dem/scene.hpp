// DEM scenes (impact; the shear cell and tumbler of issue 6): one file each, registered by name.
// A scene declares its case keys on top of the common DEM schema (dem_case.hpp), then runs from
// the resolved case, writes its datasets into the HDF5 output and returns its JSON summary.
#pragma once
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "core/case.hpp"
#include "core/registry.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::dem {

class Engine;

struct SceneContext {
  bool progress = true;          // show a progress bar on long runs
  std::string restart_from;      // checkpoint to continue from ("" = fresh start)
  std::string checkpoint_to;     // write a checkpoint at the end ("" = none)
  // Called once the scene is built, before its first step, with the engine and the scene's own
  // numbers for its drive and measurements (`layout`); returning true ends the run there with an
  // empty summary. The LAMMPS export reads the built scene this way (src/dem/lammps).
  std::function<bool(const Engine&, const nlohmann::json& layout)> built;
  // Replay mode (scenes that support it: tumbler, shear_cell): once built, the scene takes no
  // step; it asks `replay` for each state to measure in turn, loaded into the engine's particles
  // (same indices: positions, velocities, spins and forces), with t its time since the drive
  // started. The first state is the one at the start of the drive (the drum: the settled bed;
  // the shear cell: the built cell); false = no more states. The LAMMPS import measures dumps so,
  // with the scene's own measurement code. What a replayed state lacks (the contact history) is
  // said where a scene measures it (shear_cell/record.hpp).
  std::function<bool(Engine&, double& t)> replay;
};

struct Scene {
  std::string name;
  std::string description;
  std::function<void(Schema&)> declare;  // scene-specific keys
  std::function<nlohmann::json(const Case&, const SceneContext&, Hdf5File&)> run;
  bool runs_in_time = false;  // honours SceneContext::restart_from / checkpoint_to
  // Checks that need more than one key's range (e.g. a periodic length against the particle
  // sizes), run when the case is loaded, so that `segflow check` refuses what `run` would.
  std::function<void(const Case&)> validate;
};

using SceneRegistry = NamedRegistry<Scene>;

}  // namespace segflow::dem
