// The baffle and the layer flow it implies: see baffle_kinematics.hpp.
#include "continuum/baffle_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/segment_scan.hpp"

namespace segflow {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kCutSamples = 400;  // as the DEM scene's cut (dem/scenes/tumbler/phase.cpp)
}  // namespace

BaffleKinematics::BaffleKinematics(const StreamtubeGrid& grid, const BaffleSpec& spec) : g_(grid), spec_(spec) {
  const DrumSection& sec = g_.section();
  if (!(spec_.length > 0.0 && spec_.length <= sec.R))
    throw std::invalid_argument("baffle: length must lie in (0, R]");
  if (!(spec_.omega > 0.0)) throw std::invalid_argument("baffle: omega must be > 0");
  k_psi_ = 0.5 * g_.omega() * sec.L;
  // Vertex values of the dimensionless stream function s (psi = k_psi s per unit L) on every
  // column face, exactly as the grid builds its fluxes (streamtube_grid.cpp), so that the
  // unperturbed differences are the grid's own fluxes bit for bit.
  const std::size_t nx = g_.cells_along(), nb = g_.bands(), M = g_.cells_across(), r = nb / M;
  const auto& s_f = g_.streamlines_s();
  psi0_.resize(nx + 1);
  y0_.resize(nx + 1);
  for (std::size_t i = 0; i <= nx; ++i) {
    const std::size_t q = i <= nb ? nb - i : i - nb;
    const std::size_t m = (nb - q + r - 1) / r;
    const double xq = static_cast<double>(q) / static_cast<double>(nb);
    const double sb = q % r == 0 ? s_f[M - q / r] : g_.exchange().s_bottom(xq);
    const double xi = g_.xi_faces()[i];
    psi0_[i].resize(m + 1);
    y0_[i].resize(m + 1);
    for (std::size_t t = 0; t < m; ++t) {
      psi0_[i][t] = s_f[t];
      y0_[i][t] = t == 0 ? 0.0 : g_.streamline_y(xi, t);
    }
    psi0_[i][m] = sb;
    y0_[i][m] = -g_.delta(xi);
  }
}

double BaffleKinematics::period() const { return 2.0 * M_PI / spec_.omega; }

double baffle_angle(const BaffleSpec& s, double t) {
  const double b = std::fmod(s.angle0 + s.omega * t, 2.0 * M_PI);
  return b < 0.0 ? b + 2.0 * M_PI : b;
}

PlatePoint baffle_point(const DrumSection& sec, const BaffleSpec& s, double beta, double r) {
  const double phi = 1.5 * M_PI + s.theta - beta;
  return {r * std::cos(phi), sec.h + r * std::sin(phi)};
}

double BaffleKinematics::angle(double t) const { return baffle_angle(spec_, t); }

BaffleKinematics::Point BaffleKinematics::root(double beta) const {
  return baffle_point(g_.section(), spec_, beta, g_.section().R);
}

BaffleKinematics::Point BaffleKinematics::tip(double beta) const {
  return baffle_point(g_.section(), spec_, beta, g_.section().R - spec_.length);
}

double BaffleKinematics::plate_y(double beta, double x) const {
  const double phi = 1.5 * M_PI + spec_.theta - beta, c = std::cos(phi), R = g_.section().R;
  if (std::abs(c) < 1e-12) return kNaN;
  const double r = x / c;
  if (r < R - spec_.length || r > R) return kNaN;
  return g_.section().h + r * std::sin(phi);
}

double BaffleKinematics::inside_y(double beta, double x) const {
  const double y = plate_y(beta, x), xi = x / g_.section().L;
  if (!std::isfinite(y) || !(std::abs(xi) < 1.0)) return kNaN;
  return (y < 0.0 && y > -g_.delta(xi)) ? y : kNaN;
}

double BaffleKinematics::flowing_depth(double beta, double x) const {
  const double y = inside_y(beta, x);
  return std::isfinite(y) ? -y : g_.delta(x / g_.section().L);
}

BaffleCut BaffleKinematics::cut_of(const Point& root, const Point& tip) const {
  BaffleCut c;
  const double L = g_.section().L;
  bool above = false, below = false;
  const SegmentBandScan in = scan_segment(root.x, root.y, tip.x, tip.y, kCutSamples, [&](double x, double y) {
    if (!(std::abs(x) < L)) return false;
    const double dl = g_.delta(x / L);
    if (y >= 0.0) above = true;
    if (y <= -dl) below = true;
    return y < 0.0 && y > -dl;
  });
  if (in.n == 0) return c;
  c.x_from = in.x_from;
  c.x_to = in.x_to;
  c.depth_fraction = std::min(1.0, (in.y_hi - in.y_lo) / g_.delta(in.x_sum / in.n / L));
  c.full = above && below;
  return c;
}

