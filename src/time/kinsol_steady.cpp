#include "time/kinsol_steady.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <kinsol/kinsol.h>
#include <memory>
#include <nvector/nvector_serial.h>
#include <sstream>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "core/error.hpp"
#include "time/sundials_handles.hpp"

namespace segflow {

std::string SteadyStats::summary() const {
  std::ostringstream os;
  os << "Newton iters " << iters << ", residual evals " << residual_evals << " (+" << residual_evals_jacobian
     << " for the Jacobian), Jacobian evals " << jac_evals;
  if (krylov_iters > 0) os << ", GMRES iters " << krylov_iters;
  os << ", line-search backtracks " << backtracks
     << ", final max|G|/rate " << residual_norm << " (" << message << ")";
  return os.str();
}

namespace {

using sundials::ContextPtr;
using sundials::MatrixPtr;
using sundials::SolverPtr;
using sundials::VectorPtr;

struct KinsolDeleter { void operator()(void* m) const { KINFree(&m); } };

using KinsolPtr = std::unique_ptr<void, KinsolDeleter>;

void check(int flag, const char* what) {
  if (flag < 0) throw NumericalError(std::string(what) + " failed: " + sundials::flag_name(KINGetReturnFlagName(flag)));
}

// A system's coloured FD Jacobian, scaled like G, on its pattern with the conservation row added.
struct Assembly {
  FvSystem* sys = nullptr;
  std::unique_ptr<ColouredJacobian> jac;
  SparsityPattern full;               // pattern + the conservation row in every column
  std::vector<long> base_to_full;     // index of each base-pattern entry in `full`
  std::vector<long> row_entry;        // per column: index of the conservation-row entry in `full`
  std::vector<double> g, values;
};

void augment_pattern(Assembly& a, const SparsityPattern& base, std::size_t n, std::size_t row);

struct Problem {
  FvSystem* sys = nullptr;
  const std::vector<double>* w = nullptr;
  double mass = 0.0, wsum = 0.0, rate = 1.0;
  std::size_t row = 0;
  Assembly own, other;                 // the residual's Jacobian; a separate preconditioner's
  Assembly* pre = &own;                // the one the preconditioner factors
  long jac_rhs = 0;
  std::exception_ptr saved;
  std::string last_message;

  void init(Assembly& a, FvSystem& s, std::size_t n) {
    a.sys = &s;
    const SparsityPattern base = s.jacobian_pattern();
    a.jac = std::make_unique<ColouredJacobian>(base);
    a.g.resize(n);
    a.values.resize(base.nnz());
    augment_pattern(a, base, n, row);
  }

  // G scaled: rows / rate; conservation row: relative mass defect.
  void evaluate(const double* c, double* out) {
    sys->rhs(0.0, c, out);
    const std::size_t n = sys->size();
    for (std::size_t i = 0; i < n; ++i) out[i] /= rate;
    long double m = 0.0L;
    for (std::size_t i = 0; i < n; ++i) m += static_cast<long double>((*w)[i]) * c[i];
    out[row] = static_cast<double>((m - mass) / wsum);
  }

  static int func_cb(N_Vector u, N_Vector f, void* data) {
    auto* self = static_cast<Problem*>(data);
    try {
      self->evaluate(N_VGetArrayPointer(u), N_VGetArrayPointer(f));
      const double* d = N_VGetArrayPointer(f);
      for (std::size_t i = 0; i < self->sys->size(); ++i)
        if (!std::isfinite(d[i])) return 1;  // recoverable: the line search shortens the step
      return 0;
    } catch (...) {
      self->saved = std::current_exception();
      return -1;
    }
  }

  // The coloured FD Jacobian of a's scaled G at c, with the conservation row, into J.
  void fill_jacobian(Assembly& a, const double* c, SUNMatrix J) {
    a.sys->rhs(0.0, c, a.g.data());
    a.jac->evaluate(*a.sys, 0.0, c, a.g.data(), a.values.data());
    jac_rhs += a.jac->colours();
    const SparsityPattern& P = a.full;
    sunindextype* colptr = SUNSparseMatrix_IndexPointers(J);
    sunindextype* rowval = SUNSparseMatrix_IndexValues(J);
    double* v = SUNSparseMatrix_Data(J);
    for (std::size_t j = 0; j <= P.n; ++j) colptr[j] = P.col_ptr[j];
    for (std::size_t k = 0; k < P.nnz(); ++k) {
      rowval[k] = P.row_idx[k];
      v[k] = 0.0;
    }
    for (std::size_t k = 0; k < a.values.size(); ++k)
      if (a.base_to_full[k] >= 0) v[a.base_to_full[k]] = a.values[k] / rate;
    for (std::size_t j = 0; j < P.n; ++j) v[a.row_entry[j]] = (*w)[j] / wsum;
  }

