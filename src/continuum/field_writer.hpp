// The output seam of the continuum geometries: each geometry's fields (HDF5 groups, XDMF) and
// pictures (PNG) are written by its own output file (tumbler_output.cpp, shear_cell_output.cpp),
// which registers a FieldWriterEntry under the geometry's name. The problem classes hold no
// output code; continuum_writer.cpp writes what every run shares and then calls the entry.
#pragma once
#include <functional>
#include <string>

#include "continuum/problem.hpp"
#include "core/registry.hpp"

namespace segflow {

class Hdf5File;

struct FieldWriterEntry {
  std::string name;  // the geometry's registry name
  // Fields of state c at time t into an open HDF5 file (and any sidecar next to it).
  std::function<void(const ContinuumProblem&, Hdf5File&, double t, const double* c)> fields;
  // PNG pictures for a person to look at, named stem + suffix; may be empty (no pictures).
  std::function<void(const ContinuumProblem&, const std::string& stem, double t, const double* c)> pictures;
};

using FieldWriterRegistry = NamedRegistry<FieldWriterEntry>;

// The entry of `problem.name()`, or nullptr for a geometry without one.
inline const FieldWriterEntry* field_writer_for(const ContinuumProblem& problem) {
  return FieldWriterRegistry::instance().find(problem.name());
}

}  // namespace segflow
