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

namespace {
using namespace tumbler_types;

// The atom types of the export (wall ring and baffle, species 1, species 2) against the scene.
void check_types(const Engine& e, const DumpFrame& f, const std::string& dump) {
  for (std::size_t k = 0; k < f.type.size(); ++k) {
    const int i = static_cast<int>(k);
    const int want = e.motion(i) != Motion::Free ? wall : e.material_of(i) == 1 ? species2 : species1;
    if (f.type[k] != want)
      throw InputError(dump + ": atom " + std::to_string(k + 1) + " has type " + std::to_string(f.type[k]) +
                       ", the case's drum " + std::to_string(want) + " (1 species 1, 2 species 2, 3 wall): this dump "
                       "is not from this case's export");
  }
}
}  // namespace

nlohmann::json measure_tumbler(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames,
                               const std::string& first_dump, Hdf5File& out) {
  if (frames.front().timestep != 0)
    throw InputError(first_dump + ": the first frame is timestep " + std::to_string(frames.front().timestep) +
                     "; the drum is measured from the rotation start (timestep 0 of the exported deck's rotating run)");
  std::size_t next = 0;
  SceneContext ctx;
  ctx.progress = false;
  ctx.replay = [&](Engine& e, double& t) {
    if (next == frames.size()) return false;
    const DumpFrame& f = frames[next];
    if (next == 0) check_types(e, f, first_dump);
    if (next > 0 && f.timestep <= frames[next - 1].timestep)
      throw InputError("LAMMPS dumps: timestep " + std::to_string(f.timestep) + " follows " +
                       std::to_string(frames[next - 1].timestep) + ": give the dumps in time order");
    for (std::size_t k = 0; k < f.id.size(); ++k) {
      const int i = static_cast<int>(k);
      e.position(i) = f.x[k];
      e.velocity(i) = f.v[k];
      if (!f.omega.empty()) e.angular_velocity(i) = f.omega[k];
    }
    t = static_cast<double>(f.timestep) * b.dt;
    ++next;
    return true;
  };
  nlohmann::json j = SceneRegistry::instance().get("tumbler").run(c, ctx, out);
  j["frames"] = static_cast<long>(frames.size());
  return j;
}

}  // namespace segflow::dem::lammps
