// The shear cell's measurements (scenes/shear_cell_dem.cpp) on LAMMPS frames: wall stresses and
// mu_eff from the wall atoms' forces, phi on the core slab, coordination with rattlers, the
// velocity profile, shear rate and granular temperature with the scenes' probes, and the
// intruders' fixed-window segregation velocity. Two differences from the scene, both forced by
// what a dump holds: the inertia number uses the top-wall pressure (the method of planes needs the
// contact history, which a dump lacks), and the compaction end is known to one sample interval.
#include <algorithm>
#include <cmath>
#include <memory>

#include "measure/intensity.hpp"
#include "core/error.hpp"
#include "dem/dem_case.hpp"
#include "dem/engine.hpp"
#include "dem/lammps/export.hpp"
#include "dem/lammps/measure.hpp"
#include "dem/scenes/probes.hpp"
#include "dem/scenes/scene_common.hpp"

namespace segflow::dem::lammps {

namespace {
using namespace scenes;
using namespace shear_types;

// One frame as a segflow engine (no steps are taken: the probes only read its state).
std::unique_ptr<Engine> frame_engine(const Case& c, const BuiltScene& b, const DumpFrame& f) {
  const double factor = c.real("stiffness.factor");
  const Material m_bulk = apply_stiffness(material_from(c, "material"), factor);
  const Material m_intr = apply_stiffness(material_like(c, "intruder"), factor);
  Material m_wall = m_bulk;
  m_wall.name = "wall";
  Domain dom;
  dom.lo = f.lo;
  dom.hi = f.hi;
  dom.periodic = f.periodic;
  EngineConfig cfg = engine_config_from(c);
  cfg.gravity = {};
  cfg.dt = b.dt;
  auto e = std::make_unique<Engine>(dom, std::vector<Material>{m_bulk, m_intr, m_wall}, cfg);
  const int lid_group = e->add_motion_group(MotionGroup{});
  for (std::size_t k = 0; k < f.id.size(); ++k) {
    const int ty = f.type[k];
    const int mat = ty == bulk ? 0 : ty == intruder ? 1 : 2;
    const int i = e->add_particle(f.x[k], f.radius[k], mat, f.v[k], f.omega.empty() ? Vec3{} : f.omega[k]);
    if (ty == bottom) e->set_motion(i, Motion::Frozen);
    if (ty == lid) e->set_motion(i, Motion::Prescribed, lid_group);
  }
  e->initialize();
  return e;
}

struct Series {
  std::string name, unit, doc;
  std::vector<double> v;
};

}  // namespace

nlohmann::json measure_shear_cell(const Case& c, const BuiltScene& b, const std::vector<DumpFrame>& frames, Hdf5File& out) {
  const auto& L = b.layout;
  const double d = c.real("particle.d");
  const double A = L["area"], y_b = L["y_bottom"], margin = L["core_margin"], bw = L["bin_width"];
  const double gamma_nom = L["gamma_nominal"], t_settle = L["t_settle"], vd = L["v_descend"];
  const double PA = L["pressure"].get<double>() * A, lid_c = L["lid_damping"];
  const bool cp = c.str("shear.boundary") == "pressure";
  const double rho = material_from(c, "material").rho;
  const auto& f0 = frames.front();
  for (const auto& f : frames)
    for (std::size_t k = 0; k < f.type.size(); ++k)
      if (f.type[k] < 1 || f.type[k] > count)
        throw InputError("LAMMPS dump, timestep " + std::to_string(f.timestep) + ": atom type " + std::to_string(f.type[k]) +
                         " is not one of the exported shear-cell types 1-4");
  auto lid_mean_y = [](const DumpFrame& f, double& vy) {
    double y = 0;
    vy = 0;
    long n = 0;
    for (std::size_t k = 0; k < f.type.size(); ++k)
      if (f.type[k] == lid) {
        y += f.x[k].y;
        vy += f.v[k].y;
        ++n;
      }
    vy /= n;
    return y / n;
  };
  double vy0 = 0;
  const double lid_y0 = lid_mean_y(f0, vy0);
  std::vector<Series> S = {
      {"t", "s", "time", {}},
      {"strain", "-", "U t / H_nominal", {}},
      {"gap", "m", "distance between the wall surfaces H", {}},
      {"pressure_top", "Pa", "normal stress on the top wall, F_y/A", {}},
      {"pressure_bottom", "Pa", "normal stress on the bottom wall, -F_y/A", {}},
      {"shear_stress_top", "Pa", "shear stress on the top wall, -F_x/A", {}},
      {"shear_stress_bottom", "Pa", "shear stress on the bottom wall, F_x/A", {}},
      {"mu_eff", "-", "tau/P on the top wall (physics.md §6)", {}},
      {"phi", "-", "solid fraction of the core slab (exact sphere-slab volumes)", {}},
      {"z", "-", "mean contacts per bulk particle in the core (rattlers included)", {}},
      {"z_nonrattler", "-", "mean contacts per non-rattler bulk particle in the core, rattler contacts removed", {}},
      {"rattler_fraction", "-", "fraction of core bulk particles that are rattlers (< 2 contacts, iterated)", {}},
      {"temperature", "m^2/s^2", "granular temperature 1/3 <|v - v_mean(y)|^2> of core bulk particles", {}},
      {"shear_rate", "1/s", "local shear rate: slope of the binned v_x(y) over the core", {}},
      {"inertia_number", "-", "I = gamma_dot d sqrt(rho/P_top) (top-wall pressure: a dump has no contact history)", {}},
      {"intruder_mean_y", "m", "mean intruder height above the bottom wall surface", {}},
  };
  auto col = [&](const std::string& n) -> std::vector<double>& {
    for (auto& x : S)
      if (x.name == n) return x.v;
    throw std::logic_error("series " + n);
  };
  std::vector<double> intr_y;
  long n_intr = 0;
  for (int ty : f0.type) n_intr += ty == intruder;
  double t_handover = NAN;
  for (const auto& f : frames) {
    const double t = static_cast<double>(f.timestep) * b.dt;
    double vy = 0;
    const double yt = L["y_top"].get<double>() + lid_mean_y(f, vy) - lid_y0;
    // Before the handover the lid descends at exactly -v_descend (fix move); after it (CP) each
    // lid atom carries the deck's added force (-P A - c v_y)/n, which is not a contact force.
    // (At step 0 the lid holds its exported velocity; fix move sets it from the first step on.)
    const bool descending = vd > 0 && (f.timestep == 0 || std::abs(vy + vd) <= 1e-9 * vd);
    if (!descending && std::isnan(t_handover)) t_handover = t;
    Vec3 Ft, Fb;
    for (std::size_t k = 0; k < f.type.size(); ++k) {
      if (f.type[k] == lid) Ft += f.f[k];
      if (f.type[k] == bottom) Fb += f.f[k];
    }
    if (cp && !descending) Ft.y -= -PA - lid_c * vy;
    const double H = yt - y_b, a = y_b + margin, bb = yt - margin;
    const auto ep = frame_engine(c, b, f);
    const Engine& e = *ep;
    const std::size_t N = e.size();
    double vol = 0;
    for (std::size_t i = 0; i < N; ++i) vol += sphere_slab_volume(f.x[i].y, f.radius[i], a, bb);
    std::vector<std::uint8_t> is_bulk(N, 0), core_bulk(N, 0);
    for (std::size_t i = 0; i < N; ++i) {
      is_bulk[i] = f.type[i] == bulk;
      core_bulk[i] = is_bulk[i] && f.x[i].y >= a && f.x[i].y <= bb;
    }
    const ContactGraph gr = contact_graph(e);
    const Coordination zb = coordination(gr, find_rattlers(e, gr), core_bulk);
    const Profile pr = velocity_profile(e, is_bulk, 1, y_b, yt, bw);
    std::vector<double> yc, vx, wc;
    for (int k = 0; k < static_cast<int>(pr.count.size()); ++k)
      if (pr.centre(k) >= a && pr.centre(k) <= bb && pr.count[k] >= 2) {
        yc.push_back(pr.centre(k));
        vx.push_back(pr.mean_v[k].x);
        wc.push_back(pr.count[k]);
      }
    const double gd = fit_line(yc, vx, wc).slope;
    const double Pt = Ft.y / A;
    double my = 0;
    for (std::size_t i = 0; i < N; ++i)
      if (f.type[i] == intruder) {
        my += f.x[i].y - y_b;
        intr_y.push_back(f.x[i].y);
      }
    col("t").push_back(t);
    col("strain").push_back(t * gamma_nom);
    col("gap").push_back(H);
    col("pressure_top").push_back(Pt);
    col("pressure_bottom").push_back(-Fb.y / A);
    col("shear_stress_top").push_back(-Ft.x / A);
    col("shear_stress_bottom").push_back(Fb.x / A);
    col("mu_eff").push_back(Pt != 0 ? -Ft.x / A / Pt : kNaN);
    col("phi").push_back(vol / (A * (bb - a)));
    col("z").push_back(zb.z);
    col("z_nonrattler").push_back(zb.z_nonrattler);
    col("rattler_fraction").push_back(zb.rattler_fraction);
    col("temperature").push_back(granular_temperature(e, core_bulk, pr));
    col("shear_rate").push_back(gd);
    col("inertia_number").push_back(Pt > 0 && gd > 0 ? gd * d * std::sqrt(rho / Pt) : kNaN);
    col("intruder_mean_y").push_back(n_intr > 0 ? my / n_intr : kNaN);
  }
  // Steady window as the scene chooses it: after the settle strain, the compaction, and the MSER
  // warm-up of the boundary-controlled variable.
  const auto& t = col("t");
  const Plateau pl = detect_plateau(t, cp ? col("gap") : col("pressure_top"));
  double t_steady = t_settle;
  if (std::isfinite(t_handover)) t_steady = std::max(t_steady, t_handover);
  if (pl.found) t_steady = std::max(t_steady, std::min(pl.t_start, 0.5 * (t_settle + t.back())));
  const int batches = static_cast<int>(c.real("shear.batches"));
  nlohmann::json j, steady;
  for (auto& se : S) {
    const std::string path = "/shear_cell/series/" + se.name;
    out.write(path, se.v, se.unit, se.doc);
    if (se.name == "t" || se.name == "strain") continue;
    const SteadyStat st = steady_average(t, se.v, t_steady, batches);
    out.attr(path, "steady_mean", st.mean);
    out.attr(path, "steady_se", st.se);
    steady[se.name] = {{"mean", st.mean}, {"se", st.se}, {"unit", se.unit}};
  }
  const SteadyStat Pt = steady_average(t, col("pressure_top"), t_steady, batches);
  const SteadyStat tau = steady_average(t, col("shear_stress_top"), t_steady, batches);
  const SteadyStat gd = steady_average(t, col("shear_rate"), t_steady, batches);
  const double mu = tau.mean / Pt.mean;
  const double I = gd.mean * d * std::sqrt(rho / Pt.mean);
  // Intruders: each one's slope of y(t) over the fixed window (every intruder, no track selection).
  const double t_fit0 = c.real("intruder.fit_from_strain") / gamma_nom, t_win = c.real("intruder.window_strain") / gamma_nom;
  std::vector<double> slopes;
  for (long q = 0; q < n_intr && t_win > 0; ++q) {
    std::vector<double> tt, yy;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t_fit0 && t[k] <= t_fit0 + t_win) {
        tt.push_back(t[k]);
        yy.push_back(intr_y[k * n_intr + q]);
      }
    if (tt.size() >= 5) slopes.push_back(fit_line(tt, yy).slope);
  }
  double ws = kNaN, ws_se = kNaN;
  if (slopes.size() >= 2) {
    ws = 0;
    for (double s : slopes) ws += s;
    ws /= slopes.size();
    double var = 0;
    for (double s : slopes) var += (s - ws) * (s - ws);
    ws_se = std::sqrt(var / (slopes.size() - 1) / slopes.size());
  }
  if (n_intr > 0) {
    out.write("/shear_cell/intruders/y", intr_y, t.size(), n_intr, "m", "intruder heights per sample");
    if (!slopes.empty()) {
      out.write("/shear_cell/intruders/window_slopes", slopes, "m/s", "dy/dt of each intruder over the fixed window");
      out.attr("/shear_cell/intruders/window_slopes", "mean", ws);
      out.attr("/shear_cell/intruders/window_slopes", "se", ws_se);
    }
  }
  out.attr("/shear_cell", "steady_window_start", t_steady);
  out.attr("/shear_cell", "compaction_end", t_handover);
  out.attr("/shear_cell", "dt", b.dt);
  j["boundary"] = cp ? "pressure" : "volume";
  j["pressure"] = Pt.mean;
  j["pressure_se"] = Pt.se;
  j["mu_eff"] = mu;
  j["mu_eff_se"] = std::abs(mu) * std::hypot(tau.se / tau.mean, Pt.se / Pt.mean);
  for (const char* k : {"gap", "phi", "z", "z_nonrattler", "rattler_fraction", "temperature", "pressure_bottom"}) {
    j[k] = steady[k]["mean"];
    j[std::string(k) + "_se"] = steady[k]["se"];
  }
  j["shear_rate"] = gd.mean;
  j["shear_rate_se"] = gd.se;
  j["inertia_number"] = I;
  j["inertia_number_se"] = I * std::hypot(gd.se / gd.mean, 0.5 * Pt.se / Pt.mean);
  j["segregation_velocity_window"] = std::isnan(ws) ? nlohmann::json(nullptr) : nlohmann::json(ws);
  j["segregation_velocity_window_se"] = std::isnan(ws_se) ? nlohmann::json(nullptr) : nlohmann::json(ws_se);
  j["steady_window"] = {t_steady, t.back()};
  j["compaction_end"] = t_handover;
  j["frames"] = static_cast<long>(frames.size());
  j["dt"] = b.dt;
  j["source"] = "lammps";
  j["units"] = {{"pressure", "Pa"}, {"pressure_se", "Pa"}, {"pressure_bottom", "Pa"}, {"gap", "m"}, {"temperature", "m^2/s^2"},
                {"shear_rate", "1/s"}, {"segregation_velocity_window", "m/s"}, {"dt", "s"}};
  j["warnings"] = nlohmann::json::array();
  if (!std::isfinite(t_handover) && vd > 0)
    j["warnings"].push_back("the lid never stopped descending in these dumps: the compaction did not end");
  return j;
}

}  // namespace segflow::dem::lammps
