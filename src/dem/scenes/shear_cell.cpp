// Scene `shear_cell`: the thesis' wall-driven plane shear cell (Ch. 4 §4.2, Ch. 6 §6.2, Ch. 7 §7.2;
// src/physics.md §6). y is the gradient (segregation) axis and points up; x (flow) and z are periodic.
//   - Bottom and top walls: layers of frozen / rigidly moving particles at 0.8 d spacing (no bulk
//     particle or r >= 0.13 d intruder fits through), jittered in y for roughness, with fins
//     (rows of wall particles along z) so that the shear is homogeneous (thesis §4.2).
//   - Constant pressure: the top wall is a driven rigid body (mass M, free along y only) pushed
//     by P*A; constant volume: it descends at a fixed speed to the set gap and stays there,
//     and P is measured.
//   - Modified gravity: only the intruders feel a body force, (rho_i - rho_bulk) V g for density
//     intruders or their weight rho_i V g for size intruders (thesis §4.2, §6.2); or full gravity.
//   - Eight intruders placed at random in the upper (sinking) or lower (rising) part of the bed;
//     or a concentrated mixture (intruder.fraction: placed at random; force "mixture", switched on
//     once the mixed bed shears steadily: intruder.force_from_strain).
// Every measurement is a time series in /shear_cell/series plus a steady-window mean with its
// batch-means standard error (attributes steady_mean / steady_se, and the JSON).
// The phases of a run live in src/dem/scenes/shear_cell/: spec (read the case), build (plan the
// lattices, build the cell), record (the series and one sample), drive (compaction, then shear,
// sampling; or the replay of given states), report (steady window, fits, HDF5, JSON). A
// checkpoint keeps the Record and the lid control with the engine, so a restarted run continues
// every series. In replay mode (SceneContext::replay) the LAMMPS import measures dumps with this
// same code.
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "dem/checkpoint.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "dem/scenes/scene_common.hpp"
#include "dem/scenes/shear_cell/report.hpp"

