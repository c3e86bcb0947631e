// The shear cell's measurements on LAMMPS frames: the shear_cell scene itself, run in replay mode
// (SceneContext::replay), so the series, the steady window, the profiles, the intruder fits and
// the JSON come from the scene's own code, not a copy. What a dump lacks is said by the scene
// (scenes/shear_cell/record.hpp): no contact history, so no core stress and I from the top-wall
// pressure; the compaction end is known to one sample interval.
#include "dem/engine.hpp"
#include "dem/lammps/export.hpp"
#include "dem/lammps/measure.hpp"
#include "dem/scene.hpp"

namespace segflow::dem::lammps {

nlohmann::json measure_shear_cell(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames,
                                  const std::string& first_dump, Hdf5File& out) {
  using namespace shear_types;
  const auto type_of = [](const Engine& e, int i) {
    const Motion m = e.motion(i);
    return m == Motion::Frozen ? bottom : m == Motion::Prescribed ? lid : e.material_of(i) == 1 ? intruder : bulk;
  };
  const SceneContext ctx = replay_frames(b, frames, first_dump, type_of, "1 bulk, 2 intruder, 3 bottom wall, 4 lid");
  nlohmann::json j = SceneRegistry::instance().get("shear_cell").run(c, ctx, out);
  j["frames"] = static_cast<long>(frames.size());
  j["source"] = "lammps";
  return j;
}

}  // namespace segflow::dem::lammps
