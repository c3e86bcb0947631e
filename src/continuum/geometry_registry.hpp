// Continuum geometries by name (shear_cell, tumbler): each declares its case keys and builds
// a ContinuumProblem. Adding a geometry touches one file plus its test.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "continuum/problem.hpp"
#include "core/registry.hpp"

namespace segflow {

class Case;
class Schema;
class Closure;
class DiffusionModel;
struct Mixture;
struct ClosureContext;

// What every geometry receives besides its own keys.
struct ProblemInputs {
  const Case* c = nullptr;
  const Mixture* mixture = nullptr;
  const ClosureContext* closure_context = nullptr;
  std::shared_ptr<const Closure> closure;
  std::shared_ptr<const DiffusionModel> diffusion;
  std::vector<std::string> warnings;  // collected while reading the case
};

struct GeometryEntry {
  std::string name;
  std::string description;
  std::function<void(Schema&)> declare_keys;
  std::function<std::unique_ptr<ContinuumProblem>(const ProblemInputs&)> make;
};

using GeometryRegistry = NamedRegistry<GeometryEntry>;

}  // namespace segflow
