// `segflow check CASE`: validate a case (schema, ranges, model parameters) without running it;
// continuum and DEM cases alike.
#include <iostream>

#include "cli/command.hpp"
#include "continuum/continuum_case.hpp"
#include "core/case_paths.hpp"
#include "dem/dem_case.hpp"

namespace segflow::cli {
namespace {

std::string case_name, model;
std::vector<std::string> sets;
bool print_resolved = false;

int check() {
  const std::string path = resolve_case_path(case_name);
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  RawCase raw = RawCase::from_file(path);
  // A DEM case is told apart by its [scene] table (`segflow dem` reads it).
  if (raw.peek_string("scene.kind")) {
    if (!model.empty()) throw InputError(path + ": --model applies to continuum cases; this is a DEM case ([scene])");
    raw.apply(overrides);
    const Case c = dem::load_dem_case(raw);
    std::cout << "ok: " << path << " (DEM scene " << *raw.peek_string("scene.kind") << "; run it with `segflow dem --case "
              << case_name << "`)\n";
    if (print_resolved) std::cout << "\n" << c.to_toml() << "\n";
    return 0;
  }
  if (!model.empty()) overrides.push_back({"closure.model", model});
  auto L = load_continuum_case(std::move(raw), overrides);
  std::cout << "ok: " << path << " (" << L->geometry << ", closure " << L->closure_name << ", diffusion "
            << L->diffusion_name << ")\n";
  for (const auto& w : L->warnings) std::cout << "warning: " << w << "\n";
  if (print_resolved) std::cout << "\n" << L->resolved.to_toml() << "\n";
  return 0;
}

const Commands::Registration reg({"check", "validate a continuum or DEM case without running it (exit 2 on bad input)",
                                  [](CLI::App& sub) -> std::function<int()> {
                                    sub.add_option("case", case_name, "case NAME or PATH")->required();
                                    sub.add_option("--model", model, "closure (overrides closure.model)");
                                    sub.add_option("--set", sets, "override: table.key=value")->take_all();
                                    sub.add_flag("--print", print_resolved, "print the fully resolved case");
                                    return check;
                                  }});

}  // namespace
}  // namespace segflow::cli
