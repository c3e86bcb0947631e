#include "models/closure_checks.hpp"

#include <sstream>

namespace segflow {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

void check_size_ratio(const Mixture& m, double fit_lo, double fit_hi, const std::string& model,
                      std::vector<std::string>& out) {
  if (!m.differs_in_size()) return;
  const double r = m.size_ratio();
  if (r < kSpontaneousPercolationRatio)
    out.push_back(model + ": size ratio d_small/d_large = " + format_number(r) + " < " +
                  format_number(kSpontaneousPercolationRatio) +
                  ": fines percolate spontaneously through the bed, the shear-driven model is meaningless");
  // A ratio at a range end, e.g. from diameters a DEM summary printed to 10 digits, is inside.
  else if (r < fit_lo * (1 - 1e-9) || r > fit_hi * (1 + 1e-9))
    out.push_back(model + ": size ratio " + format_number(r) + " outside the fitted range [" + format_number(fit_lo) +
                  ", " + format_number(fit_hi) + "]");
}

void check_inertia_range(double I, double lo, double hi, const std::string& model, std::vector<std::string>& out) {
  // The message does not carry I itself: geometries collect distinct warnings over all faces.
  if (I < lo || I > hi)
    out.push_back(model + ": inertia number " + std::string(I < lo ? "below" : "above") + " the fitted range [" +
                  format_number(lo) + ", " + format_number(hi) + "]");
}

void check_single_property(const Mixture& m, bool density_model, const std::string& model,
                           std::vector<std::string>& out) {
  if (density_model && m.differs_in_size())
    out.push_back(model + ": a density model applied to species of different size (ratio " +
                  format_number(m.size_ratio()) + "); the size effect is ignored");
  if (!density_model && m.differs_in_density())
    out.push_back(model + ": a size model applied to species of different density (rho_heavy/rho_light = " +
                  format_number(m.rho_heavy() / m.rho_light()) + "); the density effect is ignored");
}

}  // namespace segflow
