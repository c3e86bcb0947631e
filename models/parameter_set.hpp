// Named parameter sets of the closures (src/physics.md §8 D1): `dem-fit` (the default: fitted to
// segflow's own DEM shear cell, with the DEM case, commit, seeds and standard errors), `thesis`
// (the thesis' printed constants, i.e. the declared ParamSpec defaults), or a TOML file that
// `segflow calibrate` wrote. A case chooses one with `closure.parameter_set`; every [rheology]
// and [closure] key the case gives itself wins over the set.
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/params.hpp"

namespace segflow {

// One DEM series a set was fitted to.
struct DemSource {
  std::string what;       // which parameters it determined
  std::string dem_case;   // base case of `segflow dem`
  std::string overrides;  // the --set overrides
  std::string commit;     // commit of the binary that ran it
  std::vector<long> seeds;
  std::vector<std::string> runs;  // stored outputs (JSON summaries)
};

struct ParameterSet {
  std::string name;         // "dem-fit", "thesis", or the set's own name in a file
  std::string description;  // one line
  std::string origin;       // "built-in" or the file path
  std::string fitted_by;    // command that produced it
  std::string commit;       // commit of the fit
  ParamValues rheology;     // [rheology] values (positions point into the set's file)
  ParamValues closure;      // [closure] values (the union over closures; each takes its own)
  std::map<std::string, double> se;  // "rheology.z_c", "closure.k" -> standard error
  std::vector<DemSource> dem;
  // Values that are the thesis' (not fitted) although the set carries them, and why.
  std::map<std::string, std::string> notes;  // "closure.beta" -> "held fixed at 1"
  nlohmann::json provenance_json() const;
  std::string provenance_line() const;  // one line for the printed summary
};

// Parses a set from TOML text (the format `segflow calibrate` writes); InputError names
// label:line:column and the key. Keys are checked against [rheology] and every closure's
// parameters (unknown names, ranges).
ParameterSet parse_parameter_set(const std::string& toml_text, const std::string& label);
// The shipped sets: "dem-fit" (models/parameter_sets/dem-fit.toml, compiled in) and "thesis".
std::vector<std::string> builtin_parameter_set_names();
const ParameterSet& builtin_parameter_set(const std::string& name);
// A built-in name, or a path to a .toml file (relative paths: to `relative_to`'s directory first,
// then the working directory). Errors are reported at `where` under `key`.
ParameterSet load_parameter_set(const std::string& name_or_path, const std::string& relative_to,
                                const SourcePos& where, const std::string& key);

constexpr const char* kParameterSetKey = "closure.parameter_set";
constexpr const char* kDefaultParameterSet = "dem-fit";
void declare_parameter_set_key(Schema& s);

// What a run used, for its summary: the set and which keys came from it.
struct ParameterSetChoice {
  std::string name, origin, provenance;
  std::vector<std::string> from_set;    // "rheology.z_c = 3.56 +- 0.11", ...
  std::vector<std::string> from_case;   // keys the case gave itself (they win)
  nlohmann::json json() const;
  std::string summary_line() const;
};

// The [rheology] and [closure] values a closure is built from: the case's own values over the
// chosen set's. Only the keys `closure_specs` declares are taken from the set's [closure].
struct ClosureInputs {
  ParamValues rheology, closure;
  ParameterSetChoice choice;
};
ClosureInputs apply_parameter_set(const Case& c, const std::vector<ParamSpec>& closure_specs);
// The same for a given set (used by `segflow closure` and the tests).
ClosureInputs apply_parameter_set(const ParameterSet& set, const std::vector<ParamSpec>& closure_specs,
                                  const ParamValues& rheology_given, const ParamValues& closure_given);

// `segflow describe MODEL`: the values of every shipped set for the model's parameters.
std::string describe_parameter_sets(const std::vector<ParamSpec>& closure_specs, bool uses_rheology);

}  // namespace segflow
