// Scene `tumbler`: a rotating drum in the rolling regime (thesis Ch. 3 §3.3.2; src/physics.md §2.2, §5,
// §6). The cross-section is the x-y plane (gravity -y), the drum axis is z and periodic (a thin
// slice of a long drum). The wall is a ring of particles (plus an analytic cylinder behind it so
// nothing leaks), rotating rigidly at the set RPM; an optional axial baffle is a radial row of
// wall particles in the same rigid body.
// Filling is reproducible: particles on a loose lattice in the lower drum, species by height
// ("segregated": the sinking species 2 below) or at random ("mixed"), settled at rest under
// gravity, then the drum starts turning.
// Measured every sample: IS on the continuum's boxes (measure/tumbler_boxes.hpp, same code), in
// the surface frame of the measured free surface; the normalised IS; the dynamic angle of repose;
// and, averaged over the steady part, the flowing-layer thickness and shear rate at the centre of
// the free surface. The steady IS is the MSER plateau of IS(t) (measure/intensity.hpp).
// The phases of a run live in src/dem/scenes/tumbler/: spec (read the case), build (the drum and
// its fill, the settled bed), record (what is measured on the bed and accumulated, one sample),
// drive (the rotation, stepped or replayed), report (random mixing, flowing layer, HDF5, JSON);
// phase (the averages over the baffle angle). A checkpoint keeps the settled bed (fill, phi_bed)
// and the Record with the engine, so a restarted run continues every series.
#include <chrono>
#include <cmath>
#include <tuple>
#include <utility>

#include "dem/checkpoint.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "dem/scenes/scene_common.hpp"
#include "dem/scenes/tumbler/report.hpp"

