// RAII handles for the SUNDIALS objects that the CVODE and KINSOL wrappers own.
#pragma once
#include <cstdlib>
#include <memory>
#include <string>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <type_traits>

#include "core/error.hpp"
#include "time/klu_ordering.hpp"

namespace segflow::sundials {

struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
struct VectorDeleter { void operator()(N_Vector v) const { N_VDestroy(v); } };
struct MatrixDeleter { void operator()(SUNMatrix m) const { SUNMatDestroy(m); } };
struct SolverDeleter { void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); } };

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using SolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter>;

// The *GetReturnFlagName functions return a string the caller must free (24 B leaked per call).
inline std::string flag_name(char* malloced) {
  std::string s = malloced ? malloced : "?";
  std::free(malloced);
  return s;
}

// KLU on the sparse matrix A (checked here too). Ordering (time/klu_ordering.hpp): AMD, not
// SUNDIALS' default COLAMD (on the tumbler's pattern, where the bed couples mirror cells across
// the layer, AMD leaves 3x less fill), and METIS nested dissection on large systems.
inline SolverPtr klu_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  if (!A) throw NumericalError("cannot create the sparse matrix for KLU");
  SolverPtr LS(SUNLinSol_KLU(y, A, ctx));
  if (!LS) throw NumericalError("cannot create the KLU solver");
  set_klu_ordering(LS.get(), static_cast<std::size_t>(N_VGetLength(y)));
  return LS;
}

}  // namespace segflow::sundials
