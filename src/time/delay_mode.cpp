#include "time/delay_mode.hpp"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "time/pattern_matrix.hpp"

namespace segflow {
namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXd;

constexpr int kMaxOuter = 20;
constexpr int kMaxInner = 60;
constexpr double kOuterTol = 1e-9;   // |mu| / sigma at the root of mu(sigma)
constexpr double kModeTol = 1e-6;    // accepted residual |(M + sigma I) v| / sigma
constexpr double kDeflate = 1e6;     // inert states' eigenvalue is moved to (1 + kDeflate) sigma

// M(sigma) + sigma I on the system's pattern (diagonal added), one LU per sigma.
class ShiftedJacobian {
 public:
  explicit ShiftedJacobian(const SparsityPattern& p) : jac_(p), values_(p.nnz()), m_(p) { lu_.analyzePattern(m_.A); }

  // false when the LU fails (M(sigma) + sigma I exactly singular: sigma is a mode to round-off).
  bool set(FvSystem& sys, const std::vector<double>& c, double sigma) {
    f0_.resize(c.size());
    sys.rhs(0.0, c.data(), f0_.data());
    jac_.evaluate(sys, 0.0, c.data(), f0_.data(), values_.data());
    m_.zero();
    double* a = m_.values();
    for (std::size_t k = 0; k < values_.size(); ++k) a[m_.slot[k]] += values_[k];
    for (long d : m_.diag) a[d] += sigma;
    // A state nothing depends on (a zero column: e.g. a bed band's mean, which only books mass)
    // is an eigenvector of eigenvalue 0 for every sigma. Moving that eigenvalue far from the
    // shift deflates it exactly: the column holds the diagonal alone.
    const SpMat& A = m_.A;
    for (std::size_t j = 0; j < m_.diag.size(); ++j) {
      bool inert = true;
      for (long k = A.outerIndexPtr()[j]; inert && k < A.outerIndexPtr()[j + 1]; ++k)
        inert = k == m_.diag[j] ? a[k] == sigma : a[k] == 0.0;
      if (inert) a[m_.diag[j]] += kDeflate * sigma;
    }
    lu_.factorize(m_.A);
    return lu_.info() == Eigen::Success;
  }
  const SpMat& matrix() const { return m_.A; }
  Vec solve(const Vec& b) const { return lu_.solve(b); }

 private:
  ColouredJacobian jac_;
  std::vector<double> values_, f0_;
  PatternMatrix<double> m_;
  Eigen::SparseLU<SpMat> lu_;
};

struct Inner {
  bool ok = false;
  double mu = 0.0, residual = 0.0;
};

// The eigenvalue of the factored matrix nearest 0 by inverse iteration from v (updated).
Inner nearest_zero(const ShiftedJacobian& A, Vec& v, double scale, int& solves) {
  Inner r;
  double mu_prev = INFINITY;
  for (int it = 0; it < kMaxInner; ++it) {
    Vec x = A.solve(v);
    ++solves;
    const double vx = v.dot(x), nx = x.norm();
    if (!std::isfinite(nx) || nx == 0.0) return r;
    r.mu = 1.0 / vx;  // Rayleigh quotient of A^{-1} at the unit vector v
    v = (vx < 0.0 ? -x : x) / nx;
    if (std::abs(r.mu - mu_prev) <= 1e-12 * scale + 1e-9 * std::abs(r.mu) && it >= 2) break;
    mu_prev = r.mu;
  }
  r.mu = v.dot(A.matrix() * v);
  r.residual = (A.matrix() * v - r.mu * v).norm() / scale;
  r.ok = std::isfinite(r.mu);
  return r;
}

}  // namespace

DecayMode slowest_decay(const std::function<FvSystem&(double)>& system_at, const std::vector<double>& c, double sigma0) {
  DecayMode out;
  if (!(sigma0 > 0.0)) throw std::logic_error("slowest_decay: sigma0 must be positive");
  FvSystem& first = system_at(sigma0);
  if (first.size() != c.size()) throw std::logic_error("slowest_decay: state size differs from the system's");
  ShiftedJacobian A(first.jacobian_pattern());
  Vec v(static_cast<int>(c.size()));
  for (int i = 0; i < v.size(); ++i) v[i] = 1.0 + 0.5 * std::sin(1.0 + i);  // deterministic, not orthogonal to the mode
  v.normalize();
  // Secant on mu(sigma) (the eigenvalue of M(sigma) + sigma I nearest 0); the first step is the
  // fixed-point step sigma <- -eig(M(sigma)).
  double s_prev = 0.0, f_prev = 0.0, s = sigma0;
  Inner in;
  for (int outer = 0; outer < kMaxOuter; ++outer) {
    ++out.jacobians;
    if (!A.set(system_at(s), c, s)) {  // exactly singular: s is the mode
      out.found = true;
      out.sigma = s;
      out.message = "singular shifted Jacobian (mode to round-off)";
      return out;
    }
    in = nearest_zero(A, v, sigma0, out.solves);
    if (!in.ok) break;
    if (std::abs(in.mu) <= kOuterTol * s) {
      out.found = in.residual <= kModeTol;
      break;
    }
    double s_next = outer == 0 ? s - in.mu : s - in.mu * (s - s_prev) / (in.mu - f_prev);
    if (!(s_next > 0.0) || !std::isfinite(s_next)) s_next = 0.5 * s;
    s_prev = s, f_prev = in.mu, s = s_next;
  }
  out.sigma = s;
  out.residual = in.residual;
  out.mode.assign(v.data(), v.data() + v.size());
  std::ostringstream os;
  if (out.found)
    os << "real mode, sigma = " << s << " 1/s (" << out.jacobians << " Jacobians, " << out.solves << " solves)";
  else
    os << "no real mode converged near sigma = " << s << " 1/s (|mu| = " << std::abs(in.mu) << ", residual " << in.residual
       << "; a complex pair nearest the shift?)";
  out.message = os.str();
  return out;
}

}  // namespace segflow
