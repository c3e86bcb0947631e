// Fill-reducing orderings for the tumbler's steady Newton matrix (issue 14; not a test): KLU with
// AMD, COLAMD (SUNDIALS' default) and METIS nested dissection (time/klu_ordering.hpp: CHOLMOD's
// cholmod_l_metis on the pattern of A + A', handed to KLU as a user ordering), on the
// matrix that kinsol_steady.cpp factors: the coloured FD Jacobian of the steady equations at the
// initial state, rows scaled by the rate, the conserved row replaced by the mass weights.
// Prints per grid: cells, nnz(A), nnz(L + U) and the min / median / max over `repeats` of one
// klu_l_refactor and of one solve, per ordering.
// Run: ./build/validation/benchmarks/ordering_tumbler [repeats] [cells_across ...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <klu.h>
#include <umfpack.h>
#include <string>
#include <vector>

#include "continuum/continuum_case.hpp"
#include "core/case_paths.hpp"
#include "time/klu_ordering.hpp"

using namespace segflow;

namespace {

struct Csc {
  long n = 0;
  std::vector<long> p, i;
  std::vector<double> x;
};

// The steady Jacobian with the conservation row, as kinsol_steady.cpp builds it.
Csc newton_matrix(ContinuumProblem& P) {
  FvSystem& S = *P.steady_system();
  const std::size_t n = S.size(), row = P.conserved_row();
  const double rate = P.relaxation_rate();
  const auto& w = S.mass_weights();
  double wsum = 0;
  for (double v : w) wsum += v;
  const SparsityPattern base = S.jacobian_pattern();
  ColouredJacobian J(base);
  std::vector<double> c = P.initial_state(), f0(n), v(base.nnz());
  S.rhs(0, c.data(), f0.data());
  J.evaluate(S, 0, c.data(), f0.data(), v.data());
  Csc A;
  A.n = static_cast<long>(n);
  A.p.push_back(0);
  for (std::size_t j = 0; j < n; ++j) {
    bool placed = false;
    for (long k = base.col_ptr[j]; k < base.col_ptr[j + 1]; ++k) {
      const long r = base.row_idx[k];
      if (!placed && r >= static_cast<long>(row)) {
        A.i.push_back(static_cast<long>(row)), A.x.push_back(w[j] / wsum), placed = true;
        if (r == static_cast<long>(row)) continue;
      }
      A.i.push_back(r), A.x.push_back(v[k] / rate);
    }
    if (!placed) A.i.push_back(static_cast<long>(row)), A.x.push_back(w[j] / wsum);
    A.p.push_back(static_cast<long>(A.i.size()));
  }
  return A;
}

std::string mmm(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  char b[80];
  std::snprintf(b, sizeof b, "%.3f / %.3f / %.3f", v.front(), v[v.size() / 2], v.back());
  return b;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void measure(Csc& A, int ordering, const char* name, int repeats) {
  klu_l_common common;
  klu_l_defaults(&common);
  common.ordering = ordering == 2 ? 3 : ordering;
  if (ordering == 2) common.user_order = &metis_klu_order;
  const auto ta = std::chrono::steady_clock::now();
  klu_l_symbolic* sym = klu_l_analyze(A.n, A.p.data(), A.i.data(), &common);
  const double analyse_ms = ms_since(ta);
  klu_l_numeric* num = sym ? klu_l_factor(A.p.data(), A.i.data(), A.x.data(), sym, &common) : nullptr;
  if (!num) {
    std::printf("  %-7s failed (KLU status %d)\n", name, common.status);
    return;
  }
  std::vector<double> refactor, solve, b(static_cast<std::size_t>(A.n));
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    klu_l_refactor(A.p.data(), A.i.data(), A.x.data(), sym, num, &common);
    refactor.push_back(ms_since(t0));
    std::fill(b.begin(), b.end(), 1.0);
    t0 = std::chrono::steady_clock::now();
    klu_l_solve(sym, num, A.n, 1, b.data(), &common);
    solve.push_back(ms_since(t0));
  }
  std::printf("  %-7s nnz(L+U) %9ld  analyse %8.2f ms  refactor %s ms  solve %s ms\n", name,
              static_cast<long>(num->lnz + num->unz), analyse_ms, mmm(refactor).c_str(), mmm(solve).c_str());
  klu_l_free_numeric(&num, &common);
  klu_l_free_symbolic(&sym, &common);
}

// UMFPACK (multifrontal, BLAS-3 on the frontal matrices) with the given ordering: one numeric
// factorisation (symbolic reused) and one solve without iterative refinement, per repeat.
void measure_umfpack(Csc& A, int ordering, const char* name, int repeats) {
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_dl_defaults(control);
  control[UMFPACK_ORDERING] = ordering;
  control[UMFPACK_IRSTEP] = 0;
  void* sym = nullptr;
  const auto ta = std::chrono::steady_clock::now();
  if (umfpack_dl_symbolic(A.n, A.n, A.p.data(), A.i.data(), A.x.data(), &sym, control, info) != UMFPACK_OK) {
    std::printf("  %-7s symbolic failed\n", name);
    return;
  }
  const double analyse_ms = ms_since(ta);
  std::vector<double> factor, solve, b(static_cast<std::size_t>(A.n)), x(b.size());
  std::vector<long> wi(b.size());
  std::vector<double> wx(5 * b.size());
  double lnz = 0;
  for (int r = 0; r < repeats; ++r) {
    void* num = nullptr;
    auto t0 = std::chrono::steady_clock::now();
    const int st = umfpack_dl_numeric(A.p.data(), A.i.data(), A.x.data(), sym, &num, control, info);
    factor.push_back(ms_since(t0));
    if (st != UMFPACK_OK) {
      std::printf("  %-7s numeric failed (%d)\n", name, st);
      umfpack_dl_free_symbolic(&sym);
      return;
    }
    lnz = info[UMFPACK_LNZ] + info[UMFPACK_UNZ];
    std::fill(b.begin(), b.end(), 1.0);
    t0 = std::chrono::steady_clock::now();
    umfpack_dl_wsolve(UMFPACK_A, A.p.data(), A.i.data(), A.x.data(), x.data(), b.data(), num, control, info, wi.data(),
                      wx.data());
    solve.push_back(ms_since(t0));
    umfpack_dl_free_numeric(&num);
  }
  std::printf("  %-7s nnz(L+U) %9ld  analyse %8.2f ms  factor   %s ms  solve %s ms\n", name, static_cast<long>(lnz),
              analyse_ms, mmm(factor).c_str(), mmm(solve).c_str());
  umfpack_dl_free_symbolic(&sym);
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 5;
  std::vector<int> grids;
  for (int k = 2; k < argc; ++k) grids.push_back(std::atoi(argv[k]));
  if (grids.empty()) grids = {28, 56, 112, 224};
  for (int M : grids) {
    auto L = load_continuum_case(RawCase::from_file(resolve_case_path("tumbler")),
                                 {parse_override("numerics.cells_across=" + std::to_string(M))});
    Csc A = newton_matrix(*L->problem);
    std::printf("cells_across %d: %ld unknowns, nnz(A) %zu\n", M, A.n, A.i.size());
    const char* names[] = {"AMD", "COLAMD", "METIS"};
    for (int o = 0; o < 3; ++o)
      if (o != 1 || A.n < 20000) measure(A, o, names[o], repeats);  // COLAMD's fill at 224 tubes exhausts memory
    measure_umfpack(A, UMFPACK_ORDERING_AMD, "U-AMD", repeats);
    measure_umfpack(A, UMFPACK_ORDERING_METIS, "U-METIS", repeats);
    if (L->problem->set_low_order(true)) {  // the first-order scheme's Jacobian, its zeros dropped
      Csc B = newton_matrix(*L->problem);
      L->problem->set_low_order(false);
      Csc C;
      C.n = B.n;
      C.p.push_back(0);
      for (long j = 0; j < B.n; ++j) {
        for (long k = B.p[j]; k < B.p[j + 1]; ++k)
          if (B.x[k] != 0.0 || B.i[k] == j) C.i.push_back(B.i[k]), C.x.push_back(B.x[k]);
        C.p.push_back(static_cast<long>(C.i.size()));
      }
      std::printf(" first order: nnz(A) %zu\n", C.i.size());
      measure(C, 2, "METIS", repeats);
      measure_umfpack(C, UMFPACK_ORDERING_METIS, "U-METIS", repeats);
    }
  }
  return 0;
}
