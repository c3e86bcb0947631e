// Scene `shear_box`: the speed benchmark of validation/dem (not a thesis scene). Frictional
// Hertz-Mindlin spheres on a jittered lattice between two layers of wall particles, periodic in x
// and y; the bottom layer is frozen and the top one slides at `shear_box.wall_speed` along x
// (constant volume, no gravity). Optionally writes the same initial state as a LAMMPS data file
// plus a file of LAMMPS variables, so that validation/dem/bench_lammps.sh runs the same system.
#include <omp.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "dem/checkpoint.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "dem/scenes/scene_common.hpp"
#include "io/atomic_file.hpp"
#include "io/progress.hpp"

namespace segflow::dem {
namespace {

void declare(Schema& s) {
  s.add_table_doc("shear_box", "speed benchmark: sheared periodic box of frictional spheres");
  s.add(int_key("shear_box.n", 17, 4, 100, "free particles per lattice edge (n^3 free, 2 n^2 wall)"));
  s.add(real_key("shear_box.phi", "-", 0.5, 0.05, 0.52, "solid fraction of the initial lattice", true));
  s.add(real_key("shear_box.polydispersity", "-", 0.1, 0.0, 0.3, "diameters uniform in [d (1 - p), d]"));
  s.add(real_key("shear_box.wall_speed", "m/s", 0.5, 0.0, 100.0, "top wall speed along x"));
  s.add(real_key("shear_box.initial_speed", "m/s", 0.1, 0.0, 100.0, "scale of the random initial velocities"));
  s.add(real_key("shear_box.phi_target", "-", 0.6, 0.05, 0.66,
                 "solid fraction reached by lowering the top wall before the timed run", true));
  s.add(real_key("shear_box.compress_speed", "m/s", 0.5, 0.0, 100.0, "top wall speed while compressing", true));
  s.add(int_key("shear_box.steps", 2000, 1, 100000000, "time steps to run (timed)"));
  s.add(real_key("shear_box.skin", "m", 0.0, 0.0, 1.0, "Verlet skin (0: 0.2 r_min)"));
  s.add(int_key("shear_box.seed", 1, 0, 1000000000, "seed of the lattice jitter, sizes and velocities"));
  s.add(string_key("shear_box.lammps_data", std::string(""), {},
                   "write the initial state as a LAMMPS data file here (\"\": do not)"));
}

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t s) : g(s) {}
  double operator()() { return (g() >> 11) * 0x1.0p-53; }  // standard-specified bits
};

// The built box: the bottom wall layer frozen, the top one sliding (motion group gtop), the free
// particles on a jittered lattice between them.
struct Box {
  std::unique_ptr<Engine> eng;
  Domain dom;
  Material m;
  MotionGroup top;
  int gtop = -1, n = 0;
  double d = 0, L = 0;
  std::vector<int> type;  // LAMMPS atom type per particle: 1 free, 2 bottom wall, 3 top wall
  std::vector<std::string> warnings;
};

Box build_box(const Case& c) {
  Box b;
  b.m = material_from(c);
  const Material& m = b.m;
  EngineConfig cfg = engine_config_from(c);
  cfg.gravity = {};
  if (c.real("shear_box.skin") > 0.0) cfg.skin = c.real("shear_box.skin");  // the older key, kept
  cfg.v_char = std::max(c.real("shear_box.wall_speed"), c.real("shear_box.initial_speed"));
  const int n = b.n = static_cast<int>(c.integer("shear_box.n"));
  const double d = b.d = c.real("particle.d"), phi = c.real("shear_box.phi");
  const double poly = c.real("shear_box.polydispersity");
  const double a = d * std::cbrt(M_PI / (6.0 * phi));  // lattice spacing
  const double L = b.L = n * a;
  Domain& dom = b.dom;
  dom.lo = {0, 0, -a};
  dom.hi = {L, L, (n + 2) * a};
  dom.periodic = {true, true, false};
  b.eng = std::make_unique<Engine>(dom, std::vector<Material>{m}, cfg);
  Engine& eng = *b.eng;
  MotionGroup& top = b.top;
  top.velocity = {c.real("shear_box.wall_speed"), 0, 0};
  b.gtop = eng.add_motion_group(top);
  Rng rng(static_cast<std::uint64_t>(c.integer("shear_box.seed")));
  const double v0 = c.real("shear_box.initial_speed");
  std::vector<int>& type = b.type;
  for (int layer = 0; layer < 2; ++layer)  // wall layers of diameter d
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double z = layer == 0 ? 0.0 : (n + 1) * a;
        const int p = eng.add_particle({(i + 0.5) * a, (j + 0.5) * a, z}, 0.5 * d, 0);
        if (layer == 0) eng.set_motion(p, Motion::Frozen);
        else eng.set_motion(p, Motion::Prescribed, b.gtop);
        eng.velocity(p) = layer == 0 ? Vec3{} : top.velocity;
        type.push_back(layer == 0 ? 2 : 3);
      }
  for (int k = 1; k <= n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double di = d * (1.0 - poly * rng());
        const double jit = 0.5 * (a - di);
        const Vec3 x{(i + 0.5) * a + jit * (2 * rng() - 1), (j + 0.5) * a + jit * (2 * rng() - 1),
                     k * a + jit * (2 * rng() - 1)};
        const Vec3 v{v0 * (2 * rng() - 1), v0 * (2 * rng() - 1), v0 * (2 * rng() - 1)};
        eng.add_particle(x, 0.5 * di, 0, v);
        type.push_back(1);
      }
  b.warnings = eng.initialize();
  return b;
}

