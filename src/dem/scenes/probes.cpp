#include "dem/scenes/probes.hpp"

#include <algorithm>
#include <cmath>

namespace segflow::dem::scenes {

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  LinearFit f;
  double sw = 0, sx = 0, sy = 0;
  long n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double wi = w.empty() ? 1.0 : w[i];
    if (!(wi > 0)) continue;
    sw += wi;
    sx += wi * x[i];
    sy += wi * y[i];
    ++n;
  }
  f.n = n;
  if (n < 2) return f;
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double wi = w.empty() ? 1.0 : w[i];
    if (!(wi > 0)) continue;
    sxx += wi * (x[i] - mx) * (x[i] - mx);
    sxy += wi * (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  if (n > 2) {
    double ss = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double wi = w.empty() ? 1.0 : w[i];
      if (!(wi > 0)) continue;
      const double r = y[i] - f.intercept - f.slope * x[i];
      ss += wi * r * r;
    }
    // Weighted residual variance per unit weight, scaled to the effective sample size.
    f.slope_se = std::sqrt(ss / sw * n / (n - 2.0) / sxx * sw / n);
  }
  return f;
}

SteadyStat steady_average(const std::vector<double>& t, const std::vector<double>& x, double t_start, int batches) {
  SteadyStat s;
  std::vector<double> v;
  for (std::size_t i = 0; i < t.size() && i < x.size(); ++i)
    if (t[i] >= t_start && std::isfinite(x[i])) {
      if (v.empty()) s.t_start = t[i];
      s.t_end = t[i];
      v.push_back(x[i]);
    }
  s.samples = static_cast<long>(v.size());
  if (v.empty()) return s;
  double m = 0;
  for (double a : v) m += a;
  m /= v.size();
  s.mean = m;
  double var = 0;
  for (double a : v) var += (a - m) * (a - m);
  s.stddev = v.size() > 1 ? std::sqrt(var / (v.size() - 1)) : kNaN;
  const int nb = std::min<int>(batches, static_cast<int>(v.size()) / 2);
  if (nb < 2) return s;
  const std::size_t per = v.size() / nb;  // the leftover samples at the start are dropped
  const std::size_t off = v.size() - per * nb;
  std::vector<double> bm(nb, 0.0);
  for (int b = 0; b < nb; ++b) {
    for (std::size_t k = 0; k < per; ++k) bm[b] += v[off + b * per + k];
    bm[b] /= per;
  }
  double mb = 0;
  for (double a : bm) mb += a;
  mb /= nb;
  double vb = 0;
  for (double a : bm) vb += (a - mb) * (a - mb);
  s.se = std::sqrt(vb / (nb - 1) / nb);
  return s;
}

double sphere_slab_volume(double c, double r, double a, double b) {
  // Volume of the sphere below height h (relative to its centre): cap integral.
  auto below = [r](double h) {
    if (h <= -r) return 0.0;
    if (h >= r) return 4.0 / 3.0 * M_PI * r * r * r;
    const double u = h + r;  // height of the cap from the bottom
    return M_PI * u * u * (3.0 * r - u) / 3.0;
  };
  if (b <= a) return 0.0;
  return below(b - c) - below(a - c);
}

ContactGraph contact_graph(const Engine& e) {
  const std::size_t n = e.size();
  ContactGraph g;
  g.partners.assign(n, {});
  g.wall_contacts.assign(n, 0);
  std::vector<std::int32_t> body(n);
  for (std::size_t i = 0; i < n; ++i) body[i] = e.motion(static_cast<int>(i)) == Motion::Free ? -1 : -2;
  NeighbourList nl;
  nl.build(e.domain(), e.positions(), e.radii(), body, 0.0);
  const auto& x = e.positions();
  const auto& r = e.radii();
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const std::uint32_t i = nl.pi[k], j = nl.pj[k];
    const Vec3 d = e.separation(x[i], x[j]);
    const double rs = r[i] + r[j];
    if (dot(d, d) < rs * rs) {
      g.partners[i].push_back(j);
      g.partners[j].push_back(i);
    }
  }
  for (std::size_t w = 0; w < e.walls().size(); ++w)
    for (std::size_t i = 0; i < n; ++i)
      if (e.wall_history(static_cast<int>(w), static_cast<int>(i)).flags & ContactHistory::kTouching)
        ++g.wall_contacts[i];
  return g;
}

std::vector<std::uint8_t> find_rattlers(const Engine& e, const ContactGraph& g) {
  const std::size_t n = e.size();
  std::vector<std::uint8_t> rat(n, 0);
  std::vector<int> deg(n);
  for (std::size_t i = 0; i < n; ++i) deg[i] = g.degree(i);
  std::vector<std::uint32_t> stack;
  for (std::size_t i = 0; i < n; ++i)
    if (e.motion(static_cast<int>(i)) == Motion::Free && deg[i] < 2) {
      rat[i] = 1;
      stack.push_back(static_cast<std::uint32_t>(i));
    }
  while (!stack.empty()) {  // each removal lowers its neighbours' degree
    const std::uint32_t i = stack.back();
    stack.pop_back();
    for (std::uint32_t j : g.partners[i]) {
      if (rat[j]) continue;
      if (--deg[j] < 2 && e.motion(static_cast<int>(j)) == Motion::Free) {
        rat[j] = 1;
        stack.push_back(j);
      }
    }
  }
  return rat;
}

