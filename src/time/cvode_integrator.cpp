#include "time/cvode_integrator.hpp"

#include <cmath>
#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sstream>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "time/fv_system.hpp"
#include "core/error.hpp"
#include "time/sundials_handles.hpp"

namespace segflow {

std::string SolverStats::summary() const {
  std::ostringstream os;
  os << "steps " << steps << ", rhs evals " << rhs_evals << " (+" << rhs_evals_jacobian
     << " for the Jacobian), Jacobian evals " << jac_evals << ", linear setups " << linear_setups
     << ", Newton iters " << nonlinear_iters << ", Newton conv fails " << nonlinear_conv_fails
     << ", error-test fails " << error_test_fails << ", restarts " << restarts << ", projections " << projections << ", last step " << last_step << " s";
  return os.str();
}

namespace {

using sundials::ContextPtr;
using sundials::MatrixPtr;
using sundials::SolverPtr;
using sundials::VectorPtr;

struct CvodeDeleter { void operator()(void* m) const { CVodeFree(&m); } };

using CvodePtr = std::unique_ptr<void, CvodeDeleter>;

void check(int flag, const char* what) {
  if (flag < 0) throw NumericalError(std::string(what) + " failed: " + sundials::flag_name(CVodeGetReturnFlagName(flag)));
}

}  // namespace

struct CvodeIntegrator::Impl {
  FvSystem* sys = nullptr;
  ContextPtr ctx;
  VectorPtr y, constraints;
  MatrixPtr A;
  SolverPtr LS;
  CvodePtr mem;
  std::unique_ptr<ColouredJacobian> jac;
  std::vector<double> f0;
  long rhs_jac = 0;
  std::function<bool(double, double*, double*)> projection;
  long projections_applied = 0;
  std::exception_ptr saved;   // exception thrown inside a callback
  std::string last_cvode_message;

  static int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      const double* d = N_VGetArrayPointer(ydot);
      for (std::size_t i = 0; i < self->sys->size(); ++i)
        if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries with a smaller step
      return 0;
    } catch (...) {
      self->saved = std::current_exception();
      return -1;
    }
  }

  static int jac_cb(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    try {
      const auto& p = self->jac->pattern();
      sunindextype* colptr = SUNSparseMatrix_IndexPointers(J);
      sunindextype* rowval = SUNSparseMatrix_IndexValues(J);
      for (std::size_t j = 0; j <= p.n; ++j) colptr[j] = p.col_ptr[j];
      for (std::size_t k = 0; k < p.nnz(); ++k) rowval[k] = p.row_idx[k];
      self->jac->evaluate(*self->sys, t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy), SUNSparseMatrix_Data(J));
      self->rhs_jac += self->jac->colours();
      return 0;
    } catch (...) {
      self->saved = std::current_exception();
      return -1;
    }
  }

  static int proj_cb(realtype t, N_Vector y, N_Vector corr, realtype, N_Vector, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      N_VConst(0.0, corr);
      if (self->projection(t, N_VGetArrayPointer(y), N_VGetArrayPointer(corr))) ++self->projections_applied;
      return 0;
    } catch (...) {
      self->saved = std::current_exception();
      return -1;
    }
  }

  static void err_cb(int code, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<Impl*>(data);
    std::ostringstream os;
    os << module << "::" << function << " (" << code << "): " << msg;
    self->last_cvode_message = os.str();
  }
};

