#include "continuum/bound_repair.hpp"

#include <algorithm>
#include <cmath>

namespace segflow {

namespace {
// Moves `amount` of mass (in weight units) into (sign = +1) or out of (sign = -1) the cells in
// `targets`, proportionally to their capacity; returns what could not be placed.
double spread(std::vector<double>& c, const std::vector<double>& w, const std::vector<long>& targets, double amount,
              int sign) {
  double capacity = 0.0;
  for (long j : targets) capacity += w[j] * (sign > 0 ? 1.0 - c[j] : c[j]);
  if (capacity <= 0.0) return amount;
  const double frac = std::min(1.0, amount / capacity);
  double placed = 0.0;
  for (long j : targets) {
    const double room = w[j] * (sign > 0 ? 1.0 - c[j] : c[j]);
    const double dm = frac * room;
    c[j] += sign * dm / w[j];
    placed += dm;
  }
  return amount - placed;
}
}  // namespace

RepairReport repair_bounds(std::vector<double>& c, const std::vector<double>& w, const SparsityPattern& p,
                           double tolerance) {
  RepairReport rep;
  const std::size_t n = c.size();
  std::vector<long> all;  // built only if a stencil cannot absorb a violation (this runs every CVODE step)
  for (std::size_t i = 0; i < n; ++i) {
    const double over = c[i] - 1.0, under = -c[i];
    if (over <= tolerance && under <= tolerance) continue;
    ++rep.cells;
    rep.max_violation = std::max(rep.max_violation, std::max(over, under));
    std::vector<long> nb;
    for (long k = p.col_ptr[i]; k < p.col_ptr[i + 1]; ++k)
      if (p.row_idx[k] != static_cast<long>(i)) nb.push_back(p.row_idx[k]);
    const int sign = over > 0 ? +1 : -1;  // +1: give excess away; -1: take the deficit
    const double amount = w[i] * (over > 0 ? over : under);
    c[i] = over > 0 ? 1.0 : 0.0;
    const double rest = spread(c, w, nb, amount, sign);
    if (rest > 0.0) {
      if (all.empty())
        for (std::size_t j = 0; j < n; ++j) all.push_back(static_cast<long>(j));
      spread(c, w, all, rest, sign);
    }
  }
  return rep;
}

}  // namespace segflow