// Preparation (untimed): lower the top layer, still sliding, until the free particles fill the
// gap between the layer centres minus one diameter at phi_target. A restart continues where that
// run stopped, with no preparation. Returns the steps taken.
long compress(const Case& c, const SceneContext& ctx, Box& b) {
  Engine& eng = *b.eng;
  const int n = b.n, gtop = b.gtop;
  double vol = 0.0;
  for (std::size_t i = 2 * n * n; i < eng.size(); ++i) vol += 4.0 / 3.0 * M_PI * std::pow(eng.radii()[i], 3);
  const double z_top = vol / (c.real("shear_box.phi_target") * b.L * b.L) + b.d;
  const int first_top = n * n;
  long prep_steps = 0;
  if (!ctx.restart_from.empty()) {
    read_checkpoint(eng, ctx.restart_from);
    return 0;
  }
  // Refuse a compression that would take longer than the timed run could ever matter for.
  const double v_c = c.real("shear_box.compress_speed");
  const double dz = std::max(0.0, eng.positions()[first_top].z - z_top);
  const double n_prep = dz / v_c / eng.dt();
  constexpr double kMaxPrep = 2.0e6;
  if (n_prep > kMaxPrep)
    c.fail("shear_box.compress_speed", "compressing " + std::to_string(dz) + " m at this speed takes " +
                                           std::to_string(static_cast<long>(n_prep)) + " steps (limit " +
                                           std::to_string(static_cast<long>(kMaxPrep)) + "): use at least " +
                                           std::to_string(dz / kMaxPrep / eng.dt()) + " m/s");
  eng.motion_group(gtop).velocity = {b.top.velocity.x, 0, -v_c};
  while (eng.positions()[first_top].z > z_top) {
    eng.step();
    if (++prep_steps > 10000000) throw NumericalError("shear_box: compression did not finish");
  }
  eng.motion_group(gtop).velocity = b.top.velocity;
  return prep_steps;
}

// The same initial state as a LAMMPS data file, and the run's numbers as LAMMPS variables in
// DATA.vars; each written whole or not at all.
void write_lammps_data(const Case& c, const Box& b, const std::string& data) {
  const Engine& eng = *b.eng;
  const Material& m = b.m;
  const Domain& dom = b.dom;
  std::ostringstream f;
  f.precision(17);
  f << "segflow shear_box benchmark: same initial state as `segflow dem`\n\n"
    << eng.size() << " atoms\n3 atom types\n\n"
    << dom.lo.x << " " << dom.hi.x << " xlo xhi\n" << dom.lo.y << " " << dom.hi.y << " ylo yhi\n"
    << dom.lo.z << " " << dom.hi.z << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < eng.size(); ++i) {
    const Vec3& x = eng.positions()[i];
    f << i + 1 << " " << b.type[i] << " " << 2 * eng.radii()[i] << " " << m.rho << " " << x.x << " "
      << x.y << " " << x.z << "\n";
  }
  f << "\nVelocities\n\n";
  for (std::size_t i = 0; i < eng.size(); ++i) {
    const Vec3& v = eng.velocities()[i];
    const Vec3& w = eng.angular_velocities()[i];
    f << i + 1 << " " << v.x << " " << v.y << " " << v.z << " " << w.x << " " << w.y << " " << w.z << "\n";
  }
  std::ostringstream vars;
  vars.precision(17);
  vars << "variable E equal " << m.E << "\nvariable nu equal " << m.nu << "\nvariable mu equal " << m.mu
       << "\nvariable dt equal " << eng.dt() << "\nvariable skin equal " << eng.skin()
       << "\nvariable U equal " << b.top.velocity.x << "\nvariable steps equal " << c.integer("shear_box.steps")
       << "\n";
  write_text_atomically(data, f.str());  // a full disk is exit 3 and leaves no file
  write_text_atomically(data + ".vars", vars.str());
}

// The timed run: wall and CPU time (all threads), and the contact and rebuild counts at its start.
struct Timing {
  double wall = 0, cpu = 0;
  std::size_t contacts_start = 0;
  long rebuilds_start = 0;
};

