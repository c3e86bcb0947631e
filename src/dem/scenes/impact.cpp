// Scene `impact`: one sphere on a plane (or two identical spheres), the verification scene of the
// contact laws. Reports restitution, spin, contact time, peak overlap and force, and the analytic
// yield velocity of the material pair.
#include <cmath>

#include "dem/dem_case.hpp"
#include "dem/impact.hpp"
#include "dem/scene.hpp"
#include "io/json_number.hpp"

namespace segflow::dem {
namespace {

void declare(Schema& s) {
  s.add_table_doc("impact", "single impact: sphere on a wall, or two identical spheres");
  s.add(string_key("impact.target", std::string("wall"), {"wall", "sphere"},
                   "wall: sphere on a plane; sphere: two identical spheres in their centre-of-mass frame"));
  s.add(real_key("impact.velocity", "m/s", 1.0, 0.0, 1e4, "relative approach speed V_i", true));
  s.add(real_key("impact.angle", "deg", 0.0, 0.0, 89.0, "impact angle from the contact normal"));
  s.add(bool_key("impact.wall_rigid", true, "rigid wall (E = inf); false: the wall has the particle's material"));
}

nlohmann::json run(const Case& c, const SceneContext&, Hdf5File& out) {
  ImpactSetup s;
  s.material = material_from(c);
  s.wall_target = c.str("impact.target") == "wall";
  s.rigid_wall = c.boolean("impact.wall_rigid");
  s.diameter = c.real("particle.d");
  s.velocity = c.real("impact.velocity");
  s.angle_deg = c.real("impact.angle");
  s.dt = c.real("dem.dt");
  s.normal_law = c.str("dem.normal_law");
  s.tangential_law = c.str("dem.tangential_law");
  const ImpactResult r = run_impact(s);

  out.write("/impact/t", r.t, "s", "time over the contact");
  out.write("/impact/overlap", r.overlap, "m", "normal overlap alpha");
  out.write("/impact/force", r.force, "N", "normal contact force on sphere 1");
  out.attr("/impact", "dt", r.dt);
  out.attr("/impact", "steps", r.steps);

  nlohmann::json j;
  j["restitution_normal"] = r.restitution_normal;
  j["restitution_tangential"] = s.angle_deg > 0 ? nlohmann::json(r.restitution_tangential) : nlohmann::json(nullptr);
  j["spin_out"] = r.spin_out;
  j["contact_time"] = r.contact_time;
  j["max_overlap"] = r.max_overlap;
  j["peak_force"] = r.peak_force;
  j["yield_velocity"] = json_number(r.yield_velocity);
  if (std::isfinite(r.yield_velocity) && r.yield_velocity > 0)
    j["restitution_thornton_analytic"] = thornton_restitution(r.yield_velocity / (s.velocity * std::cos(s.angle_deg * M_PI / 180.0)));
  const HertzPrediction hp = hertz_prediction(r.E_star, r.R_star, r.m_star, s.velocity * std::cos(s.angle_deg * M_PI / 180.0));
  j["hertz_analytic"] = {{"contact_time", hp.contact_time}, {"max_overlap", hp.max_overlap}, {"peak_force", hp.peak_force}};
  j["dt"] = r.dt;
  j["steps"] = r.steps;
  j["units"] = {{"spin_out", "rad/s"}, {"contact_time", "s"}, {"max_overlap", "m"}, {"peak_force", "N"},
                {"yield_velocity", "m/s"}, {"dt", "s"}, {"restitution_normal", "-"}, {"restitution_tangential", "-"}};
  j["warnings"] = r.warnings;
  return j;
}

// One collision, too short to need a checkpoint (runs_in_time = false); no cross-key checks.
const SceneRegistry::Registration reg(
    {"impact", "one sphere on a wall or two spheres: contact-law verification", declare, run, false, {}});

}  // namespace
}  // namespace segflow::dem
