// Writers for a continuum run: the JSON summary for scripts, the HDF5 file (series, resolved
// case, version and solver statistics as attributes; the geometry's fields through its
// field_writer.hpp entry), the geometry's pictures, the human-readable summary.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"

namespace segflow {

nlohmann::json solver_stats_json(const SolverStats& s);
nlohmann::json continuum_summary_json(const LoadedCase& L, const ContinuumResult& r, const std::string& out_path);
void write_continuum_h5(const std::string& path, const LoadedCase& L, const ContinuumResult& r);
// PNG pictures of the final state, named stem + a suffix per picture (none for some geometries).
void write_continuum_pictures(const std::string& stem, const LoadedCase& L, const ContinuumResult& r);
std::string continuum_summary_text(const LoadedCase& L, const ContinuumResult& r, const std::string& out_path);

}  // namespace segflow
