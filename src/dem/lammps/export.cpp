#include "dem/lammps/export.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "dem/engine.hpp"
#include "dem/lammps/contact_translation.hpp"
#include "dem/lammps/data_file.hpp"
#include "dem/scene.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::dem::lammps {
namespace {

// Walls move by prescription in LAMMPS (never integrated); a huge density makes the effective
// mass of a particle-wall contact the particle's own, as for segflow's walls.
constexpr double kWallDensityFactor = 1e9;

const char* kDumpColumns = "id type radius x y z vx vy vz fx fy fz omegax omegay omegaz";

struct Deck {
  std::ostringstream s;
  template <class T>
  Deck& operator<<(const T& v) {
    s << v;
    return *this;
  }
};

// Units, atoms, contact law between every pair of types, neighbour list and time step.
void deck_head(Deck& d, const Case& c, const Engine& e, const std::string& boundary, const std::vector<Material>& type_mat,
               const ContactTranslation& ct, const std::string& exclude) {
  d << "# LAMMPS deck written by segflow " << SEGFLOW_VERSION << " (segflow dem export --format lammps)\n"
    << "# scene " << c.str("scene.kind") << ": " << c.str("case.title") << "\n"
    << "# run:  mpirun -n K lmp -in in.segflow      then:  segflow dem measure --lammps-dump dump.segflow --case CASE\n";
  for (const auto& n : ct.notes) d << "# contact: " << n << "\n";
  d << "units si\natom_style sphere\natom_modify map array\nboundary " << boundary << "\nnewton off\ncomm_modify vel yes\n"
    << "read_data data.segflow\n"
    << "pair_style granular\n";
  for (std::size_t a = 0; a < type_mat.size(); ++a)
    for (std::size_t b = a; b < type_mat.size(); ++b)
      d << "pair_coeff " << a + 1 << " " << b + 1 << " " << ct.pair(type_mat[a], type_mat[b]).args << "\n";
  d << "neighbor " << num(e.skin()) << " bin\nneigh_modify delay 0 every 1 check yes" << exclude << "\n"
    << "timestep " << num(e.dt()) << "\n";
}

ExportSummary shear_cell_deck(const Case& c, const Engine& e, const nlohmann::json& L, const std::string& dir) {
  using namespace shear_types;
  const auto& mats = e.materials();  // 0 bulk, 1 intruder, 2 wall
  AtomTypes t;
  t.count = count;
  const int lid_group = L["lid_group"];
  const MotionGroup& G = e.motion_group(lid_group);
  double lid_volume = 0;
  long n_lid = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (e.motion(static_cast<int>(i)) == Motion::Prescribed) {
      lid_volume += 4.0 / 3.0 * M_PI * std::pow(e.radii()[i], 3);
      ++n_lid;
    }
  for (std::size_t i = 0; i < e.size(); ++i) {
    const Motion m = e.motion(static_cast<int>(i));
    const int ty = m == Motion::Frozen ? bottom : m == Motion::Prescribed ? lid : e.material_of(static_cast<int>(i)) == 1 ? intruder : bulk;
    t.type.push_back(ty);
    // The lid is one rigid body of the scene's lid mass: its atoms share that mass by volume.
    t.density.push_back(ty == bottom ? kWallDensityFactor * engine_density(e, i) : ty == lid ? G.mass / lid_volume : engine_density(e, i));
  }
  write_data_file(dir + "/data.segflow", e, t, c.str("case.title"));
  // The scene's characteristic collision speed (its time-step criterion): 2 gamma_dot d or sqrt(g d).
  const double v_char = std::max(2.0 * L["gamma_nominal"].get<double>() * c.real("particle.d"), std::sqrt(c.real("shear.g") * c.real("particle.d")));
  const ContactTranslation ct = translate_contact(c, v_char);
  Deck d;
  deck_head(d, c, e, "p f p", {mats[0], mats[1], mats[2], mats[2]}, ct, " exclude type 3 3 exclude type 4 4 exclude type 3 4");
  const bool cp = c.str("shear.boundary") == "pressure";
  const double U = c.real("shear.wall_velocity"), PA = L["pressure"].get<double>() * L["area"].get<double>();
  const long total = L["total_steps"], every = L["sample_steps"];
  d << "group bulk type 1\ngroup intruder type 2\ngroup bottom type 3\ngroup lid type 4\ngroup free type 1 2\n";
  for (const auto& w : e.walls())  // the plane behind the bottom layer
    d << "fix floor free wall/gran granular " << ct.pair(mats[0], mats[w.material]).args << " yplane " << num(w.point.y) << " NULL\n";
  d << "fix integrate free nve/sphere\n";
  if (c.str("shear.gravity") == "modified") {
    d << "# modified gravity: only the intruders feel a body force, (rho_i - rho_bulk) V g or their weight\n"
      << "fix intruder_force intruder addforce 0 " << num(L["intruder_force"].get<double>()) << " 0\n";
  } else {
    d << "fix gravity free gravity " << num(c.real("shear.g")) << " vector 0 -1 0\n";
  }
  d << "dump frames all custom " << every << " dump.segflow " << kDumpColumns << "\n"
    << "dump_modify frames sort id format float %.17g\n"
    << "thermo " << every << "\n";
  // Compaction: the top wall comes down at a fixed speed, as in segflow.
  const double vd = L["v_descend"], gap0 = L["y_top"].get<double>() - L["y_bottom"].get<double>();
  d << "# compaction: the top wall descends at " << num(vd) << " m/s\n"
    << "fix lid_move lid move linear " << num(U) << " " << num(-vd) << " 0\n";
  if (!cp) {
    const long n = vd > 0 ? static_cast<long>(std::ceil((L["y_top"].get<double>() - L["y_aim"].get<double>()) / (vd * e.dt()))) : 0;
    d << "run " << std::min(n, total) << "\nunfix lid_move\nfix lid_move lid move linear " << num(U) << " 0 0\n";
  } else {
    // Hand over to the driven lid once the bed carries P A (the smaller of the two wall loads,
    // averaged over a quarter strain) or the gap has halved, as segflow's scene does.
    const long win = std::max<long>(1, std::lround(0.25 / (L["gamma_nominal"].get<double>() * e.dt())));
    d << "compute lid_f lid reduce sum fy\ncompute bottom_f bottom reduce sum fy\n"
      << "variable load equal 0.5*(c_lid_f-c_bottom_f-abs(c_lid_f+c_bottom_f))\n"  // min(F_lid, -F_bottom)
      << "fix load_avg all ave/time 1 1 1 v_load ave window " << win << "\n"
      << "variable gap equal " << num(gap0) << "-" << num(vd) << "*step*dt\n"
      << "variable handover equal (f_load_avg>=" << num(PA) << ")||(v_gap<=" << num(0.5 * c.real("shear.depth") * c.real("particle.d")) << ")\n"
      << "fix handover all halt 1 v_handover > 0.5 error continue\n"
      << "run " << total << " upto\nunfix handover\nunfix lid_move\nunfix load_avg\n"
      << "velocity lid set " << num(U) << " 0 0\n"
      << "# constant pressure: the lid is one rigid body free along y only, pushed by P A, with segflow's damper\n"
      << "variable lid_fy equal (" << num(-PA) << "-" << num(L["lid_damping"].get<double>()) << "*vcm(lid,y))/" << n_lid << "\n"
      << "fix lid_load lid addforce 0 v_lid_fy 0\n"
      << "fix lid_body lid rigid single force * off on off torque * off off off\n";
  }
  d << "run " << total << " upto\n";
  std::ofstream(dir + "/in.segflow") << d.s.str();
  ExportSummary s;
  s.notes = ct.notes;
  s.layout = L;
  s.layout["lid_atoms"] = n_lid;
  s.layout["lid_force_per_atom"] = cp ? "(-P A - lid_damping vcm_y) / lid_atoms, added to each lid atom's fy after the handover" : "none";
  s.files = {dir + "/in.segflow", dir + "/data.segflow"};
  return s;
}

ExportSummary tumbler_deck(const Case& c, const Engine& e, const nlohmann::json& L, const std::string& dir) {
  using namespace tumbler_types;
  const auto& mats = e.materials();  // 0 species 1, 1 species 2, 2 wall
  AtomTypes t;
  t.count = count;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const bool w = e.motion(static_cast<int>(i)) != Motion::Free;
    t.type.push_back(w ? wall : e.material_of(static_cast<int>(i)) == 1 ? species2 : species1);
    t.density.push_back((w ? kWallDensityFactor : 1.0) * engine_density(e, i));
  }
  write_data_file(dir + "/data.segflow", e, t, c.str("case.title"));
  const double g = L["g"], omega = L["omega"], R = L["radius"];
  const ContactTranslation ct = translate_contact(c, std::max(2.0 * std::sqrt(g * c.real("particle.d")), omega * R));
  Deck d;
  deck_head(d, c, e, "f f p", {mats[0], mats[1], mats[2]}, ct, " exclude type 3 3");
  d << "group free type 1 2\ngroup wall type 3\n";
  for (const auto& w : e.walls())
    if (w.kind == Wall::Kind::Cylinder)
      d << "# backstop behind the particle ring (static here; segflow's spins, but nothing reaches it through the ring)\n"
        << "fix backstop free wall/gran granular " << ct.pair(mats[0], mats[w.material]).args << " zcylinder " << num(w.radius) << "\n";
  d << "fix integrate free nve/sphere\nfix gravity free gravity " << num(g) << " vector 0 -1 0\n"
    << "# settling at rest\nrun " << L["settle_steps"].get<long>() << "\n"
    << "reset_timestep 0\n"
    << "dump frames all custom " << L["sample_every"].get<long>() << " dump.segflow " << kDumpColumns << "\n"
    << "dump_modify frames sort id format float %.17g\n"
    << "thermo " << L["sample_every"].get<long>() << "\n";
  if (omega > 0)
    d << "fix drum wall move rotate 0 0 0 0 0 1 " << num(2.0 * M_PI / omega) << "\n";
  d << "run " << L["rot_steps"].get<long>() << "\n";
  std::ofstream(dir + "/in.segflow") << d.s.str();
  ExportSummary s;
  s.notes = ct.notes;
  s.layout = L;
  s.files = {dir + "/in.segflow", dir + "/data.segflow"};
  return s;
}

}  // namespace

