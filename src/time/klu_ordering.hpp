// Fill-reducing ordering for KLU. AMD (on A + A') below kMetisMinUnknowns; above, METIS nested
// dissection of A + A' (SuiteSparse CHOLMOD's interface to Debian's libmetis), handed to KLU as
// its user ordering. Measured on the tumbler's Newton matrix (validation/benchmarks/
// ordering_tumbler.cpp, validation/tumbler/NOTES.md): METIS leaves 7-32 % less fill than AMD
// and refactors 1.2-1.8x faster from 840 to 50 000 unknowns, but its analysis costs ~10x AMD's,
// which a short Newton solve on a small grid does not recover.
#pragma once
#include <cstddef>
#include <klu.h>
#include <sundials/sundials_linearsolver.h>

namespace segflow {

inline constexpr std::size_t kMetisMinUnknowns = 2000;

// KLU's user-ordering callback (klu_l_common::user_order): METIS on the block's A + A' (CHOLMOD's
// AMD if METIS fails). Returns 1 on success, 0 on failure (KLU then reports KLU_INVALID).
SuiteSparse_long metis_klu_order(SuiteSparse_long n, SuiteSparse_long* Ap, SuiteSparse_long* Ai, SuiteSparse_long* Perm,
                                 klu_l_common* common);

// Sets the ordering of a SUNDIALS KLU solver for an n x n system (AMD or METIS, as above).
void set_klu_ordering(SUNLinearSolver LS, std::size_t n);

}  // namespace segflow