Timing timed_run(Engine& eng, long steps, const SceneContext& ctx) {
  Timing tm;
  ProgressBar bar("dem shear_box", ctx.progress);
  tm.contacts_start = eng.contact_count();
  tm.rebuilds_start = eng.rebuild_count();
  eng.reset_timers();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const long chunk = std::max(1L, steps / 100);
  for (long s = 0; s < steps; s += chunk) {
    eng.run(std::min(chunk, steps - s));
    bar.update(static_cast<double>(s + chunk) / steps, std::to_string(eng.contact_count()) + " contacts");
  }
  bar.finish();
  tm.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  tm.cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;  // all threads
  return tm;
}

// The per-phase work of the timed run (SEGFLOW_DEM_PROFILE set; validation/dem/bench_phases.sh).
nlohmann::json profile_json(const PhaseProfile& p) {
  nlohmann::json j;
  j["steps"] = p.steps;
  j["rebuilds"] = p.rebuilds;
  j["regions"] = p.regions;
  j["barriers"] = p.barriers;
  for (int s = 0; s < PhaseProfile::kSerials; ++s) j["serial_cpu"][PhaseProfile::kSerialNames[s]] = p.serial[s];
  for (int l = 0; l < PhaseProfile::kLoops; ++l)
    j["work_cpu"][PhaseProfile::kLoopNames[l]] = p.work[l];
  j["pairs"] = p.pairs;
  j["touching"] = p.touching;
  j["slots"] = p.slots;
  j["particles"] = p.particles;
  j["units"] = "CPU s of each thread over the timed run; counts summed over its force passes";
  return j;
}

nlohmann::json summary(const Box& b, const Timing& tm, long steps, long prep_steps) {
  const Engine& eng = *b.eng;
  const int n = b.n;
  nlohmann::json j;
  j["particles"] = eng.size();
  j["free_particles"] = n * n * n;
  j["steps"] = steps;
  j["dt"] = eng.dt();
  j["skin"] = eng.skin();
  j["threads"] = omp_get_max_threads();
  j["mean_threads"] = eng.timers().force_passes > 0 ? eng.timers().force_pass_threads / eng.timers().force_passes : 1.0;
  j["wall_time"] = tm.wall;
  j["particle_steps_per_s"] = static_cast<double>(eng.size()) * steps / tm.wall;
  j["prep_steps"] = prep_steps;
  j["contacts_start"] = tm.contacts_start;
  j["contacts_final"] = eng.contact_count();
  j["pair_list_final"] = eng.pair_list_size();
  j["neighbour_rebuilds"] = eng.rebuild_count() - tm.rebuilds_start;
  const auto& t = eng.timers();
  j["time_split"] = {{"neighbour", t.neighbour}, {"pair_forces", t.pair_forces},
                     {"reduce_walls", t.reduce}, {"integrate", t.integrate}};
  const Vec3 ft = eng.motion_group(b.gtop).force;
  j["wall_force_top"] = {ft.x, ft.y, ft.z};
  j["cpu_time"] = tm.cpu;
  j["particle_steps_per_cpu_s"] = static_cast<double>(eng.size()) * steps / tm.cpu;
  j["units"] = {{"wall_time", "s"}, {"dt", "s"}, {"skin", "m"}, {"particle_steps_per_s", "1/s"}};
  j["warnings"] = b.warnings;
  if (eng.profile().on) j["profile"] = profile_json(eng.profile());
  return j;
}

nlohmann::json run(const Case& c, const SceneContext& ctx, Hdf5File& out) {
  scenes::check_output_key(c, "shear_box.lammps_data");
  Box b = build_box(c);
  Engine& eng = *b.eng;
  const long prep_steps = compress(c, ctx, b);
  const std::string data = c.str("shear_box.lammps_data");
  if (!data.empty()) write_lammps_data(c, b, data);
  const long steps = c.integer("shear_box.steps");
  const Timing tm = timed_run(eng, steps, ctx);
  if (!ctx.checkpoint_to.empty()) write_checkpoint(eng, ctx.checkpoint_to);

  std::vector<double> xs;
  for (const auto& x : eng.positions()) xs.insert(xs.end(), {x.x, x.y, x.z});
  out.write("/shear_box/x", xs, eng.size(), 3, "m", "final positions");
  out.attr("/shear_box", "time", eng.time());
  out.attr("/shear_box", "step", eng.step_count());
  return summary(b, tm, steps, prep_steps);
}

// Scene::validate left empty: no cross-key checks for this scene.
const SceneRegistry::Registration reg(
    {"shear_box", "speed benchmark: sheared periodic box (validation/dem)", declare, run, true, {}});

}  // namespace
}  // namespace segflow::dem
