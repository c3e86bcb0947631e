// Periodic state by time integration: see periodic_solve.hpp.
#include "time/periodic_solve.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"

namespace segflow {

PeriodicStats integrate_to_periodic(FvSystem& sys, std::vector<double>& c, const PeriodicOptions& opt,
                                    const std::function<void(double, const double*)>& observe,
                                    const std::function<void(long, const double*)>& period_done) {
  if (!(opt.period > 0.0)) throw std::invalid_argument("periodic solve: the period must be > 0");
  if (c.size() != sys.size()) throw std::invalid_argument("periodic solve: state size does not match the system");
  PeriodicStats st;
  CvodeIntegrator cv(sys, c, 0.0, opt.io);
  std::vector<double> last = c;
  const std::size_t n = c.size();
  for (long p = 1; p <= opt.max_periods; ++p) {
    const double t_end = static_cast<double>(p) * opt.period;
    long steps = 0;
    while (cv.time() < t_end) {
      if (++steps > opt.io.max_steps) {
        std::ostringstream os;
        os << "CVODE took numerics.max_steps = " << opt.io.max_steps << " steps in period " << p << " and reached t = "
           << cv.time() << " s of " << t_end << " s; " << cv.stats().summary();
        throw NumericalError(os.str());
      }
      const double t = cv.step(t_end);
      if (observe) observe(t, cv.state());
    }
    const double* y = cv.state();
    double d = 0.0;
    for (std::size_t i = 0; i < n; ++i) d = std::max(d, std::abs(y[i] - last[i]));
    last.assign(y, y + n);
    st.change.push_back(d);
    st.periods = p;
    if (period_done) period_done(p, y);
    if (p >= opt.min_periods && d < opt.tol) {
      st.converged = true;
      break;
    }
  }
  c = last;
  st.cvode = cv.stats();
  return st;
}

}  // namespace segflow
