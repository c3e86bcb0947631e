// `segflow dem export --format lammps CASE OUTDIR`: builds the case's scene exactly as `segflow
// dem` does (same packing, same seeds), stops before the first step, and writes OUTDIR/in.segflow
// (the LAMMPS input deck), OUTDIR/data.segflow (the packing) and OUTDIR/segflow_export.json (the
// scene's numbers that `segflow dem measure` needs). The deck runs unchanged with
// `mpirun -n K lmp -in in.segflow` from OUTDIR and writes OUTDIR/dump.segflow.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/case.hpp"

namespace segflow::dem {
class Engine;
}

namespace segflow::dem::lammps {

struct ExportSummary {
  std::vector<std::string> files;
  std::vector<std::string> notes;  // what LAMMPS lacks and what the deck substitutes
  nlohmann::json layout;           // the scene's numbers (also in segflow_export.json)
};

ExportSummary export_lammps(const Case& c, const std::string& outdir);

// The case's scene built as `segflow dem` builds it, stopped before its first step: its layout
// numbers, time step, and per-particle radius and mass (engine index = LAMMPS id - 1). `use`, when
// given, sees the built engine. `scratch_dir` receives a temporary file that is removed again.
struct BuiltScene {
  nlohmann::json layout;
  double dt = 0.0;
  std::vector<double> radius, mass;
  bool ok = false;
};
BuiltScene build_scene(const Case& c, const std::string& scratch_dir,
                       const std::function<void(const Engine&, const nlohmann::json&)>& use = {});

// Atom types of the exported scenes (the dump reader's consumers rely on them).
namespace shear_types { constexpr int bulk = 1, intruder = 2, bottom = 3, lid = 4, count = 4; }
namespace tumbler_types { constexpr int species1 = 1, species2 = 2, wall = 3, count = 3; }

}  // namespace segflow::dem::lammps