Coordination coordination(const ContactGraph& g, const std::vector<std::uint8_t>& rat,
                          const std::vector<std::uint8_t>& sel) {
  Coordination c;
  double sum = 0, sum_nr = 0;
  long n = 0, n_nr = 0;
  for (std::size_t i = 0; i < sel.size(); ++i) {
    if (!sel[i]) continue;
    ++n;
    sum += g.degree(i);
    if (rat[i]) continue;
    ++n_nr;
    int d = g.wall_contacts[i];
    for (std::uint32_t j : g.partners[i]) d += rat[j] ? 0 : 1;
    sum_nr += d;
  }
  c.count = n;
  if (n > 0) {
    c.z = sum / n;
    c.rattler_fraction = 1.0 - static_cast<double>(n_nr) / n;
  }
  if (n_nr > 0) c.z_nonrattler = sum_nr / n_nr;
  return c;
}

int Profile::bin_of(double s) const {
  const int b = static_cast<int>(std::floor((s - lo) / width));
  return b >= 0 && b < static_cast<int>(count.size()) ? b : -1;
}

Vec3 Profile::at(double s) const {
  const int nb = static_cast<int>(count.size());
  // Nearest usable bin centres below and above s.
  int below = -1, above = -1;
  for (int b = 0; b < nb; ++b) {
    if (count[b] < 2) continue;
    if (centre(b) <= s) below = b;
    if (centre(b) >= s && above < 0) above = b;
  }
  if (below < 0 && above < 0) return {};
  if (below < 0) return mean_v[above];
  if (above < 0 || above == below) return mean_v[below];
  const double a = (s - centre(below)) / (centre(above) - centre(below));
  return (1.0 - a) * mean_v[below] + a * mean_v[above];
}

Profile velocity_profile(const Engine& e, const std::vector<std::uint8_t>& sel, int axis, double lo, double hi,
                         double width) {
  Profile p;
  p.axis = axis;
  p.lo = lo;
  const int nb = std::max(1, static_cast<int>(std::round((hi - lo) / width)));
  p.width = (hi - lo) / nb;
  p.count.assign(nb, 0.0);
  p.mean_v.assign(nb, Vec3{});
  const auto& x = e.positions();
  const auto& v = e.velocities();
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!sel[i]) continue;
    const int b = p.bin_of(x[i][axis]);
    if (b < 0) continue;
    p.count[b] += 1;
    p.mean_v[b] += v[i];
  }
  for (int b = 0; b < nb; ++b)
    if (p.count[b] > 0) p.mean_v[b] *= 1.0 / p.count[b];
  return p;
}

double granular_temperature(const Engine& e, const std::vector<std::uint8_t>& sel, const Profile& p) {
  const auto& x = e.positions();
  const auto& v = e.velocities();
  double s = 0, w = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!sel[i]) continue;
    const int b = p.bin_of(x[i][p.axis]);
    if (b < 0 || p.count[b] < 2) continue;
    const Vec3 dv = v[i] - p.at(x[i][p.axis]);
    const double nb = p.count[b];
    s += dot(dv, dv) * nb / (nb - 1.0);
    w += 1;
  }
  return w > 0 ? s / (3.0 * w) : kNaN;
}

SlabStress slab_stress(const Engine& e, const ContactGraph& g, const std::vector<std::uint8_t>& sel,
                       const Profile& p, double a, double b, double area) {
  SlabStress st;
  if (!(b > a)) return st;
  const auto& x = e.positions();
  double syy = 0, sxy = 0;
  for (std::size_t i = 0; i < g.partners.size(); ++i)
    for (std::uint32_t j : g.partners[i]) {
      if (j <= i) continue;
      const double lo = std::min(x[i].y, x[j].y), hi = std::max(x[i].y, x[j].y);
      const double w = std::min(hi, b) - std::max(lo, a);
      if (!(w > 0)) continue;
      const auto h = e.pair_history(static_cast<int>(i), static_cast<int>(j));
      if (!h) continue;
      if (!(h->flags & ContactHistory::kTouching)) continue;
      const Vec3 f_on_i = e.pair_force(static_cast<int>(i), static_cast<int>(j));  // i < j
      const Vec3 f_low = x[i].y <= x[j].y ? f_on_i : -f_on_i;
      syy += -f_low.y * w;
      sxy += f_low.x * w;
    }
  double ky = 0, kxy = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!sel[i] || x[i].y < a || x[i].y > b) continue;
    const Vec3 dv = e.velocities()[i] - p.at(x[i].y);
    ky += e.masses()[i] * dv.y * dv.y;
    kxy += -e.masses()[i] * dv.x * dv.y;
  }
  const double V = area * (b - a);
  st.sigma_yy_kinetic = ky / V;
  st.tau_xy_kinetic = kxy / V;
  st.sigma_yy = syy / V + st.sigma_yy_kinetic;
  st.tau_xy = sxy / V + st.tau_xy_kinetic;
  return st;
}

}  // namespace segflow::dem::scenes
