// Name -> factory registry, one per plugin kind (closures, diffusion models, contact laws).
// A model registers itself from its own file with a static `Registration` object, declaring
// a name, a one-line description, its equation and thesis reference, its validity regime and
// its parameters (units, defaults, ranges). Unknown names are rejected with the valid list.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/params.hpp"

namespace segflow {

// The one registry template: entries of any plugin kind, keyed by `Entry::name`, added from
// their own file by a static `Registration`. Every plugin kind (closures, diffusion models,
// contact laws, geometries, DEM scenes, subcommands) is a `NamedRegistry` of its entry type.
// Unknown names are rejected with the list of valid ones.
template <class Entry>
class NamedRegistry {
 public:
  static NamedRegistry& instance() {
    static NamedRegistry r;
    return r;
  }

  // A name registered twice is a build defect (typically a copied plug-in that kept its
  // original's name): refused, so that neither entry silently replaces the other.
  void add(Entry e) {
    std::string key = e.name;
    if (entries_.count(key))
      throw std::logic_error("registry: the name '" + key +
                             "' is registered twice (two plug-in files declare it; "
                             "rename one)");
    entries_.emplace(std::move(key), std::move(e));
  }
  bool contains(const std::string& name) const { return entries_.count(name) != 0; }
  const Entry* find(const std::string& name) const {
    auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }
  // Throws an InputError at `where`/`key` naming the valid names when `name` is unknown.
  const Entry& get(const std::string& name, const SourcePos& where = {}, const std::string& key = "") const {
    if (const Entry* e = find(name)) return *e;
    throw InputError(where, key, "unknown name '" + name + "'; valid names: " + names_joined());
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [n, _] : entries_) out.push_back(n);
    return out;
  }
  std::string names_joined() const {
    std::string s;
    for (const auto& [n, _] : entries_) s += (s.empty() ? "" : ", ") + n;
    return s;
  }
  const std::map<std::string, Entry>& entries() const { return entries_; }

  // For model entries (with `params` and `factory`): builds the model after checking and
  // defaulting its parameters.
  template <class... Args>
    requires requires(const Entry& e) { e.params; e.factory; }
  auto create(const std::string& name, const ParamValues& given, Args&&... args) const {
    const Entry& e = get(name);
    ParamValues full = resolve_params(e.params, given, e.name);
    return e.factory(full, std::forward<Args>(args)...);
  }

  // Registration runs before main(): a name registered twice ends the program there, naming it.
  struct Registration {
    explicit Registration(Entry e) {
      try {
        NamedRegistry::instance().add(std::move(e));
      } catch (const std::logic_error& err) {
        std::fprintf(stderr, "segflow: internal error: %s\n", err.what());
        std::exit(70);  // EX_SOFTWARE: a defect of the build, not of the input
      }
    }
  };

 private:
  std::map<std::string, Entry> entries_;
};

// A parametrised model (closure, diffusion model, contact law): its entry declares the
// equation, thesis reference, validity regime and parameters (units, defaults, ranges).
template <class Base, class... Args>
struct ModelEntry {
  using Factory = std::function<std::unique_ptr<Base>(const ParamValues&, Args...)>;
  std::string name;
  std::string description;  // one line, for `segflow list`
  std::string equation;     // the model's equation, plain text
  std::string reference;    // thesis equation numbers, e.g. "Eq. 4-9 / 5-1"
  std::string regime;       // validity regime, plain text
  std::vector<ParamSpec> params;
  Factory factory;
};

// Registry of parametrised models.
template <class Base, class... Args>
using Registry = NamedRegistry<ModelEntry<Base, Args...>>;

}  // namespace segflow

namespace segflow {

// Plain-text description of a registry entry, for `segflow describe`.
template <class Entry>
std::string describe_entry(const Entry& e) {
  std::string s = e.name + ": " + e.description + "\n\n  equation:  " + e.equation + "\n  reference: " + e.reference +
                  "\n  validity:  " + e.regime + "\n\n  parameters:\n";
  if (e.params.empty()) s += "    (none)\n";
  for (const auto& p : e.params) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "    %-10s %-8s default %-10g range %-16s %s\n", p.name.c_str(), p.unit.c_str(),
                  p.default_value, p.range_str().c_str(), p.doc.c_str());
    s += buf;
  }
  return s;
}

// The registries the CLI can list and describe, by kind ("models", "diffusion", "contact", ...).
struct CatalogueKind {
  std::string kind;
  std::function<std::vector<std::pair<std::string, std::string>>()> list;  // (name, description)
  std::function<bool(const std::string&, std::string&)> describe;         // false if unknown
};

inline std::map<std::string, CatalogueKind>& catalogue() {
  static std::map<std::string, CatalogueKind> c;
  return c;
}

// Adds a registry to the catalogue; call from a static initialiser in the registry's home file.
template <class R>
bool add_to_catalogue(const std::string& kind) {
  catalogue()[kind] = CatalogueKind{
      kind,
      [] {
        std::vector<std::pair<std::string, std::string>> out;
        for (const auto& [n, e] : R::instance().entries()) out.emplace_back(n, e.description);
        return out;
      },
      [](const std::string& name, std::string& text) {
        if (!R::instance().contains(name)) return false;
        text = describe_entry(R::instance().get(name));
        return true;
      }};
  return true;
}

}  // namespace segflow
