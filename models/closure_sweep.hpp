// A closure evaluated along a sweep of inertia numbers at fixed pressure: the master curve
// w_s(I) that `segflow closure` prints. The bulk d and rho of I = gamma_dot d sqrt(rho/P) are
// the mixture's means at c0, as in the shear cell (Eq. 2-4).
#pragma once
#include <string>
#include <vector>

#include "models/mixture.hpp"
#include "models/closure.hpp"

namespace segflow {

struct InertiaRange {
  double from = 0.0, to = 0.0;
  int n = 0;
  bool log_spaced = false;
  std::vector<double> values() const;
};
// Parses "FROM:TO:N" (N >= 1, 0 < FROM, TO); throws InputError naming the expected form.
InertiaRange parse_inertia_range(const std::string& text, bool log_spaced = false);

struct SweepPoint {
  double I = 0.0;
  double shear_rate = 0.0;  // 1/s
  double pressure = 0.0;    // Pa
  double phi = 0.0;         // - ([rheology] phi(I))
  double z = 0.0;           // - ([rheology] z(I), bulk)
  double T_bar = 0.0;       // - ([rheology] T/(d gamma_dot)^2)
  double w_s = 0.0;         // m/s
  double w_s_scaled = 0.0;  // w_s / sqrt(g d)
  // With a rotation rate omega > 0 (a tumbler's forcing, Eq. 3-2): f, f_crit (Hz), f/f_crit (Eq. 3-4).
  double f = 0.0, f_crit = 0.0, f_over_f_crit = 0.0;
  std::vector<std::string> warnings;
};

struct ClosureSweep {
  double c = 0.5, d_bulk = 0.0, rho_bulk = 0.0, g = 9.81, pressure = 0.0;
  double omega = 0.0;  // rad/s; 0: no forcing frequencies
  std::vector<std::string> terms;
  std::vector<SweepPoint> points;
  std::vector<std::string> distinct_warnings() const;  // in first-seen order
};

ClosureSweep sweep_closure(const Closure& closure, const Mixture& m, const ParamValues& rheology, double pressure,
                           const InertiaRange& range, double omega = 0.0);

}  // namespace segflow