CvodeIntegrator::CvodeIntegrator(FvSystem& sys, const std::vector<double>& c0, double t0,
                                 const IntegratorOptions& opt)
    : impl_(std::make_unique<Impl>()), t_(t0) {
  Impl& m = *impl_;
  m.sys = &sys;
  const auto n = static_cast<sunindextype>(sys.size());
  if (c0.size() != sys.size()) throw std::logic_error("initial state has the wrong size");
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw NumericalError("SUNContext_Create failed");
  m.ctx.reset(ctx);
  m.y.reset(N_VNew_Serial(n, ctx));
  std::copy(c0.begin(), c0.end(), N_VGetArrayPointer(m.y.get()));
  m.jac = std::make_unique<ColouredJacobian>(sys.jacobian_pattern());
  m.f0.resize(sys.size());
  m.A.reset(SUNSparseMatrix(n, n, static_cast<sunindextype>(m.jac->pattern().nnz()), CSC_MAT, ctx));
  m.LS = sundials::klu_solver(m.y.get(), m.A.get(), ctx);
  m.mem.reset(CVodeCreate(CV_BDF, ctx));
  void* mem = m.mem.get();
  check(CVodeSetErrHandlerFn(mem, &Impl::err_cb, &m), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem, &Impl::rhs_cb, t0, m.y.get()), "CVodeInit");
  check(CVodeSetUserData(mem, &m), "CVodeSetUserData");
  check(CVodeSStolerances(mem, opt.rtol, opt.atol), "CVodeSStolerances");
  check(CVodeSetLinearSolver(mem, m.LS.get(), m.A.get()), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem, &Impl::jac_cb), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, opt.max_steps), "CVodeSetMaxNumSteps");
  if (opt.max_step > 0) check(CVodeSetMaxStep(mem, opt.max_step), "CVodeSetMaxStep");
  if (opt.projection) {
    m.projection = opt.projection;
    check(CVodeSetProjFn(mem, &Impl::proj_cb), "CVodeSetProjFn");
    check(CVodeSetProjErrEst(mem, SUNFALSE), "CVodeSetProjErrEst");  // error test on the unprojected step
  }
  if (opt.nonnegative) {
    m.constraints.reset(N_VNew_Serial(n, ctx));
    N_VConst(1.0, m.constraints.get());  // 1.0 means c_i >= 0
    check(CVodeSetConstraints(mem, m.constraints.get()), "CVodeSetConstraints");
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

double CvodeIntegrator::step(double t_stop) {
  Impl& m = *impl_;
  void* mem = m.mem.get();
  check(CVodeSetStopTime(mem, t_stop), "CVodeSetStopTime");
  realtype t_reached = t_;
  const int flag = CVode(mem, t_stop, m.y.get(), &t_reached, CV_ONE_STEP);
  if (m.saved) {
    auto e = m.saved;
    m.saved = nullptr;
    std::rethrow_exception(e);
  }
  if (flag < 0) {
    std::ostringstream os;
    os << "CVODE failed at t = " << t_reached << " s with flag " << sundials::flag_name(CVodeGetReturnFlagName(flag))
       << (m.last_cvode_message.empty() ? "" : " (" + m.last_cvode_message + ")") << "; " << stats().summary();
    throw NumericalError(os.str());
  }
  t_ = t_reached;
  m.sys->on_step_accepted(t_, N_VGetArrayPointer(m.y.get()));
  return t_;
}

double CvodeIntegrator::advance_to(double t_out) {
  while (t_ < t_out * (1 - 1e-15) && t_ < t_out) step(t_out);
  return t_;
}

void CvodeIntegrator::reset_state(const double* c) {
  Impl& m = *impl_;
  before_restarts_ = stats();
  m.rhs_jac = 0;
  std::copy(c, c + m.sys->size(), N_VGetArrayPointer(m.y.get()));
  check(CVodeReInit(m.mem.get(), t_, m.y.get()), "CVodeReInit");
  ++restarts_;
}

const double* CvodeIntegrator::state() const { return N_VGetArrayPointer(impl_->y.get()); }

std::vector<double> CvodeIntegrator::derivative() const {
  Impl& m = *impl_;
  VectorPtr dky(N_VClone(m.y.get()));
  check(CVodeGetDky(m.mem.get(), t_, 1, dky.get()), "CVodeGetDky");
  const double* d = N_VGetArrayPointer(dky.get());
  return {d, d + m.sys->size()};
}

SolverStats CvodeIntegrator::stats() const {
  const Impl& m = *impl_;
  void* mem = m.mem.get();
  SolverStats s;
  CVodeGetNumSteps(mem, &s.steps);
  CVodeGetNumRhsEvals(mem, &s.rhs_evals);
  CVodeGetNumJacEvals(mem, &s.jac_evals);
  CVodeGetNumLinSolvSetups(mem, &s.linear_setups);
  CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iters);
  CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_conv_fails);
  CVodeGetNumErrTestFails(mem, &s.error_test_fails);
  CVodeGetLastStep(mem, &s.last_step);
  s.rhs_evals_jacobian = m.rhs_jac;
  const SolverStats& b = before_restarts_;
  s.steps += b.steps;
  s.rhs_evals += b.rhs_evals;
  s.rhs_evals_jacobian += b.rhs_evals_jacobian;
  s.jac_evals += b.jac_evals;
  s.linear_setups += b.linear_setups;
  s.nonlinear_iters += b.nonlinear_iters;
  s.nonlinear_conv_fails += b.nonlinear_conv_fails;
  s.error_test_fails += b.error_test_fails;
  s.restarts = restarts_;
  s.projections = m.projections_applied;
  s.method = "CVODE BDF (variable order 1-5) + Newton + KLU, coloured FD Jacobian (" +
             std::to_string(m.jac->colours()) + " colours, " + std::to_string(m.jac->pattern().nnz()) + " nonzeros)";
  return s;
}

}  // namespace segflow