  static int jac_cb(N_Vector u, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector) {
    auto* self = static_cast<Problem*>(data);
    try {
      self->fill_jacobian(self->own, N_VGetArrayPointer(u), J);
      return 0;
    } catch (...) {
      self->saved = std::current_exception();
      return -1;
    }
  }

  // Newton-Krylov preconditioner: P = the KLU factorisation of the Jacobian at the latest setup.
  SUNMatrix pmat = nullptr;
  SUNLinearSolver pklu = nullptr;
  long prec_setups = 0;

  static int psetup_cb(N_Vector u, N_Vector, N_Vector, N_Vector, void* data) {
    auto* self = static_cast<Problem*>(data);
    try {
      self->fill_jacobian(*self->pre, N_VGetArrayPointer(u), self->pmat);
      ++self->prec_setups;
      return SUNLinSolSetup(self->pklu, self->pmat) == SUNLS_SUCCESS ? 0 : 1;
    } catch (...) {
      self->saved = std::current_exception();
      return -1;
    }
  }

  static int psolve_cb(N_Vector, N_Vector, N_Vector, N_Vector, N_Vector v, void* data) {
    auto* self = static_cast<Problem*>(data);
    return SUNLinSolSolve(self->pklu, self->pmat, v, v, 0.0) == SUNLS_SUCCESS ? 0 : 1;
  }

