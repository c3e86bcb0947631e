// A sparse matrix (Eigen CSC) on a system's Jacobian pattern plus its diagonal, with the slot of
// every pattern entry and of every diagonal entry in the matrix's value array. delay_mode and
// delay_spectrum both assemble shifted Jacobians (J - shift I) this way, real and complex.
#pragma once
#include <Eigen/SparseCore>
#include <algorithm>
#include <vector>

#include "time/fv_system.hpp"

namespace segflow {

template <class Scalar>
struct PatternMatrix {
  Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> A;
  std::vector<long> slot;  // slot[k]: index in A's values of the pattern's k-th entry
  std::vector<long> diag;  // diag[j]: index in A's values of (j, j)

  explicit PatternMatrix(const SparsityPattern& p) {
    std::vector<Eigen::Triplet<Scalar, int>> t;
    t.reserve(p.nnz() + p.n);
    for (std::size_t j = 0; j < p.n; ++j) {
      t.emplace_back(static_cast<int>(j), static_cast<int>(j), Scalar(0));
      for (long k = p.col_ptr[j]; k < p.col_ptr[j + 1]; ++k) t.emplace_back(static_cast<int>(p.row_idx[k]), static_cast<int>(j), Scalar(0));
    }
    A.resize(static_cast<int>(p.n), static_cast<int>(p.n));
    A.setFromTriplets(t.begin(), t.end());  // duplicates (the diagonal) are summed: still zero
    A.makeCompressed();
    auto at = [&](long i, std::size_t j) {
      const int* b = A.innerIndexPtr() + A.outerIndexPtr()[j];
      const int* e = A.innerIndexPtr() + A.outerIndexPtr()[j + 1];
      return static_cast<long>(std::lower_bound(b, e, static_cast<int>(i)) - A.innerIndexPtr());
    };
    slot.resize(p.nnz());
    diag.resize(p.n);
    for (std::size_t j = 0; j < p.n; ++j) {
      diag[j] = at(static_cast<long>(j), j);
      for (long k = p.col_ptr[j]; k < p.col_ptr[j + 1]; ++k) slot[static_cast<std::size_t>(k)] = at(p.row_idx[k], j);
    }
  }
  Scalar* values() { return A.valuePtr(); }
  void zero() { std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), Scalar(0)); }
};

}  // namespace segflow
