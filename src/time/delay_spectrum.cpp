#include "time/delay_spectrum.hpp"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "time/pattern_matrix.hpp"

namespace segflow {
namespace {

using cplx = std::complex<double>;
using SpMat = Eigen::SparseMatrix<cplx, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXcd;

constexpr int kMaxOuter = 30;
constexpr int kMaxInner = 80;
constexpr double kOuterTol = 1e-10;  // |mu| / |lambda| at the root of mu(lambda)
constexpr double kModeTol = 1e-6;    // accepted residual |T v| / |lambda|
constexpr double kDeflate = 1e6;     // inert states' eigenvalue is moved this many |lambda0| away

// T(lambda) = J0 + D diag(e^{-lambda tau}) - lambda I on the pattern plus the diagonal.
class CharacteristicMatrix {
 public:
  CharacteristicMatrix(const DelaySystem& s, double scale) : s_(s), scale_(scale), m_(s.pattern) {
    const SparsityPattern& p = s.pattern;
    inert_.assign(p.n, true);
    for (std::size_t j = 0; j < p.n; ++j)
      for (long k = p.col_ptr[j]; k < p.col_ptr[j + 1]; ++k)
        if (s.J0[static_cast<std::size_t>(k)] != 0.0 || s.D[static_cast<std::size_t>(k)] != 0.0) inert_[j] = false;
    lu_.analyzePattern(m_.A);
  }

  bool set(cplx lambda) {
    const SparsityPattern& p = s_.pattern;
    m_.zero();
    cplx* a = m_.values();
    for (std::size_t j = 0; j < p.n; ++j) {
      const cplx g = s_.tau[j] > 0.0 ? std::exp(-lambda * s_.tau[j]) : cplx(0.0);
      for (long k = p.col_ptr[j]; k < p.col_ptr[j + 1]; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        a[m_.slot[kk]] += s_.J0[kk] + g * s_.D[kk];
      }
      // A state nothing depends on (a zero column, e.g. a bed band's mean) is an eigenvector of
      // T for eigenvalue -lambda: moved far from the shift, it cannot capture the iteration.
      a[m_.diag[j]] -= inert_[j] ? cplx(kDeflate * scale_) : lambda;
    }
    lu_.factorize(m_.A);
    return lu_.info() == Eigen::Success;
  }
  const SpMat& matrix() const { return m_.A; }
  Vec solve(const Vec& b) const { return lu_.solve(b); }

 private:
  const DelaySystem& s_;
  double scale_;
  PatternMatrix<cplx> m_;
  std::vector<bool> inert_;
  Eigen::SparseLU<SpMat> lu_;
};

struct Inner {
  bool ok = false;
  cplx mu;
  double residual = 0.0;
};

// The eigenvalue of the factored T nearest 0 by inverse iteration from v (updated).
Inner nearest_zero(const CharacteristicMatrix& T, Vec& v, double scale, int& solves) {
  Inner r;
  cplx mu_prev(INFINITY, 0.0);
  for (int it = 0; it < kMaxInner; ++it) {
    const Vec x = T.solve(v);
    ++solves;
    const cplx vx = v.dot(x);  // v^H x = 1/mu when v is the eigenvector
    const double nx = x.norm();
    if (!std::isfinite(nx) || nx == 0.0 || vx == cplx(0.0)) return r;
    r.mu = 1.0 / vx;
    v = x / nx;
    if (it >= 2 && std::abs(r.mu - mu_prev) <= 1e-12 * scale + 1e-10 * std::abs(r.mu)) break;
    mu_prev = r.mu;
  }
  const Vec Tv = T.matrix() * v;
  r.mu = v.dot(Tv);
  r.residual = (Tv - r.mu * v).norm() / scale;
  r.ok = std::isfinite(std::abs(r.mu));
  return r;
}

}  // namespace

ComplexMode delay_mode_near(const DelaySystem& sys, std::complex<double> lambda0) {
  ComplexMode out;
  const std::size_t n = sys.pattern.n;
  if (sys.J0.size() != sys.pattern.nnz() || sys.D.size() != sys.pattern.nnz() || sys.tau.size() != n)
    throw std::logic_error("delay_mode_near: inconsistent delay system");
  const double scale = std::abs(lambda0);
  if (!(scale > 0.0)) throw std::logic_error("delay_mode_near: lambda0 must be nonzero");
  CharacteristicMatrix T(sys, scale);
  Vec v(static_cast<int>(n));
  for (int i = 0; i < v.size(); ++i) v[i] = cplx(1.0 + 0.5 * std::sin(1.0 + i), 0.3 * std::cos(2.0 + i));
  v.normalize();
  cplx l_prev = 0.0, f_prev = 0.0, l = lambda0;
  Inner in;
  for (int outer = 0; outer < kMaxOuter; ++outer) {
    ++out.factorisations;
    if (!T.set(l)) {  // exactly singular: l is a mode to round-off
      out.found = true;
      in.residual = 0.0;
      break;
    }
    in = nearest_zero(T, v, scale, out.solves);
    if (!in.ok) break;
    if (std::abs(in.mu) <= kOuterTol * std::abs(l)) {
      out.found = in.residual <= kModeTol;
      break;
    }
    // First step: the fixed point lambda <- lambda + mu (J(lambda) has the eigenvalue lambda + mu).
    const cplx l_next = outer == 0 || in.mu == f_prev ? l + in.mu : l - in.mu * (l - l_prev) / (in.mu - f_prev);
    if (!std::isfinite(std::abs(l_next))) break;
    l_prev = l, f_prev = in.mu, l = l_next;
  }
  out.lambda = l;
  out.residual = in.residual;
  out.mode.assign(v.data(), v.data() + v.size());
  std::ostringstream os;
  os << (out.found ? "mode" : "no mode converged near") << " lambda = " << l.real() << (l.imag() < 0 ? " - " : " + ")
     << std::abs(l.imag()) << " i 1/s (" << out.factorisations << " factorisations, " << out.solves << " solves, residual "
     << out.residual << ")";
  out.message = os.str();
  return out;
}

DelaySystem linear_delay_system(const std::function<FvSystem&(double)>& system_at, const std::vector<double>& c,
                                const std::vector<std::pair<std::size_t, double>>& delay_columns) {
  DelaySystem s;
  std::vector<double> f0(c.size());
  auto jacobian = [&](double sigma, std::vector<double>& values) {
    FvSystem& sys = system_at(sigma);
    if (sys.size() != c.size()) throw std::logic_error("linear_delay_system: state size differs from the system's");
    if (s.pattern.n == 0) s.pattern = sys.jacobian_pattern();
    ColouredJacobian jac(s.pattern);
    values.resize(s.pattern.nnz());
    sys.rhs(0.0, c.data(), f0.data());
    jac.evaluate(sys, 0.0, c.data(), f0.data(), values.data());
  };
  jacobian(-INFINITY, s.J0);
  jacobian(0.0, s.D);
  s.tau.assign(c.size(), 0.0);
  std::vector<bool> delayed(c.size(), false);
  for (const auto& [col, tau] : delay_columns) {
    if (col >= c.size() || delayed[col]) throw std::logic_error("linear_delay_system: bad or repeated delay column");
    delayed[col] = true;
    s.tau[col] = tau;
  }
  for (std::size_t j = 0; j < s.pattern.n; ++j)
    for (long k = s.pattern.col_ptr[j]; k < s.pattern.col_ptr[j + 1]; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      s.D[kk] = delayed[j] ? s.D[kk] - s.J0[kk] : 0.0;  // gain 1 minus gain 0; elsewhere equal up to round-off
    }
  return s;
}

}  // namespace segflow
