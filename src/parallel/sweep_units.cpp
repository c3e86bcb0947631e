#include "parallel/sweep_units.hpp"

#include <algorithm>

namespace segflow::parallel {

std::vector<SweepUnit> sweep_units(const std::vector<SweepAxis>& axes, std::size_t min_units) {
  std::vector<SweepUnit> units;
  if (axes.empty()) return units;
  std::size_t total = 1;
  for (const auto& a : axes) total *= a.values.size();
  const std::size_t n_last = axes.back().values.size();
  if (n_last == 0) return units;
  const std::size_t lines = total / n_last;
  const std::size_t pieces = std::min(n_last, std::max<std::size_t>(1, (min_units + lines - 1) / lines));
  for (std::size_t line = 0; line < lines; ++line) {
    // Values of the leading axes on this line (row-major, the last axis fastest).
    std::vector<std::string> lead(axes.size() - 1);
    std::size_t rest = line;
    for (std::size_t ax = axes.size() - 1; ax-- > 0;) {
      lead[ax] = axes[ax].values[rest % axes[ax].values.size()];
      rest /= axes[ax].values.size();
    }
    for (std::size_t p = 0; p < pieces; ++p) {
      const std::size_t b = p * n_last / pieces, e = (p + 1) * n_last / pieces;
      SweepUnit u;
      u.begin = line * n_last + b;
      u.end = line * n_last + e;
      for (std::size_t ax = 0; ax + 1 < axes.size(); ++ax) u.axes.push_back({axes[ax].key, {lead[ax]}});
      const auto& last = axes.back();
      u.axes.push_back({last.key, std::vector<std::string>(last.values.begin() + b, last.values.begin() + e)});
      units.push_back(std::move(u));
    }
  }
  return units;
}

}  // namespace segflow::parallel