bool BaffleKinematics::flow_at(double t, LayerFlow& out) const {
  // Numerical kernel: plate depth per face and column, vertex stream function, face fluxes.
  const double beta = angle(t), L = g_.section().L;
  const std::size_t nx = g_.cells_along();
  const auto& xf = g_.xi_faces();
  const auto& xc = g_.xi_centres();
  std::vector<double> yp(nx + 1), ypc(nx), wf(nx + 1), wc(nx);
  bool any = false;
  for (std::size_t i = 0; i <= nx; ++i) any |= std::isfinite(yp[i] = inside_y(beta, xf[i] * L));
  for (std::size_t i = 0; i < nx; ++i) any |= std::isfinite(ypc[i] = inside_y(beta, xc[i] * L));
  if (!any) return false;
  // Sub-column extent of the plate: where its tip ends inside the layer, or it grazes the surface,
  // its effect at a face or centre is weighted by how far it reaches past that point (up to one
  // column width) and how far below the surface it lies (up to one streamtube's thickness), so the
  // flow is continuous in time as the plate cuts in and out (a jump costs CVODE a restart).
  const Point tp = tip(beta);
  const double dx = L * g_.xi_widths()[0];
  const bool tip_in = std::abs(tp.x) < L && tp.y < 0.0 && tp.y > -g_.delta(tp.x / L);
  auto weight = [&](double x, double y) {
    const double reach = tip_in ? std::clamp(std::abs(x - tp.x) / dx, 0.0, 1.0) : 1.0;
    const double below = std::clamp(-y / (g_.delta(x / L) / static_cast<double>(g_.cells_across())), 0.0, 1.0);
    return reach * below;
  };
  for (std::size_t i = 0; i <= nx; ++i) wf[i] = std::isfinite(yp[i]) ? weight(xf[i] * L, yp[i]) : 0.0;
  for (std::size_t i = 0; i < nx; ++i) wc[i] = std::isfinite(ypc[i]) ? weight(xc[i] * L, ypc[i]) : 0.0;
  // Vertex values: above the plate the uniform-shear profile between the plate and the
  // surface, below it the bottom value (the rigid pocket moves with the bed).
  std::vector<std::vector<double>> s = psi0_;
  for (std::size_t i = 0; i <= nx; ++i) {
    if (!std::isfinite(yp[i])) continue;
    const std::size_t m = s[i].size() - 1;
    const double sb = s[i][m], y_p = yp[i], w = wf[i];
    for (std::size_t v = 1; v < m; ++v) {
      const double y = y0_[i][v], e = (y - y_p) / y_p;
      s[i][v] += w * ((y <= y_p ? sb : sb * (1.0 - e * e)) - s[i][v]);
    }
  }
  out.U.clear();
  out.U.reserve(g_.face_flux().size());
  for (std::size_t i = 1; i < nx; ++i)
    for (std::size_t v = 0; v + 1 < s[i].size(); ++v) out.U.push_back(k_psi_ * (s[i][v + 1] - s[i][v]));
  out.G.assign(g_.faces_across(), 0.0);
  out.shear.assign(g_.faces_across(), 1.0);
  const auto& ncol = g_.cells_per_column();
  for (std::size_t i = 0; i < nx; ++i) {
    const std::size_t n = ncol[i];
    for (std::size_t j = 1; j < n; ++j) {
      const std::size_t v = n - j;  // the streamline under cell j
      const double a = s[i][std::min(v, s[i].size() - 1)], b = s[i + 1][std::min(v, s[i + 1].size() - 1)];
      out.G[g_.vface(i, j)] = k_psi_ * (b - a);  // up through the face (from cell j - 1 into cell j)
    }
    if (!std::isfinite(ypc[i])) continue;
    // gamma_dot (delta / y_p)^2 above the plate; a flowing depth below one tube's thickness
    // (the plate grazing the surface) is counted as one tube, so the rate stays finite.
    const double dl = g_.delta(xc[i]), y_p = ypc[i];
    const double depth = std::max(-y_p, dl / static_cast<double>(g_.cells_across()));
    for (std::size_t j = 1; j < n; ++j) {
      const double yf = g_.streamline_y(xc[i], n - j);
      const double full = yf <= y_p ? 0.0 : (dl / depth) * (dl / depth);
      out.shear[g_.vface(i, j)] = 1.0 + wc[i] * (full - 1.0);
    }
  }
  return true;
}

}  // namespace segflow
