// The drum's measurements on LAMMPS frames: the tumbler scene itself, run in replay mode
// (SceneContext::replay), so IS on the continuum's boxes, IS(t) and its plateau, the surface
// angle and the flowing layer come from the scene's own code, not a copy. The exported deck
// resets the step counter when the drum starts turning, so the first frame (timestep 0) is the
// settled bed the scene measures its fill and IS boxes on.
#include <string>

#include "core/error.hpp"
#include "dem/engine.hpp"
#include "dem/lammps/export.hpp"
#include "dem/lammps/measure.hpp"
#include "dem/scene.hpp"

namespace segflow::dem::lammps {

nlohmann::json measure_tumbler(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames,
                               const std::string& first_dump, Hdf5File& out) {
  using namespace tumbler_types;
  if (frames.front().timestep != 0)
    throw InputError(first_dump + ": the first frame is timestep " + std::to_string(frames.front().timestep) +
                     "; the drum is measured from the rotation start (timestep 0 of the exported deck's rotating run)");
  const auto type_of = [](const Engine& e, int i) {
    return e.motion(i) != Motion::Free ? wall : e.material_of(i) == 1 ? species2 : species1;
  };
  const SceneContext ctx = replay_frames(b, frames, first_dump, type_of, "1 species 1, 2 species 2, 3 wall");
  nlohmann::json j = SceneRegistry::instance().get("tumbler").run(c, ctx, out);
  j["frames"] = static_cast<long>(frames.size());
  return j;
}

}  // namespace segflow::dem::lammps
