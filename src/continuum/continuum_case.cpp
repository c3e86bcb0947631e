#include "continuum/continuum_case.hpp"

#include "continuum/geometry_registry.hpp"
#include "models/parameter_set.hpp"
#include "models/rheology_functions.hpp"

namespace segflow {

Schema continuum_schema(const std::string& geometry, const std::string& closure, const std::string& diffusion) {
  Schema s;
  s.add_table_doc("case", "Free-form description of the case.");
  s.add(string_key("case.title", std::string(""), {}, "title shown in the output"));
  s.add_table_doc("geometry", "Which continuum geometry, and its dimensions.");
  s.add(string_key("geometry.kind", std::nullopt, GeometryRegistry::instance().names(), "continuum geometry"));
  if (const auto* g = GeometryRegistry::instance().find(geometry)) g->declare_keys(s);
  declare_mixture_keys(s);

  s.add_table_doc("closure", "Segregation-velocity closure (models/) and its parameters.");
  s.add(string_key("closure.model", std::nullopt, ClosureRegistry::instance().names(), "closure name (`segflow list models`)"));
  declare_parameter_set_key(s);
  if (ClosureRegistry::instance().contains(closure)) s.add_params("closure", ClosureRegistry::instance().get(closure).params);
  s.add_table_doc("diffusion", "Diffusion model and its parameters.");
  s.add(string_key("diffusion.model", std::string("savage"), DiffusionRegistry::instance().names(), "diffusion model"));
  if (DiffusionRegistry::instance().contains(diffusion)) s.add_params("diffusion", DiffusionRegistry::instance().get(diffusion).params);
  s.add_table_doc("rheology", "Shared rheology functions z(I), phi(I), T(I) used by the rheology closures.");
  s.add_params("rheology", rheology_param_specs());

  s.add_table_doc("numerics", "Discretisation and time integration.");
  s.add(real_key("numerics.rtol", "-", 1e-6, 1e-12, 1e-2, "CVODE relative tolerance"));
  s.add(real_key("numerics.atol", "-", 1e-10, 1e-16, 1e-3, "CVODE absolute tolerance on c"));
  s.add(real_key("numerics.t_end", "s", 0.0, 0.0, 1e9, "integrate to this time instead of stopping at steady state (0: stop at steady state)"));
  s.add(real_key("numerics.t_max", "s", 0.0, 0.0, 1e12, "give up the steady search at this time (0: 200 relaxation times; tumbler: 200 revolutions)"));
  s.add(real_key("numerics.steady_tol", "-", 1e-6, 1e-14, 1e-1, "steady when max|dc/dt| / lambda < steady_tol (lambda: slowest relaxation rate)", true));
  s.add(int_key("numerics.max_steps", 500000, 10, 100000000, "maximum CVODE steps"));
  s.add(string_key("numerics.steady_solver", std::string("newton"), {"newton", "time"},
                   "how a steady state is found when t_end = 0: newton (CVODE warm-up, then a KINSOL Newton solve of the "
                   "steady equations; falls back to time integration if Newton fails) or time (CVODE until the steady test holds)"));
  s.add(real_key("numerics.warmup", "s", 0.0, 0.0, 1e9,
                 "CVODE time before the Newton solve (0: the geometry's default, 2 relaxation times; tumbler: one revolution)"));
  s.add(bool_key("numerics.grid_sequencing", true,
                 "Newton path: first solve a companion grid of half the resolution (t_steady: see numerics.t_steady_grid), "
                 "then Newton on the case's grid from the companion's root; also gives the Richardson error estimate"));
  s.add(real_key("numerics.accuracy", "-", 0.0, 0.0, 0.5,
                 "relative accuracy of the steady IS that picks the grid: the grid doubles from the companion until the "
                 "Richardson estimate is below it (0: the case's grid)"));
  s.add(string_key("numerics.t_steady", std::string("integrate"), {"integrate", "none"},
                   "Newton path: integrate (the time integration from the initial state, on numerics.t_steady_grid with grid "
                   "sequencing, gives t_steady, the time after which IS stays within 1 % of its steady value) or none (no "
                   "time integration: Newton from the initial state; t_steady is not reported; the default of a sweep)"));
  s.add(int_key("numerics.t_steady_grid", 0, 0, 100000,
                "grid sequencing with t_steady: cells across the grid whose time integration gives t_steady and IS(t), "
                "when coarser than the companion (0: the geometry's choice, tumbler 10 streamtubes, shear cell the companion)"));
  s.add(bool_key("numerics.newton_krylov", true,
                 "Newton from a guess (the finer grids, a sweep's neighbour, numerics.t_steady = none) first tries "
                 "Newton-Krylov: GMRES preconditioned by a KLU factorisation (numerics.krylov_preconditioner; false: "
                 "exact Newton, one factorisation per iteration)"));
  s.add(string_key("numerics.krylov_preconditioner", std::string("first_order"), {"first_order", "second_order"},
                   "Newton-Krylov's preconditioner: first_order (the LU of the first-order scheme's Jacobian, refreshed "
                   "every iteration, where the geometry has that scheme: the tumbler) or second_order (the LU of the "
                   "scheme's own Jacobian, refreshed every 10 iterations, 20 above 20 000 unknowns)"));
  s.add_table_doc("initial", "Initial state.");
  s.add(string_key("initial.state", std::string("mixed"), {"mixed", "segregated", "inverted"},
                   "mixed: c = c0 everywhere; segregated: species 1 on top; inverted: species 1 at the bottom"));
  return s;
}

std::unique_ptr<LoadedCase> load_continuum_case(RawCase raw, const std::vector<Override>& overrides) {
  raw.apply(overrides);
  auto pick = [&](const std::string& key, const std::vector<std::string>& valid, const char* dflt) {
    auto v = raw.peek_string(key);
    if (!v && dflt) return std::string(dflt);
    if (!v) {
      std::string names;
      for (const auto& n : valid) names += (names.empty() ? "" : ", ") + n;
      throw InputError(SourcePos{raw.file(), 1, 1}, key, "is required; valid values: " + names);
    }
    return *v;
  };
  auto owner = std::make_unique<LoadedCase>();
  LoadedCase& L = *owner;
  L.geometry = pick("geometry.kind", GeometryRegistry::instance().names(), nullptr);
  L.closure_name = pick("closure.model", ClosureRegistry::instance().names(), nullptr);
  L.diffusion_name = pick("diffusion.model", DiffusionRegistry::instance().names(), "savage");
  // Unknown names are reported by the schema, at the user's position, with the valid list.
  L.resolved = Case::resolve(raw, continuum_schema(L.geometry, L.closure_name, L.diffusion_name));
  const Case& c = L.resolved;
  L.warnings = c.warnings();  // keys of a model replaced by --set, dropped
  L.mixture = mixture_from_case(c, L.warnings);
  L.closure_context.mixture = &L.mixture;
  // The chosen parameter set (closure.parameter_set) under the case's own [closure]/[rheology] keys.
  const ClosureInputs in_set = apply_parameter_set(c, ClosureRegistry::instance().get(L.closure_name).params);
  L.parameter_set = in_set.choice;
  for (const auto& [name, v] : in_set.rheology.all()) L.resolved.restate_default("rheology." + name, v.value);
  for (const auto& [name, v] : in_set.closure.all()) L.resolved.restate_default("closure." + name, v.value);
  L.closure_context.rheology = resolve_params(rheology_param_specs(), in_set.rheology, "rheology");
  L.closure = ClosureRegistry::instance().create(L.closure_name, in_set.closure, L.closure_context);
  L.diffusion = DiffusionRegistry::instance().create(L.diffusion_name, c.params_under("diffusion"), L.mixture);
  L.numerics.rtol = c.real("numerics.rtol");
  L.numerics.atol = c.real("numerics.atol");
  L.numerics.t_end = c.real("numerics.t_end");
  L.numerics.t_max = c.real("numerics.t_max");
  L.numerics.steady_tol = c.real("numerics.steady_tol");
  L.numerics.max_steps = c.integer("numerics.max_steps");
  L.numerics.steady_solver = c.str("numerics.steady_solver");
  L.numerics.warmup = c.real("numerics.warmup");
  L.numerics.grid_sequencing = c.boolean("numerics.grid_sequencing");
  L.numerics.accuracy = c.real("numerics.accuracy");
  L.numerics.t_steady = c.str("numerics.t_steady") == "integrate";
  L.numerics.newton_krylov = c.boolean("numerics.newton_krylov");
  L.numerics.first_order_preconditioner = c.str("numerics.krylov_preconditioner") == "first_order";
  L.numerics.t_steady_grid = c.integer("numerics.t_steady_grid");
  ProblemInputs in;
  in.c = &L.resolved;
  in.mixture = &L.mixture;
  in.closure_context = &L.closure_context;
  in.closure = L.closure;
  in.diffusion = L.diffusion;
  in.warnings = L.warnings;
  L.problem = GeometryRegistry::instance().find(L.geometry)->make(in);
  L.warnings = L.problem->warnings();
  return owner;
}

}  // namespace segflow
