// `segflow dem --case NAME|PATH`: run a DEM scene; `segflow dem export` / `dem measure`: the
// LAMMPS bridge (src/dem/lammps).
#include <omp.h>

#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "cli/default_folder.hpp"
#include "core/case_paths.hpp"
#include "dem/dem_case.hpp"
#include "dem/lammps/export.hpp"
#include "dem/lammps/measure.hpp"
#include "dem/scene.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::cli {
namespace {

struct DemOptions {
  std::string case_name, out, restart, checkpoint;
  std::vector<std::string> sets;
  bool json = false, quiet = false, list = false;
  int threads = 0;
  // dem export / dem measure (the LAMMPS bridge, src/dem/lammps)
  std::string format = "lammps", export_case, export_dir;
  std::vector<std::string> dumps;
  CLI::App* export_cmd = nullptr;
  CLI::App* measure_cmd = nullptr;
} opt;

Case read_dem_case(const std::string& name, const std::vector<std::string>& sets) {
  RawCase raw = RawCase::from_file(resolve_case_path(name));
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  raw.apply(overrides);
  return dem::load_dem_case(raw);
}

int run_export() {
  const Case c = read_dem_case(opt.export_case, opt.sets);
  if (!std::filesystem::is_directory(opt.export_dir))
    throw InputError("output directory '" + opt.export_dir + "' (OUTDIR of dem export) does not exist");
  const auto s = dem::lammps::export_lammps(c, opt.export_dir);
  std::cout << "segflow dem export: " << c.str("scene.kind") << " -> " << opt.export_dir << "\n";
  for (const auto& f : s.files) std::cout << "  wrote " << f << "\n";
  for (const auto& n : s.notes) std::cout << "  contact: " << n << "\n";
  std::cout << "  run it:  cd " << opt.export_dir << " && mpirun -n K lmp -in in.segflow\n"
            << "  measure: segflow dem measure --lammps-dump " << opt.export_dir << "/dump.segflow --case " << opt.export_case << "\n";
  return 0;
}

int run_measure() {
  const Case c = read_dem_case(opt.case_name, opt.sets);
  std::string out = opt.out;
  if (out.empty()) out = std::filesystem::path(resolve_case_path(opt.case_name)).stem().string() + "_lammps.h5";
  const auto dir = std::filesystem::absolute(out).parent_path();
  if (!std::filesystem::is_directory(dir)) throw InputError("output directory '" + dir.string() + "' (from --out) does not exist");
  Hdf5File h5(out);
  h5.attr("/", "case", c.to_toml());
  h5.attr("/", "scene", c.str("scene.kind"));
  h5.attr("/", "segflow_version", std::string(SEGFLOW_VERSION));
  nlohmann::json j = dem::lammps::measure_lammps(c, opt.dumps, h5, dir.string());
  h5.commit();
  j["output"] = out;
  j["scene"] = c.str("scene.kind");
  if (opt.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "segflow dem measure: " << j["scene"].get<std::string>() << " from " << opt.dumps.size() << " LAMMPS dump(s) -> " << out << "\n";
    for (const auto& [k, v] : j.items())
      if (k != "units" && k != "warnings" && k != "output" && k != "scene")
        std::cout << "  " << k << " = " << v.dump() << (j["units"].contains(k) ? " " + j["units"][k].get<std::string>() : "") << "\n";
  }
  for (const auto& w : j["warnings"]) std::cerr << "segflow dem measure: warning: " << w.get<std::string>() << "\n";
  return 0;
}

template <class R>
void list_laws(const char* kind) {
  std::cout << kind << ":\n";
  for (const auto& [name, e] : R::instance().entries()) {
    std::cout << "  " << name << "  " << e.description << "\n      " << e.equation << "\n      ref: "
              << e.reference << "\n      regime: " << e.regime << "\n";
    for (const auto& p : e.params)
      std::cout << "      " << p.name << " [" << p.unit << "] default " << p.default_value << ", range "
                << p.range_str() << ": " << p.doc << "\n";
  }
}

int list_all() {
  std::cout << "DEM scenes (scene.kind):\n";
  for (const auto& [name, s] : dem::SceneRegistry::instance().entries()) std::cout << "  " << name << "  " << s.description << "\n";
  list_laws<dem::NormalLawRegistry>("normal contact laws (dem.normal_law)");
  list_laws<dem::TangentialLawRegistry>("tangential contact laws (dem.tangential_law)");
  list_laws<dem::BridgeLawRegistry>("liquid-bridge laws (dem.bridge_law; parameters in [bridge])");
  return 0;
}

int run_dem() {
  if (opt.export_cmd->parsed()) return run_export();
  if (opt.measure_cmd->parsed()) return run_measure();
  if (opt.list) return list_all();
  if (opt.case_name.empty()) throw InputError("segflow dem: give --case NAME|PATH (or --list)");
  const std::string path = resolve_case_path(opt.case_name);
  RawCase raw = RawCase::from_file(path);
  std::vector<Override> overrides;
  for (const auto& s : opt.sets) overrides.push_back(parse_override(s));
  raw.apply(overrides);
  const Case c = dem::load_dem_case(raw);
  std::string out = opt.out;
  DefaultFolder folder;
  if (out.empty()) {  // as continuum runs: a folder named after the case
    const std::string stem = std::filesystem::path(path).stem().string();
    folder.create(stem + "_out");
    out = (folder.path / (stem + "_dem.h5")).string();
  }
  check_destination(out, "--out");  // every destination before any work (exit 2)
  if (!opt.checkpoint.empty()) check_destination(opt.checkpoint, "--checkpoint");
  if (!opt.restart.empty() && !std::filesystem::exists(opt.restart))
    throw InputError("restart checkpoint '" + opt.restart + "' (from --restart) does not exist");
  if (opt.threads > 0) omp_set_num_threads(opt.threads);

  const dem::Scene& scene = dem::SceneRegistry::instance().get(c.str("scene.kind"));
  if ((!opt.restart.empty() || !opt.checkpoint.empty()) && !scene.runs_in_time)
    throw InputError("scene '" + scene.name + "' is not a time-stepped run: --restart and --checkpoint do not apply");
  dem::SceneContext ctx;
  ctx.progress = !opt.quiet && !opt.json;
  ctx.restart_from = opt.restart;
  ctx.checkpoint_to = opt.checkpoint;
  Hdf5File h5(out);
  h5.attr("/", "case", c.to_toml());
  h5.attr("/", "scene", scene.name);
  h5.attr("/", "segflow_version", std::string(SEGFLOW_VERSION));
  nlohmann::json j = scene.run(c, ctx, h5);
  h5.commit();
  j["output"] = out;
  j["scene"] = scene.name;
  j["case_resolved_toml"] = c.to_toml();  // the run's conditions, for `segflow rank`
  if (opt.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "segflow dem: " << scene.name << " (" << path << ") -> " << out << "\n";
    for (const auto& [k, v] : j.items())
      if (k != "units" && k != "warnings" && k != "output" && k != "scene" && k != "case_resolved_toml")
        std::cout << "  " << k << " = " << v.dump()
                  << (j["units"].contains(k) ? " " + j["units"][k].get<std::string>() : "") << "\n";
  }
  for (const auto& w : j["warnings"]) std::cerr << "segflow dem: warning: " << w.get<std::string>() << "\n";
  return 0;
}

const Commands::Registration reg({"dem", "run a DEM scene (cases/impact.toml, ...)",
                                  [](CLI::App& sub) -> std::function<int()> {
                                    sub.add_option("--case", opt.case_name, "case NAME (cases/NAME.toml) or PATH");
                                    sub.add_flag("--list", opt.list, "list the DEM scenes and contact laws with their equations and parameters");
                                    sub.add_option("--set", opt.sets, "override a case key: --set table.key=value")->take_all();
                                    sub.add_option("--out", opt.out, "HDF5 output file (default: <case>_out/<case>_dem.h5)");
                                    sub.add_flag("--json", opt.json, "print one JSON summary object on stdout");
                                    sub.add_flag("--quiet", opt.quiet, "no progress bar");
                                    sub.add_option("--threads", opt.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)");
                                    sub.add_option("--restart", opt.restart, "continue from this HDF5 checkpoint (scenes that run in time)");
                                    sub.add_option("--checkpoint", opt.checkpoint, "write an HDF5 checkpoint at the end (scenes that run in time)");
                                    opt.export_cmd = sub.add_subcommand(
                                        "export", "write the scene as a LAMMPS deck + data file: dem export --format lammps CASE OUTDIR");
                                    opt.export_cmd->add_option("--format", opt.format, "lammps")->check(CLI::IsMember({"lammps"}));
                                    opt.export_cmd->add_option("case", opt.export_case, "case NAME or PATH (shear_cell or tumbler scene)")->required();
                                    opt.export_cmd->add_option("outdir", opt.export_dir, "existing directory for in.segflow, data.segflow")->required();
                                    opt.export_cmd->add_option("--set", opt.sets, "override a case key")->take_all();
                                    opt.measure_cmd = sub.add_subcommand(
                                        "measure", "segflow's measurements of LAMMPS dumps of an exported scene (same HDF5/JSON as segflow dem)");
                                    opt.measure_cmd->add_option("--lammps-dump", opt.dumps, "dump file(s), in time order")->required()->expected(1, -1);
                                    opt.measure_cmd->add_option("--case", opt.case_name, "the case that was exported")->required();
                                    opt.measure_cmd->add_option("--set", opt.sets, "the overrides given to dem export")->take_all();
                                    opt.measure_cmd->add_option("--out", opt.out, "HDF5 output (default <case>_lammps.h5)");
                                    opt.measure_cmd->add_flag("--json", opt.json, "print one JSON summary object");
                                    return run_dem;
                                  }});

}  // namespace
}  // namespace segflow::cli
