// Makes the closure and diffusion registries visible to `segflow list` and `segflow describe`.
// A closure's description ends with the values of every shipped parameter set.
#include "models/closure.hpp"
#include "models/diffusion.hpp"
#include "models/parameter_set.hpp"

namespace segflow {
namespace {
bool list_closures() {
  add_to_catalogue<ClosureRegistry>("models");
  CatalogueKind& k = catalogue()["models"];
  k.describe = [](const std::string& name, std::string& text) {
    const auto* e = ClosureRegistry::instance().find(name);
    if (!e) return false;
    text = describe_entry(*e) + describe_parameter_sets(e->params, name.rfind("rheology", 0) == 0);
    return true;
  };
  return true;
}
const bool closures_listed = list_closures();
const bool diffusion_listed = add_to_catalogue<DiffusionRegistry>("diffusion");
}  // namespace
}  // namespace segflow
