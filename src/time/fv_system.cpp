#include "time/fv_system.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace segflow {

SparsityPattern SparsityPattern::from_row_stencils(const std::vector<std::vector<long>>& rows) {
  SparsityPattern p;
  p.n = rows.size();
  std::vector<std::set<long>> cols(p.n);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (long c : rows[r]) cols.at(static_cast<std::size_t>(c)).insert(static_cast<long>(r));
  p.col_ptr.assign(p.n + 1, 0);
  for (std::size_t j = 0; j < p.n; ++j) {
    p.col_ptr[j + 1] = p.col_ptr[j] + static_cast<long>(cols[j].size());
    p.row_idx.insert(p.row_idx.end(), cols[j].begin(), cols[j].end());
  }
  return p;
}

ColouredJacobian::ColouredJacobian(const SparsityPattern& p) : p_(p), colour_(p.n, -1) {
  // Greedy distance-2 colouring: two columns share a colour only if no row touches both.
  std::vector<std::vector<long>> cols_of_row(p.n);
  for (std::size_t j = 0; j < p.n; ++j)
    for (long k = p.col_ptr[j]; k < p.col_ptr[j + 1]; ++k) cols_of_row[p.row_idx[k]].push_back(static_cast<long>(j));
  std::vector<int> mark(p.n + 1, -1);
  for (std::size_t j = 0; j < p.n; ++j) {
    for (long k = p.col_ptr[j]; k < p.col_ptr[j + 1]; ++k)
      for (long other : cols_of_row[p.row_idx[k]])
        if (colour_[other] >= 0) mark[colour_[other]] = static_cast<int>(j);
    int c = 0;
    while (mark[c] == static_cast<int>(j)) ++c;
    colour_[j] = c;
    n_colours_ = std::max(n_colours_, c + 1);
  }
  cp_.resize(p.n);
  fp_.resize(p.n);
}

void ColouredJacobian::evaluate(FvSystem& sys, double t, const double* c, const double* f0, double* values) {
  const std::size_t n = p_.n;
  std::vector<double> h(n);
  for (int col = 0; col < n_colours_; ++col) {
    std::copy(c, c + n, cp_.begin());
    for (std::size_t j = 0; j < n; ++j) {
      if (colour_[j] != col) continue;
      // Step towards the interior of [0, 1], so that flux clipping at the bounds does not
      // turn the difference one-sided and zero.
      const double mag = 1e-7 * std::max(1.0, std::abs(c[j]));
      h[j] = c[j] > 0.5 ? -mag : mag;
      cp_[j] = c[j] + h[j];
      h[j] = cp_[j] - c[j];  // the increment actually represented
    }
    sys.rhs(t, cp_.data(), fp_.data());
    for (std::size_t j = 0; j < n; ++j) {
      if (colour_[j] != col) continue;
      for (long k = p_.col_ptr[j]; k < p_.col_ptr[j + 1]; ++k) {
        const long i = p_.row_idx[k];
        values[k] = (fp_[i] - f0[i]) / h[j];
      }
    }
  }
}

}  // namespace segflow