BuiltScene build_scene(const Case& c, const std::string& scratch_dir,
                       const std::function<void(const Engine&, const nlohmann::json&)>& use) {
  const std::string kind = c.str("scene.kind");
  if (kind != "shear_cell" && kind != "tumbler")
    c.fail("scene.kind", "exchangeable with LAMMPS: shear_cell, tumbler (not '" + kind + "')");
  const Scene& scene = SceneRegistry::instance().get(kind);
  BuiltScene b;
  SceneContext ctx;
  ctx.progress = false;
  ctx.built = [&](const Engine& e, const nlohmann::json& layout) {
    b.layout = layout;
    b.dt = e.dt();
    b.radius = e.radii();
    for (std::size_t i = 0; i < e.size(); ++i) b.mass.push_back(e.masses()[i]);
    if (use) use(e, layout);
    b.ok = true;
    return true;
  };
  Hdf5File scratch(scratch_dir + "/.segflow_scene_scratch.h5");  // the scene wants a file; never committed
  scene.run(c, ctx, scratch);
  if (!b.ok) throw std::logic_error("scene '" + kind + "' did not report its built state");
  return b;
}

ExportSummary export_lammps(const Case& c, const std::string& outdir) {
  if (!std::filesystem::is_directory(outdir)) throw InputError("output directory '" + outdir + "' does not exist");
  const std::string kind = c.str("scene.kind");
  ExportSummary out;
  build_scene(c, outdir, [&](const Engine& e, const nlohmann::json& layout) {
    out = kind == "shear_cell" ? shear_cell_deck(c, e, layout, outdir) : tumbler_deck(c, e, layout, outdir);
  });
  nlohmann::json side = {{"scene", kind}, {"case", c.to_toml()}, {"layout", out.layout}, {"notes", out.notes},
                         {"segflow_version", SEGFLOW_VERSION}, {"dump", "dump.segflow"}};
  std::ofstream(outdir + "/segflow_export.json") << side.dump(2) << "\n";
  out.files.push_back(outdir + "/segflow_export.json");
  return out;
}

}  // namespace segflow::dem::lammps
