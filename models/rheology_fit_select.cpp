// Which measured points enter a fit, with their errors (rheology_fit_internal.hpp).
#include <cmath>

#include "core/error.hpp"
#include "models/rheology_functions.hpp"
#include "models/rheology_fit_internal.hpp"

namespace segflow::rheology_fit_detail {

ParamValues rheology_values(const ParamValues& fixed) {
  ParamValues given;
  for (const auto& [name, v] : fixed.all())
    for (const auto& s : rheology_param_specs())
      if (s.name == name) given.set(name, v.value, v.where);
  return resolve_params(rheology_param_specs(), given, "rheology");
}

// The points that measured `y` (and I), with their errors: all or none must carry one.
Column select(const RheologyData& data, const char* fn, const char* yname, double RheologyPoint::*y,
              double RheologyPoint::*err, bool positive) {
  Column c;
  const RheologyPoint* with_err = nullptr;
  const RheologyPoint* without_err = nullptr;
  for (const auto& p : data.points) {
    if (!std::isfinite(p.*y) || !std::isfinite(p.I)) continue;
    if (!(p.I > 0)) throw InputError(p.source + ": I = " + num(p.I) + ": the inertia number must be > 0");
    if (positive && !(p.*y > 0))
      throw InputError(p.source + ": " + yname + " = " + num(p.*y) + ": the " + fn + " fit needs " + yname + " > 0");
    const double e = p.*err;
    if (std::isfinite(e)) {
      if (!(e > 0)) throw InputError(p.source + ": " + yname + "_err = " + num(e) + ": an error must be > 0");
      with_err = &p;
    } else {
      without_err = &p;
    }
    c.I.push_back(p.I);
    c.y.push_back(p.*y);
    c.sigma.push_back(e);
    c.I_err.push_back(p.I_err);
    c.from.push_back(&p);
  }
  if (with_err && without_err)
    throw InputError(without_err->source + ": " + yname + "_err is missing, but other points of the " + fn +
                     " fit (e.g. " + with_err->source + ") carry one: give all or none");
  if (!with_err) c.sigma.clear();
  return c;
}

void require_points(const Column& c, const Problem& pr) {
  std::string names;
  int m = 0;
  for (std::size_t j = 0; j < pr.names.size(); ++j)
    if (pr.free[j]) {
      names += (m++ ? ", " : "") + pr.names[j];
    }
  if (m == 0) throw InputError(pr.function + " fit: every parameter is fixed (--set); nothing to fit");
  if (static_cast<int>(c.I.size()) < m)
    throw InputError(pr.function + " fit: " + std::to_string(c.I.size()) + " point(s) for " + std::to_string(m) +
                     " free parameters (" + names + "); need at least " + std::to_string(m));
}

}  // namespace segflow::rheology_fit_detail