namespace segflow::dem::scenes {
namespace {

using namespace shear_cell;

void declare(Schema& s) {
  s.add_table_doc("shear", "plane shear cell (thesis Ch. 4, 6, 7): geometry, boundary condition, run length");
  s.add(string_key("shear.boundary", std::string("pressure"), {"pressure", "volume"},
                   "pressure: the top wall is pushed by P*A (CP); volume: fixed gap, P measured (CV)"));
  s.add(real_key("shear.pressure", "Pa", 117.0, 0.0, 1e9, "confining pressure P on the top wall (CP)", true));
  s.add(real_key("shear.wall_velocity", "m/s", 1.0, 0.0, 100.0, "top-wall speed U along x (thesis 0.1-4 m/s)", true));
  s.add(real_key("shear.depth", "d", 15.0, 4.0, 200.0,
                 "nominal bed depth between the wall surfaces, in bulk diameters; sets the particle count with fill_phi"));
  s.add(real_key("shear.cv_depth", "d", 0.0, 0.0, 200.0, "CV only: the fixed gap in bulk diameters (0 = depth)"));
  s.add(real_key("shear.fill_phi", "-", 0.58, 0.3, 0.7, "packing fraction assumed to size the bed (N = fill_phi A depth / V)"));
  s.add(real_key("shear.length_x", "d", 8.0, 3.0, 200.0, "periodic length along the flow, in bulk diameters"));
  s.add(real_key("shear.length_z", "d", 6.0, 3.0, 200.0, "periodic length across the flow, in bulk diameters"));
  s.add(real_key("shear.polydispersity", "-", 0.1, 0.0, 0.5,
                 "bulk diameters uniform in d(1-p, 1+p), against crystallisation (thesis: 10-20 %)"));
  s.add(string_key("shear.gravity", std::string("modified"), {"modified", "full"},
                   "modified: only intruders feel a body force; full: every free particle feels g"));
  s.add(real_key("shear.g", "m/s^2", 9.81, 0.0, 1e3, "gravitational acceleration", true));
  s.add(int_key("shear.fins", 2, 0, 50, "fins per wall (rows of wall particles along z)"));
  s.add(real_key("shear.fin_height", "d", 1.5, 0.0, 10.0, "fin height above the wall surface, in bulk diameters"));
  s.add(real_key("shear.lid_mass", "kg", 0.0, 0.0, 1e6, "CP top-wall mass (0 = P A / g, a lid whose weight would give P)"));
  s.add(real_key("shear.lid_damping", "-", 1.0, 0.0, 1e3,
                 "CP: viscous damper on the top wall's vertical speed, c = value (M_lid + M_bed) U/H, against the slow "
                 "bounce of bed and lid; its mean force c <v_lid> vanishes once the gap is steady"));
  s.add(real_key("shear.strain", "-", 40.0, 0.0, 1e6, "total shear strain U t / H", true));
  s.add(real_key("shear.settle_strain", "-", 5.0, 0.0, 1e6, "strain before the steady window may start"));
  s.add(real_key("shear.compress_strain", "-", 4.0, 0.0, 1e3,
                 "strain over which the top wall is lowered at a fixed speed to the gap (CV) or until it carries P A (CP)", true));
  s.add(real_key("shear.sample_strain", "-", 0.05, 0.0, 10.0, "strain between samples of the time series", true));
  s.add(real_key("shear.core_margin", "d", 3.0, 0.0, 50.0,
                 "the homogeneously sheared core excludes this distance from each wall surface (fins, layering)"));
  s.add(real_key("shear.bin_width", "d", 1.0, 0.05, 10.0, "bin width of the velocity profile"));
  s.add(int_key("shear.seed", 1, 0, 2147483647, "random seed: bed, intruder placement, initial velocities"));
  s.add(real_key("shear.batches", "-", 8.0, 2.0, 100.0, "batches for the batch-means standard error"));
  s.add(string_key("shear.series_csv", std::string(""), {}, "also write the time series to this CSV file (\"\" = no)"));

  s.add_table_doc("intruder", "the intruders (thesis: eight, differing in density, size or wetness)");
  s.add(int_key("intruder.count", 8, 0, 10000, "number of intruders"));
  s.add(real_key("intruder.fraction", "-", 0.0, 0.0, 0.9,
                 "a concentrated mixture: the intruder species' volume fraction of the free grains (0 = use "
                 "intruder.count); > 0 sets the count from it and places them at random through the bed"));
  s.add(real_key("intruder.d_ratio", "-", 1.0, 0.2, 4.0, "intruder diameter / bulk diameter r (thesis 0.35-1)"));
  s.add(string_key("intruder.force", std::string("auto"), {"auto", "net", "weight", "mixture", "none"},
                   "modified gravity: net = (rho_i - rho_bulk) V g, weight = rho_i V g, mixture = (rho_i - rho_mean) V g on "
                   "every free grain (rho_mean their volume mean: no net body force, the lid's pressure through a mixed "
                   "bed; once it segregates, the pressure between the layers falls), auto = net if the densities "
                   "differ else weight"));
  s.add(real_key("intruder.force_from_strain", "-", 0.0, 0.0, 1e6,
                 "modified gravity: the intruder force starts at this strain, once the compaction has ended (0 = "
                 "from the start); a later start keeps a mixed bed mixed until it shears steadily (else the forced "
                 "grains fall through the loose fill while the lid lowers)"));
  s.add(string_key("intruder.placement", std::string("auto"), {"auto", "upper", "lower", "mixed"},
                   "where they start: auto = upper part if they sink, lower part if they rise (mixed if "
                   "intruder.fraction > 0); mixed = random sites through the whole bed"));
  s.add(real_key("intruder.fit_from_strain", "-", 4.0, 0.0, 1e6, "strain before the segregation-velocity fit may start"));
  s.add(real_key("intruder.min_fit_strain", "-", 0.5, 0.0, 1e6,
                 "an intruder's in-core track must last this strain to enter the fit"));
  s.add(real_key("intruder.window_strain", "-", 10.0, 0.0, 1e6,
                 "second estimator: each intruder's slope of y(t) over this strain from fit_from_strain, in the core "
                 "or not (no selection of tracks, unbiased when diffusion dominates the drift); 0 = off"));
  declare_material_table(s, "intruder", "intruder material");
  declare_stiffness(s);
}

// The stepped run: from the built cell (a first sample) or from a checkpoint (its series), then
// compaction and shear, and the checkpoint of the last regular sample.
void step(Cell& cell, const Spec& sp, const Plan& g, const Schedule& sc, LidControl& lc, Record& rec,
          const SceneContext& ctx) {
  if (!ctx.restart_from.empty()) {  // continue the run (and its series) where the checkpoint left it
    const SceneState st = read_checkpoint(*cell.eng, ctx.restart_from);
    if (!st.count("shear_cell"))
      throw InputError("checkpoint '" + ctx.restart_from + "' holds no shear_cell scene state");
    rec.load(st);
    lc.load(st, cell, sp);
  } else {
    sample(cell, sp, g, cell.eng->time(), sc.t_settle, rec);
  }
  const Record regular = drive(cell, sp, g, sc, lc, rec, ctx);
  if (!ctx.checkpoint_to.empty()) {
    SceneState st{{"shear_cell", {1.0}}};
    regular.save(st);
    lc.save(st);
    write_checkpoint(*cell.eng, ctx.checkpoint_to, st);
  }
}

nlohmann::json run(const Case& c, const SceneContext& ctx, Hdf5File& out) {
  const auto wall_t0 = std::chrono::steady_clock::now();
  check_output_key(c, "shear.series_csv");
  const Spec sp = read_spec(c);
  const Plan g = plan_cell(sp);
  Cell cell = build_cell(c, sp, g);
  Record rec(c, sp, g);
  const Schedule sc = schedule(c, sp, cell.eng->dt());
  LidControl lc = start_lid(cell, sp, g, sc.t_compress);
  lc.lid_c = lid_damping(c, cell, sp);
  // The LAMMPS export (src/dem/lammps) reads the built cell and the numbers of its drive here.
  if (ctx.built && ctx.built(*cell.eng, {{"y_bottom", g.y_b}, {"y_top", cell.top_surface(g)},
                                         {"y_aim", sp.cp ? g.y_b + sp.depth : g.y_t_target},
                                         {"v_descend", lc.descending ? -cell.eng->motion_group(cell.lid_group).velocity.y : 0.0},
                                         {"lid_group", cell.lid_group}, {"lid_damping", lc.lid_c}, {"pressure", sp.P_set},
                                         {"area", sp.A}, {"gamma_nominal", sp.gamma_nom}, {"total_steps", sc.total_steps},
                                         {"sample_steps", sc.sample_steps}, {"t_settle", sc.t_settle},
                                         {"intruder_force", sp.f_intr}, {"core_margin", sp.margin}, {"bin_width", rec.bw},
                                         {"wall_diameter", g.dw}}))
    return {};
  long replayed = 0;
  if (ctx.replay) {
    if (!ctx.restart_from.empty()) throw std::logic_error("shear_cell: replay and restart exclude each other");
    replayed = replay(cell, sp, g, sc, lc, rec, ctx);
    if (replayed == 0) throw InputError("shear_cell replay: no state to measure");
  } else {
    step(cell, sp, g, sc, lc, rec, ctx);
  }

  const double t_steady = steady_start(rec, sp, sc, lc);
  nlohmann::json steady = write_series(rec, t_steady, sp.batches, out);
  const IntruderFit fit = fit_intruders(c, sp, rec);
  write_intruders(fit, rec, sp.n_intr, out);
  write_profiles(rec, out);
  out.attr("/shear_cell", "steady_window_start", t_steady);
  out.attr("/shear_cell", "compaction_end", lc.t_handover);
  out.attr("/shear_cell", "dt", cell.eng->dt());
  out.attr("/shear_cell", "particles_free", static_cast<long>(cell.bulk_ids.size() + cell.intr_ids.size()));
  out.attr("/shear_cell", "particles_wall", static_cast<long>(cell.bottom.size() + cell.lid.size()));
  if (!c.str("shear.series_csv").empty()) write_series_csv(c, "shear.series_csv", rec.S);

  nlohmann::json j;
  summary_rheology(j, rec, cell, sp, t_steady, steady);
  summary_segregation(j, c, sp, fit);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  summary_run(j, cell, sp, fit, t_steady, rec, lc, wall_s);
  if (replayed > 0) {
    j["replayed_states"] = replayed;
    if (!std::isfinite(lc.t_handover))
      j["warnings"].push_back("the lid never stopped descending in these states: the compaction did not end");
  }
  return j;
}

const SceneRegistry::Registration reg({"shear_cell",
                                        "plane shear cell: CP/CV, rough finned walls, modified or full gravity, "
                                        "intruders; phi, z, T, mu_eff, I, segregation velocity",
                                        declare, run, true, [](const Case& c) { read_spec(c); }});

}  // namespace
}  // namespace segflow::dem::scenes