namespace segflow::dem::scenes {
namespace {

using namespace tumbler;

void declare(Schema& s) {
  s.add_table_doc("tumbler", "rotating drum, rolling regime (thesis Ch. 3): geometry, fill, rotation, run length");
  s.add(real_key("tumbler.radius", "d", 14.0, 4.0, 500.0, "drum radius R (inner wall surface) in species-1 diameters"));
  s.add(real_key("tumbler.depth", "d", 4.0, 2.5, 100.0, "periodic axial length in species-1 diameters"));
  s.add(real_key("tumbler.rpm", "1/min", 16.0, 0.0, 1e4, "rotation rate (counter-clockwise seen from +z)", true));
  s.add(int_key("tumbler.particles", 1400, 10, 100000000, "number of particles (sets the fill)"));
  s.add(real_key("tumbler.species2_fraction", "-", 0.5, 0.0, 1.0, "volume fraction of species 2 (the sinking one)"));
  s.add(string_key("tumbler.initial", std::string("segregated"), {"segregated", "mixed"},
                   "segregated: species 2 in the lowest sites; mixed: species at random"));
  s.add(real_key("tumbler.polydispersity", "-", 0.1, 0.0, 0.5, "diameters uniform in d(1 +- p) (both species)"));
  s.add(bool_key("tumbler.baffle", false, "one axial baffle (a radial row of wall particles)"));
  s.add(real_key("tumbler.baffle_length", "-", 0.5, 0.05, 1.0, "baffle length as a fraction of R"));
  s.add(int_key("tumbler.phase_bins", 12, 1, 360,
                "bins of the baffle angle over one revolution for the phase averages (one bin without a baffle)"));
  s.add(real_key("tumbler.settle_time", "s", 0.5, 0.0, 1e4, "settling at rest under gravity before rotating"));
  s.add(string_key("tumbler.filling", std::string("lattice"), {"lattice", "poured"},
                   "lattice: every particle on the loose filling lattice (at most ~fill 0.52); poured: batches of lattice "
                   "sites above the settled bed, each settled for settle_time (tumbler/build.cpp)"));
  s.add(real_key("tumbler.revolutions", "-", 5.0, 0.0, 1e5, "revolutions to run after settling", true));
  s.add(int_key("tumbler.samples_per_revolution", 40, 4, 100000, "samples of IS, angle and layer per revolution"));
  s.add(real_key("tumbler.box_size", "d", 3.0, 0.5, 100.0, "side of the square IS boxes (continuum tumbler_boxes.hpp)"));
  s.add(real_key("tumbler.layer_from_revolution", "-", 1.0, 0.0, 1e5,
                 "the layer profile is averaged from this revolution on"));
  s.add(real_key("tumbler.g", "m/s^2", 9.81, 0.0, 1e3, "gravitational acceleration", true));
  s.add(int_key("tumbler.seed", 1, 0, 2147483647, "random seed: sizes, lattice jitter, mixed species"));
  s.add(int_key("tumbler.random_mixing_samples", 40, 1, 100000,
                "random relabellings of the final state that give the random-mixing IS on the same boxes"));
  s.add_table_doc("species2", "species 2, the sinking one (heavier or smaller); unset keys as [material]/[particle]");
  s.add(real_key("species2.d_ratio", "-", 1.0, 0.1, 10.0, "diameter of species 2 / diameter of species 1"));
  declare_material_table(s, "species2", "species-2 material");
  declare_stiffness(s);
}

nlohmann::json run(const Case& c, const SceneContext& ctx, Hdf5File& out) {
  const auto wall_t0 = std::chrono::steady_clock::now();
  const Spec s = read_spec(c);
  Rng rng(static_cast<std::uint64_t>(c.integer("tumbler.seed")) * 0x9E3779B97F4A7C15ull + 29);
  Outcome o;
  o.warnings = s.warnings;
  Drum dr = build_drum(c, s, rng, o.warnings);
  Engine& eng = *dr.eng;
  const double dt = eng.dt();
  SceneState st;
  if (!ctx.restart_from.empty()) {
    if (ctx.replay) throw std::logic_error("tumbler: replay and restart exclude each other");
    st = read_checkpoint(eng, ctx.restart_from);
    if (!st.count("tumbler") || st["tumbler"].size() != 2)
      throw InputError("checkpoint '" + ctx.restart_from + "' holds no tumbler scene state");
  }
  ProgressBar bar("tumbler", ctx.progress);
  const long settle_steps = ctx.restart_from.empty() ? std::lround(c.real("tumbler.settle_time") / dt) : 0;
  o.T_rev = s.omega > 0 ? 2.0 * M_PI / s.omega : 0.0;
  const long rot_steps = std::lround(c.real("tumbler.revolutions") * o.T_rev / dt);
  const long sample_every = std::max<long>(1, std::lround(o.T_rev / c.integer("tumbler.samples_per_revolution") / dt));
  // The LAMMPS export (src/dem/lammps) reads the built drum and the numbers of its drive here.
  if (ctx.built && ctx.built(eng, {{"settle_steps", settle_steps}, {"rot_steps", rot_steps}, {"omega", s.omega},
                                   {"wall_group", dr.grp}, {"radius", s.R}, {"g", s.g}, {"sample_every", sample_every}}))
    return {};
  double t_first = 0;  // replay: the settled bed is the first state
  if (ctx.replay) {
    if (!ctx.replay(eng, t_first)) throw InputError("tumbler replay: no state to measure");
    o.replayed = 1;
  }
  for (long k = 0; !ctx.replay && k < settle_steps; ++k) {
    eng.step();
    if (k % 2000 == 0) bar.update(static_cast<double>(k) / std::max<long>(settle_steps + rot_steps, 1), "settling");
  }
  std::tie(o.phi_bed, o.fill) = ctx.restart_from.empty() ? settled_bed(dr, s) : std::pair{st["tumbler"][0], st["tumbler"][1]};
  const Observer obs(c, dr, s, o.phi_bed, o.fill);
  Record rec;
  rec.box_c_last.assign(obs.boxes(), kNaN);
  const int nlb = static_cast<int>(std::ceil(s.R / (kLayerBin * s.d)));
  rec.lay_u.assign(nlb, 0.0);
  rec.lay_n.assign(nlb, 0.0);
  rec.phase.emplace(obs.phase_layout());
  const double t_layer0 = c.real("tumbler.layer_from_revolution") * o.T_rev;
  eng.motion_group(dr.grp).omega = s.omega;
  if (ctx.restart_from.empty()) {
    rec.t_rot0 = eng.time();
    sample(dr, s, obs, t_first, t_layer0, rec);
  } else {
    rec.load(st);
  }
  if (ctx.replay) {
    replay_rotation(ctx, dr, s, obs, t_layer0, rec, o);
  } else {
    const Record regular = rotate(dr, s, obs, rot_steps, sample_every, t_layer0, rec, bar, settle_steps,
                                  c.real("tumbler.revolutions"), !ctx.checkpoint_to.empty());
    o.t_end = eng.time() - rec.t_rot0;
    if (!ctx.checkpoint_to.empty()) {
      SceneState cs{{"tumbler", {o.phi_bed, o.fill}}};
      regular.save(cs);
      write_checkpoint(eng, ctx.checkpoint_to, cs);
    }
  }
  bar.finish();
  std::tie(o.is_rand, o.is_rand_sd) = random_mixing_is(c, dr, obs, rec.last_frame, rng);
  const Layer L = flowing_layer(rec, s.d);
  write_outputs(rec, obs, L, out);
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  return summary(rec, obs, L, dr, s, o);
}

const SceneRegistry::Registration reg({"tumbler",
                                        "rotating drum (rolling regime): particle wall, optional baffle; IS on the "
                                        "continuum boxes, dynamic angle, flowing layer",
                                        declare, run, true,
                                        [](const Case& c) { fill_sites(c, read_spec(c)); }});

}  // namespace
}  // namespace segflow::dem::scenes
