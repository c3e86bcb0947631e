#include "dem/lammps/measure.hpp"

#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "dem/engine.hpp"
#include "dem/lammps/export.hpp"

namespace segflow::dem::lammps {

namespace {
// The dump must hold the exported scene: the same atoms with the same radii.
void check_frames(const BuiltScene& b, const std::vector<DumpFrame>& fr, const std::string& first_dump) {
  const auto& f = fr.front();
  if (f.id.size() != b.radius.size())
    throw InputError(first_dump + ":4: " + std::to_string(f.id.size()) + " atoms, but the case's scene has " +
                     std::to_string(b.radius.size()) + ": this dump is not from this case's export");
  for (std::size_t k = 0; k < f.id.size(); ++k) {
    if (f.id[k] != static_cast<long>(k) + 1)
      throw InputError(first_dump + ": atom ids must be 1.." + std::to_string(f.id.size()) + " (as exported); id " +
                       std::to_string(f.id[k]) + " found");
    if (std::abs(f.radius[k] - b.radius[k]) > 1e-9 * b.radius[k])
      throw InputError(first_dump + ": atom " + std::to_string(k + 1) + " has radius " + std::to_string(f.radius[k]) +
                       " m, the case's scene " + std::to_string(b.radius[k]) + " m: this dump is not from this case's export");
  }
  for (const auto& x : fr)
    if (!x.has_forces())
      throw InputError(first_dump + ": the frames need fx fy fz (wall loads); dump as the exported deck does");
}
}  // namespace

SceneContext replay_frames(const BuiltScene& b, const std::vector<DumpFrame>& frames, const std::string& first_dump,
                           const std::function<int(const Engine&, int)>& type_of, const std::string& legend) {
  SceneContext ctx;
  ctx.progress = false;
  ctx.replay = [&frames, &b, first_dump, type_of, legend, next = std::size_t{0}](Engine& e, double& t) mutable {
    if (next == frames.size()) return false;
    const DumpFrame& f = frames[next];
    if (next == 0)
      for (std::size_t k = 0; k < f.type.size(); ++k)
        if (const int want = type_of(e, static_cast<int>(k)); f.type[k] != want)
          throw InputError(first_dump + ": atom " + std::to_string(k + 1) + " has type " + std::to_string(f.type[k]) +
                           ", the case's scene " + std::to_string(want) + " (" + legend +
                           "): this dump is not from this case's export");
    if (next > 0 && f.timestep <= frames[next - 1].timestep)
      throw InputError("LAMMPS dumps: timestep " + std::to_string(f.timestep) + " follows " +
                       std::to_string(frames[next - 1].timestep) + ": give the dumps in time order");
    for (std::size_t k = 0; k < f.id.size(); ++k) {
      const int i = static_cast<int>(k);
      e.position(i) = f.x[k];
      e.velocity(i) = f.v[k];
      if (!f.omega.empty()) e.angular_velocity(i) = f.omega[k];
      e.force(i) = f.f[k];
    }
    t = static_cast<double>(f.timestep) * b.dt;
    ++next;
    return true;
  };
  return ctx;
}

nlohmann::json measure_lammps(const Case& c, const std::vector<std::string>& dumps, Hdf5File& out,
                              const std::string& scratch_dir) {
  if (dumps.empty()) throw InputError("segflow dem measure: give at least one --lammps-dump FILE");
  const std::vector<DumpFrame> frames = read_lammps_dumps(dumps);
  const BuiltScene b = build_scene(c, scratch_dir);
  check_frames(b, frames, dumps.front());
  const std::string kind = c.str("scene.kind");
  out.attr("/", "source", std::string("LAMMPS dumps, measured by segflow dem measure"));
  if (kind == "shear_cell") return measure_shear_cell(c, b, frames, dumps.front(), out);
  return measure_tumbler(c, b, frames, dumps.front(), out);  // build_scene admits these two
}

}  // namespace segflow::dem::lammps
