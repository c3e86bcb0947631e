#include "time/klu_ordering.hpp"

#include <algorithm>
#include <cholmod.h>
#include <sunlinsol/sunlinsol_klu.h>

#include "core/error.hpp"

namespace segflow {

SuiteSparse_long metis_klu_order(SuiteSparse_long n, SuiteSparse_long* Ap, SuiteSparse_long* Ai, SuiteSparse_long* Perm,
                                 klu_l_common*) {
  cholmod_common cc;
  cholmod_l_start(&cc);
  cc.print = 0;
  int ok = 0;
  cholmod_sparse* A = cholmod_l_allocate_sparse(n, n, Ap[n], 1, 1, 0, CHOLMOD_PATTERN, &cc);
  if (A) {
    std::copy(Ap, Ap + n + 1, static_cast<SuiteSparse_long*>(A->p));
    std::copy(Ai, Ai + Ap[n], static_cast<SuiteSparse_long*>(A->i));
    cholmod_sparse* At = cholmod_l_transpose(A, 0, &cc);
    cholmod_sparse* S = At ? cholmod_l_add(A, At, nullptr, nullptr, 0, 0, &cc) : nullptr;  // pattern of A + A'
    if (S) {
      S->stype = 1;  // the upper part read as the symmetric matrix
      ok = cholmod_l_metis(S, nullptr, 0, 0, Perm, &cc) || cholmod_l_amd(S, nullptr, 0, Perm, &cc);
      cholmod_l_free_sparse(&S, &cc);
    }
    cholmod_l_free_sparse(&At, &cc);
    cholmod_l_free_sparse(&A, &cc);
  }
  cholmod_l_finish(&cc);
  return ok ? 1 : 0;
}

void set_klu_ordering(SUNLinearSolver LS, std::size_t n) {
  if (SUNLinSol_KLUSetOrdering(LS, 0) != SUNLS_SUCCESS) throw NumericalError("KLU: cannot select the AMD ordering");
  if (n < kMetisMinUnknowns) return;
  sun_klu_common* common = SUNLinSol_KLUGetCommon(LS);
  if (!common) throw NumericalError("KLU: no common block to set the METIS ordering on");
  common->ordering = 3;  // the user function below
  common->user_order = &metis_klu_order;
}

}  // namespace segflow
