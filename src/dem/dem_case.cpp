#include "dem/dem_case.hpp"

#include "dem/scene.hpp"

namespace segflow::dem {

namespace {
void add_material_keys(Schema& s, const std::string& t) {
  s.add(real_key(t + ".E", "Pa", 7.0e10, 0.0, 1e13, "Young's modulus", true));
  s.add(real_key(t + ".nu", "-", 0.3, 0.0, 0.5, "Poisson's ratio"));
  s.add(real_key(t + ".rho", "kg/m^3", 2500.0, 0.0, 1e5, "density", true));
  s.add(real_key(t + ".yield_stress", "Pa", 0.0, 0.0, 1e12,
                 "limiting contact pressure p_y of the Thornton model (0: perfectly elastic)"));
  s.add(real_key(t + ".mu", "-", 0.3, 0.0, 10.0, "Coulomb sliding friction coefficient"));
  s.add(bool_key(t + ".wet", false, "carries liquid: forms bridges on contact (needs dem.bridge_law)"));
}
}  // namespace

Schema dem_schema(const std::string& scene, const std::string& bridge_law, const std::string& normal_law) {
  Schema s;
  s.add_table_doc("case", "what this case is");
  s.add(string_key("case.title", std::string(""), {}, "title shown in the output"));
  s.add_table_doc("scene", "which DEM scene to build");
  s.add(string_key("scene.kind", std::nullopt, SceneRegistry::instance().names(), "DEM scene"));
  s.add_table_doc("dem", "engine: contact laws and time step");
  s.add(string_key("dem.normal_law", std::string("thornton"), NormalLawRegistry::instance().names(),
                   "normal contact law"));
  s.add(string_key("dem.tangential_law", std::string("walton_braun"),
                   TangentialLawRegistry::instance().names(), "tangential contact law"));
  std::vector<std::string> bridges = BridgeLawRegistry::instance().names();
  bridges.insert(bridges.begin(), "none");
  s.add(string_key("dem.bridge_law", std::string("none"), bridges, "liquid-bridge law (none: dry)"));
  s.add(real_key("dem.dt", "s", 0.0, 0.0, 1.0,
                 "time step (0: min(0.2 t_Rayleigh, t_Hertz/50); larger values warn)"));
  s.add(real_key("dem.skin", "m", 0.0, 0.0, 1.0,
                 "Verlet skin: pairs closer than r_i + r_j + skin are listed; the list is rebuilt when a particle "
                 "has moved skin/2 (0: adaptive, 0.2 r_min to r_min, aiming at 10-40 steps between rebuilds; results are the same bits for any skin)"));
  s.add(string_key("dem.thread_policy", std::string("adaptive"), {"adaptive", "fixed"},
                   "adaptive: up to the OpenMP thread count, but one thread while the machine has no idle core "
                   "(load average, checked every second; results do not depend on it); fixed: always that count"));
  s.add(string_key("dem.force_pass", std::string("owner"), {"owner", "slots"},
                   "threaded force pass: owner (each thread owns a range of particles and sums most of them "
                   "in its own pair loop) or slots (every particle summed from the pair slots after a barrier, "
                   "the pass before session 9, kept for A/B timing); the same bits either way"));
  if (BridgeLawRegistry::instance().contains(bridge_law))
    s.add_params("bridge", BridgeLawRegistry::instance().get(bridge_law).params);
  if (NormalLawRegistry::instance().contains(normal_law) && !NormalLawRegistry::instance().get(normal_law).params.empty()) {
    s.add_table_doc("contact", "parameters of the normal contact law dem.normal_law");
    s.add_params("contact", NormalLawRegistry::instance().get(normal_law).params);
  }
  s.add_table_doc("material", "particle material");
  add_material_keys(s, "material");
  s.add_table_doc("particle", "particle size");
  // 1 um: below it surface forces (not modelled) dominate, and the contact time step underflows.
  s.add(real_key("particle.d", "m", 0.01, 1e-6, 10.0, "particle diameter"));
  auto it = SceneRegistry::instance().entries().find(scene);
  if (it != SceneRegistry::instance().entries().end()) it->second.declare(s);
  return s;
}

Case load_dem_case(const RawCase& raw) {
  const std::string scene = raw.peek_string("scene.kind").value_or("");
  const std::string bridge = raw.peek_string("dem.bridge_law").value_or("none");
  const std::string normal = raw.peek_string("dem.normal_law").value_or("thornton");
  Case c = Case::resolve(raw, dem_schema(scene, bridge, normal));
  if (c.boolean("material.wet") && c.str("dem.bridge_law") == "none")
    c.fail("material.wet", "wet particles need a liquid-bridge law: set dem.bridge_law (e.g. \"mikami\")");
  const Scene& sc = SceneRegistry::instance().get(c.str("scene.kind"));
  if (sc.validate) sc.validate(c);
  return c;
}

Material material_from(const Case& c, const std::string& t) {
  Material m;
  m.name = t;
  m.E = c.real(t + ".E");
  m.nu = c.real(t + ".nu");
  m.rho = c.real(t + ".rho");
  const double y = c.real(t + ".yield_stress");
  m.yield_stress = y > 0.0 ? y : std::numeric_limits<double>::infinity();
  m.mu = c.real(t + ".mu");
  m.wet = c.boolean(t + ".wet");
  return m;
}

EngineConfig engine_config_from(const Case& c) {
  EngineConfig cfg;
  cfg.dt = c.real("dem.dt");
  cfg.skin = c.real("dem.skin");
  cfg.adapt_threads = c.str("dem.thread_policy") == "adaptive";
  cfg.owner_computes = c.str("dem.force_pass") == "owner";
  cfg.normal_law = c.str("dem.normal_law");
  cfg.tangential_law = c.str("dem.tangential_law");
  cfg.bridge_law = c.str("dem.bridge_law") == "none" ? "" : c.str("dem.bridge_law");
  if (!cfg.bridge_law.empty()) cfg.bridge_params = c.params_under("bridge");
  if (!NormalLawRegistry::instance().get(cfg.normal_law).params.empty()) cfg.normal_params = c.params_under("contact");
  return cfg;
}

}  // namespace segflow::dem
