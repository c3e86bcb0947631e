#include "continuum/continuum_writer.hpp"

#include <cmath>
#include <sstream>

#include "continuum/field_writer.hpp"
#include "io/hdf5_file.hpp"
#include "io/json_number.hpp"
#include "io/readable_json.hpp"

namespace segflow {

nlohmann::json solver_stats_json(const SolverStats& s) {
  return {{"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"rhs_evals_jacobian", s.rhs_evals_jacobian},
          {"jac_evals", s.jac_evals},
          {"linear_setups", s.linear_setups},
          {"nonlinear_iters", s.nonlinear_iters},
          {"nonlinear_conv_fails", s.nonlinear_conv_fails},
          {"error_test_fails", s.error_test_fails},
          {"restarts", s.restarts},
          {"projections", s.projections},
          {"last_step_s", s.last_step},
          {"method", s.method}};
}

namespace {
// The statistics of one CVODE run as attributes of `group` (same names as solver_stats_json).
void write_solver_stats(Hdf5File& f, const std::string& group, const SolverStats& s) {
  f.attr(group, "steps", s.steps);
  f.attr(group, "rhs_evals", s.rhs_evals);
  f.attr(group, "rhs_evals_jacobian", s.rhs_evals_jacobian);
  f.attr(group, "jac_evals", s.jac_evals);
  f.attr(group, "linear_setups", s.linear_setups);
  f.attr(group, "nonlinear_iters", s.nonlinear_iters);
  f.attr(group, "nonlinear_conv_fails", s.nonlinear_conv_fails);
  f.attr(group, "error_test_fails", s.error_test_fails);
  f.attr(group, "restarts", s.restarts);
  f.attr(group, "projections", s.projections);
  f.attr(group, "method", s.method);
}

// Grid sequencing's grids and the Richardson estimate of the steady IS's discretisation error.
nlohmann::json discretisation_json(const ContinuumResult& r) {
  nlohmann::json grids = nlohmann::json::array();
  for (const auto& g : r.grids)
    grids.push_back({{"resolution", g.resolution}, {"unknowns", g.unknowns}, {"IS", g.IS}, {"newton_iters", g.newton_iters}});
  return {{"IS_error_estimate", json_number(r.IS_error)},
          {"IS_error_relative", json_number(r.IS_error / r.IS_steady)},
          {"IS_error_bracket", {json_number(r.IS_error_low), json_number(r.IS_error_high)}},
          {"method", "Richardson from the last two grids (ratio 2), order 2; bracket: orders 2 and 1"},
          {"observed_order", json_number(r.observed_order)},
          {"grids", grids}};
}

std::vector<std::string> all_warnings(const LoadedCase& L, const ContinuumResult& r) {
  std::vector<std::string> w = L.warnings;
  w.insert(w.end(), r.warnings.begin(), r.warnings.end());
  return w;
}
}  // namespace

nlohmann::json continuum_summary_json(const LoadedCase& L, const ContinuumResult& r, const std::string& out_path) {
  nlohmann::json j;
  j["IS_steady"] = r.IS_steady;
  j["IS_steady_normalized"] = r.IS_steady_normalized;
  j["IS_steady_std"] = r.plateau.stddev;
  j["steady_window_s"] = {r.plateau.t_start, r.plateau.t_end};
  j["t_steady"] = r.steady_reached && r.t_steady >= 0.0 ? nlohmann::json(r.t_steady) : nlohmann::json(nullptr);
  if (r.t_steady_resolution > 0) j["t_steady_grid"] = r.t_steady_resolution;
  if (std::isfinite(r.t_steady_bound)) j["t_steady_lower_bound"] = r.t_steady_bound;
  if (!r.grids.empty()) j["discretisation"] = discretisation_json(r);
  j["steady_reached"] = r.steady_reached;
  j["t_final"] = r.t_final;
  j["IS_final"] = r.IS_final;
  j["mass_error"] = r.mass_error;
  j["c_min"] = r.c_min;
  j["c_max"] = r.c_max;
  j["bound_repairs"] = r.bound_repairs;
  j["max_bound_violation_repaired"] = r.max_bound_violation;
  j["solver"] = solver_stats_json(r.stats);
  j["path"] = r.path;
  if (r.periodic.on) j["periodic"] = periodic_json(r.periodic);
  if (r.pseudo.steps > 0) j["pseudo_transient"] = solver_stats_json(r.pseudo);
  if (r.newton.attempted)
    j["newton"] = {{"converged", r.newton.converged},
                   {"iters", r.newton.iters},
                   {"residual_evals", r.newton.residual_evals},
                   {"residual_evals_jacobian", r.newton.residual_evals_jacobian},
                   {"jac_evals", r.newton.jac_evals},
                   {"backtracks", r.newton.backtracks},
                   {"residual_norm", r.newton.residual_norm},
                   {"message", r.newton.message}};
  j["wall_s"] = r.wall_s;
  j["warnings"] = all_warnings(L, r);
  j["geometry"] = L.geometry;
  j["closure"] = L.closure_name;
  j["closure_terms"] = L.problem->closure_terms();
  j["parameter_set"] = L.parameter_set.json();
  j["diffusion"] = L.diffusion_name;
  j["regime"] = L.problem->regime();
  j["version"] = SEGFLOW_VERSION;
  j["case_resolved_toml"] = L.resolved.to_toml();  // the run's conditions, for `segflow rank`
  j["output"] = out_path;
  return j;
}

void write_continuum_h5(const std::string& path, const LoadedCase& L, const ContinuumResult& r) {
  Hdf5File f(path);
  f.attr("/", "segflow_version", std::string(SEGFLOW_VERSION));
  f.attr("/", "case_file", L.resolved.file());
  f.attr("/", "case_resolved_toml", L.resolved.to_toml());
  f.attr("/", "geometry", L.geometry);
  f.attr("/", "closure", L.closure_name);
  f.attr("/", "diffusion", L.diffusion_name);
  std::string terms, warnings;
  for (const auto& t : L.problem->closure_terms()) terms += (terms.empty() ? "" : "; ") + t;
  for (const auto& w : all_warnings(L, r)) warnings += (warnings.empty() ? "" : "\n") + w;
  f.attr("/", "closure_terms", terms);
  f.attr("/", "parameter_set_json", L.parameter_set.json().dump());
  f.attr("/", "warnings", warnings);
  f.attr("/", "regime_json", L.problem->regime().dump());
  f.attr("/", "IS_steady", r.IS_steady);
  f.attr("/", "IS_steady_normalized", r.IS_steady_normalized);
  f.attr("/", "IS_steady_std", r.plateau.stddev);
  f.attr("/", "steady_window_start_s", r.plateau.t_start);
  f.attr("/", "steady_window_end_s", r.plateau.t_end);
  f.attr("/", "t_steady_s", r.steady_reached ? r.t_steady : -1.0);
  if (r.t_steady_resolution > 0) f.attr("/", "t_steady_grid", static_cast<long>(r.t_steady_resolution));
  if (std::isfinite(r.t_steady_bound)) f.attr("/", "t_steady_lower_bound_s", r.t_steady_bound);
  if (!r.grids.empty()) {
    f.attr("/", "IS_error_estimate", r.IS_error);
    f.attr("/", "IS_error_bracket_low", r.IS_error_low);
    f.attr("/", "IS_error_bracket_high", r.IS_error_high);
    f.attr("/", "discretisation_json", discretisation_json(r).dump());
  }
  f.attr("/", "mass_error", r.mass_error);
  f.attr("/", "c_min", r.c_min);
  f.attr("/", "c_max", r.c_max);
  f.attr("/", "bound_repairs", r.bound_repairs);
  f.attr("/", "max_bound_violation_repaired", r.max_bound_violation);
  f.attr("/", "path", r.path);
  f.attr("/", "wall_s", r.wall_s);
  write_solver_stats(f, "/solver", r.stats);
  if (r.periodic.on) write_periodic_h5(f, r.periodic);
  if (r.pseudo.steps > 0) write_solver_stats(f, "/solver/pseudo_transient", r.pseudo);
  if (r.newton.attempted) {
    f.attr("/solver/newton", "converged", static_cast<long>(r.newton.converged));
    f.attr("/solver/newton", "iters", r.newton.iters);
    f.attr("/solver/newton", "residual_evals", r.newton.residual_evals);
    f.attr("/solver/newton", "residual_evals_jacobian", r.newton.residual_evals_jacobian);
    f.attr("/solver/newton", "jac_evals", r.newton.jac_evals);
    f.attr("/solver/newton", "backtracks", r.newton.backtracks);
    f.attr("/solver/newton", "residual_norm", r.newton.residual_norm);
    f.attr("/solver/newton", "message", r.newton.message);
  }
  f.write("/series/t", r.t, "s", "time of each accepted CVODE step");
  f.write("/series/IS", r.IS, "-", "intensity of segregation on the output boxes (Eq. 3-20)");
  f.write("/series/IS_normalized", r.IS_normalized, "-", "IS / sqrt(<C>(1-<C>))");
  f.write("/series/residual", r.residual, "-", "max|dc/dt| / lambda (steady-state criterion)");
  f.write("/boxes/final_concentration", L.problem->box_concentrations(r.t_final, r.c_final.data()), "-",
          "mean concentration of species 1 in each IS box at the final time");
  if (const FieldWriterEntry* w = field_writer_for(*L.problem)) w->fields(*L.problem, f, r.t_final, r.c_final.data());
  f.commit();
}

void write_continuum_pictures(const std::string& stem, const LoadedCase& L, const ContinuumResult& r) {
  if (const FieldWriterEntry* w = field_writer_for(*L.problem); w && w->pictures)
    w->pictures(*L.problem, stem, r.t_final, r.c_final.data());
}

std::string continuum_summary_text(const LoadedCase& L, const ContinuumResult& r, const std::string& out_path) {
  std::ostringstream os;
  os << "segflow " << SEGFLOW_VERSION << ": " << L.geometry << ", closure '" << L.closure_name << "', diffusion '"
     << L.diffusion_name << "'\n";
  if (!r.periodic.on) {  // a periodic run's IS is the period summary below
    os << "  steady IS            " << r.IS_steady << "  (normalised " << r.IS_steady_normalized;
    if (r.newton.converged) os << ", exact steady state of the discrete equations)\n";
    else os << ", std " << r.plateau.stddev << " over t = " << r.plateau.t_start << " .. " << r.plateau.t_end << " s)\n";
  }
  if (std::isfinite(r.IS_error)) {
    os << "  discretisation error ~" << 100.0 * r.IS_error / r.IS_steady << " % of IS (Richardson, grids";
    for (const auto& g : r.grids) os << " " << g.resolution;
    os << "; " << 100.0 * r.IS_error_low / r.IS_steady << " .. " << 100.0 * r.IS_error_high / r.IS_steady
       << " % for orders 2 .. 1)\n";
  }
  if (r.periodic.on) {
    const PeriodicSummary& p = r.periodic;
    os << "  periodic IS          period mean " << p.IS_mean << " (normalised " << p.IS_normalized_mean << "), min " << p.IS_min
       << ", max " << p.IS_max << ", std " << r.plateau.stddev << " over the last revolution (T = " << p.period << " s)\n";
    os << "  periodic state       " << (p.converged ? "reached" : "NOT reached") << " after " << p.periods
       << " revolutions (max|c(t + T) - c(t)| = " << p.change_per_period.back() << "); period-mean IS within 1 % from revolution "
       << p.periods_to_IS << "\n";
  } else if (r.newton.converged) {
    if (std::isnan(r.t_steady))
      os << "  IS within 1 %        not computed (numerics.t_steady = none: no time integration)\n";
    else if (r.t_steady >= 0.0 && r.t_steady_resolution > 0)
      os << "  IS within 1 %        from t = " << r.t_steady << " s on (time integration on grid "
         << r.t_steady_resolution << ", checked to t = " << r.t_final << " s)\n";
    else if (r.t_steady >= 0.0)
      os << "  IS within 1 %        from t = " << r.t_steady << " s on (time integration checked to t = " << r.t_final << " s)\n";
    else if (std::isfinite(r.t_steady_bound))
      os << "  IS within 1 %        not by t = " << r.t_steady_bound << " s: t_steady > " << r.t_steady_bound
         << " s (a lower bound)\n";
    else os << "  IS within 1 %        not yet by the end of the warm-up (t = " << r.t_final << " s)\n";
  } else if (r.steady_reached) {
    os << "  steady state at      t = " << r.t_steady << " s\n";
  } else {
    os << "  steady state         not reached (t_final = " << r.t_final << " s)\n";
  }
  os << "  mass error           " << r.mass_error << " (relative)\n";
  os << "  c range              [" << r.c_min << ", " << r.c_max << "]";
  if (r.bound_repairs)
    os << "  (" << r.bound_repairs << " BDF steps projected back into [0, 1], conservatively; largest overshoot "
       << r.max_bound_violation << ")";
  os << "\n";
  os << "  parameter set        " << L.parameter_set.summary_line() << "\n";
  const auto terms = L.problem->closure_terms();
  if (!terms.empty()) {
    os << "  closure terms:\n";
    for (const auto& t : terms) os << "    - " << t << "\n";
  }
  const auto reg = L.problem->regime();
  std::ostringstream readable;
  if (reg.contains("I_min") && reg.contains("I_max"))
    readable << "I in [" << reg["I_min"].get<double>() << ", " << reg["I_max"].get<double>() << "]";
  if (reg.contains("Froude")) readable << (readable.tellp() > 0 ? ", " : "") << "Fr = " << reg["Froude"].get<double>();
  if (reg.contains("Peclet") && reg["Peclet"].is_number())
    readable << (readable.tellp() > 0 ? ", " : "") << "Pe = " << reg["Peclet"].get<double>();
  if (readable.tellp() > 0) os << "  regime               " << readable.str() << "\n";
  os << "  regime details:\n" << readable_json(reg, "    ");
  os << "  solver               " << r.stats.method << "\n                       " << r.stats.summary() << "\n";
  if (r.pseudo.steps > 0) os << "  pseudo-transient     " << r.pseudo.summary() << "\n";
  if (r.newton.attempted) os << "  newton               " << r.newton.summary() << "\n";
  os << "  path                 " << r.path << ", wall " << r.wall_s << " s\n";
  const auto w = all_warnings(L, r);
  for (const auto& x : w) os << "  warning: " << x << "\n";
  if (!out_path.empty()) os << "  output               " << out_path << "\n";
  return os.str();
}

}  // namespace segflow