  static void err_cb(int code, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<Problem*>(data);
    std::ostringstream os;
    os << module << "::" << function << " (" << code << "): " << msg;
    self->last_message = os.str();
  }
};

// `full`: the base pattern with the conservation row present in every column; base_to_full maps
// each base entry into it (-1 for the base's own conservation-row entries, which the weights replace).
void augment_pattern(Assembly& a, const SparsityPattern& base, std::size_t n, std::size_t row) {
  a.full.n = n;
  a.full.col_ptr.assign(n + 1, 0);
  a.base_to_full.resize(base.nnz());
  a.row_entry.resize(n);
  const long r = static_cast<long>(row);
  for (std::size_t j = 0; j < n; ++j) {
    bool placed = false;
    for (long k = base.col_ptr[j]; k < base.col_ptr[j + 1]; ++k) {
      const long i = base.row_idx[k];
      if (!placed && i >= r) {
        if (i != r) a.full.row_idx.push_back(r);
        a.row_entry[j] = static_cast<long>(a.full.row_idx.size()) - (i == r ? 0 : 1);
        placed = true;
      }
      a.base_to_full[static_cast<std::size_t>(k)] = static_cast<long>(a.full.row_idx.size());
      a.full.row_idx.push_back(i);
    }
    if (!placed) {
      a.row_entry[j] = static_cast<long>(a.full.row_idx.size());
      a.full.row_idx.push_back(r);
    }
    a.full.col_ptr[j + 1] = static_cast<long>(a.full.row_idx.size());
  }
  for (std::size_t k = 0; k < base.nnz(); ++k)
    if (base.row_idx[k] == r) a.base_to_full[k] = -1;
}

// Direct Newton (KLU on the coloured Jacobian) or Newton-Krylov (GMRES preconditioned by a KLU
// factorisation refreshed at KINSOL's setups), and the tolerances.
void configure(void* km, Problem& p, const SteadyOptions& opt, N_Vector u, SUNMatrix A, SUNLinearSolver klu,
               SolverPtr& gmres, SUNContext ctx) {
  check(KINSetErrHandlerFn(km, &Problem::err_cb, &p), "KINSetErrHandlerFn");
  check(KINInit(km, &Problem::func_cb, u), "KINInit");
  check(KINSetUserData(km, &p), "KINSetUserData");
  if (opt.krylov) {
    gmres.reset(SUNLinSol_SPGMR(u, SUN_PREC_RIGHT, opt.krylov_dim, ctx));
    if (!gmres) throw NumericalError("cannot create the GMRES solver");
    p.pmat = A;
    p.pklu = klu;
    check(KINSetLinearSolver(km, gmres.get(), nullptr), "KINSetLinearSolver");
    check(KINSetPreconditioner(km, &Problem::psetup_cb, &Problem::psolve_cb), "KINSetPreconditioner");
  } else {
    check(KINSetLinearSolver(km, klu, A), "KINSetLinearSolver");
    check(KINSetJacFn(km, &Problem::jac_cb), "KINSetJacFn");
  }
  check(KINSetFuncNormTol(km, opt.ftol), "KINSetFuncNormTol");
  check(KINSetScaledStepTol(km, opt.step_tol), "KINSetScaledStepTol");
  check(KINSetNumMaxIters(km, opt.max_iters), "KINSetNumMaxIters");
  check(KINSetMaxSetupCalls(km, opt.setup_every), "KINSetMaxSetupCalls");
}

SteadyStats statistics(void* km, const Problem& p, const SteadyOptions& opt, int flag) {
  SteadyStats s;
  s.attempted = true;
  KINGetNumNonlinSolvIters(km, &s.iters);
  KINGetNumFuncEvals(km, &s.residual_evals);
  if (opt.krylov) {
    s.jac_evals = p.prec_setups;
    KINGetNumLinIters(km, &s.krylov_iters);
  } else {
    KINGetNumJacEvals(km, &s.jac_evals);
  }
  KINGetNumBacktrackOps(km, &s.backtracks);
  KINGetFuncNorm(km, &s.residual_norm);
  s.residual_evals_jacobian = p.jac_rhs;
  s.converged = flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK;
  s.message = sundials::flag_name(KINGetReturnFlagName(flag));
  if (!s.converged && !p.last_message.empty()) s.message += ": " + p.last_message;
  return s;
}

}  // namespace

SteadyStats solve_steady(FvSystem& residual, const std::vector<double>& weights, double mass, std::size_t conserved_row,
                         double rate, std::vector<double>& c, const SteadyOptions& opt) {
  const std::size_t n = residual.size();
  if (c.size() != n || weights.size() != n || conserved_row >= n || !(rate > 0.0))
    throw std::logic_error("solve_steady: inconsistent sizes, row or rate");
  Problem p;
  p.sys = &residual;
  p.w = &weights;
  p.mass = mass;
  p.rate = rate;
  p.row = conserved_row;
  for (double x : weights) p.wsum += x;
  if (opt.krylov && opt.preconditioner && opt.preconditioner != &residual) {
    if (opt.preconditioner->size() != n) throw std::logic_error("solve_steady: preconditioner of another size");
    p.init(p.other, *opt.preconditioner, n);
    p.pre = &p.other;
  } else {
    p.init(p.own, residual, n);
  }
  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0) throw NumericalError("SUNContext_Create failed");
  ContextPtr ctx(raw_ctx);
  const auto nn = static_cast<sunindextype>(n);
  VectorPtr u(N_VNew_Serial(nn, raw_ctx)), scale(N_VNew_Serial(nn, raw_ctx));
  std::copy(c.begin(), c.end(), N_VGetArrayPointer(u.get()));
  N_VConst(1.0, scale.get());
  // The matrix KLU factors: the residual's Jacobian (direct Newton) or the preconditioner's.
  MatrixPtr A(SUNSparseMatrix(nn, nn, static_cast<sunindextype>(p.pre->full.nnz()), CSC_MAT, raw_ctx));
  SolverPtr LS = sundials::klu_solver(u.get(), A.get(), raw_ctx);
  SolverPtr gmres;
  KinsolPtr mem(KINCreate(raw_ctx));
  void* km = mem.get();
  configure(km, p, opt, u.get(), A.get(), LS.get(), gmres, raw_ctx);

  const int flag = KINSol(km, u.get(), KIN_LINESEARCH, scale.get(), scale.get());
  if (p.saved) std::rethrow_exception(p.saved);
  SteadyStats s = statistics(km, p, opt, flag);
  if (s.converged) {
    // Verify in the max norm ourselves: KIN_STEP_LT_STPTOL is not success, but be explicit anyway.
    std::vector<double> g(n);
    p.evaluate(N_VGetArrayPointer(u.get()), g.data());
    double worst = 0.0;
    for (double x : g) worst = std::max(worst, std::abs(x));
    s.residual_norm = worst;
    s.converged = worst <= opt.ftol * (1 + 1e-12);
    const double* uv = N_VGetArrayPointer(u.get());
    if (s.converged) c.assign(uv, uv + n);
  }
  return s;
}

}  // namespace segflow
