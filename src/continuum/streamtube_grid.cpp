// Streamtube grid and bed kinematics of the tumbler: see streamtube_grid.hpp.
#include "continuum/streamtube_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace segflow {
namespace {
constexpr std::size_t kRadiusTable = 4097;
}  // namespace

StreamtubeGrid::StreamtubeGrid(const DrumSection& sec, double delta0, double omega, std::size_t cells_along,
                               std::size_t cells_across, LayerExchange::Kind exchange)
    : sec_(sec), delta0_(delta0), omega_(omega), nx_(cells_along), ny_(cells_across), nb_(cells_along / 2) {
  if (ny_ < 1 || nx_ % (2 * ny_) != 0)
    throw std::invalid_argument("streamtube grid: cells_along (" + std::to_string(nx_) + ") must be a multiple of 2 x cells_across (" +
                                std::to_string(ny_) + ")");
  if (!(delta0_ > 0.0) || !(omega_ > 0.0)) throw std::invalid_argument("streamtube grid: delta0 and omega must be > 0");
  if (exchange != LayerExchange::ThinLayer) {
    ex_ = LayerExchange(exchange, delta0_ / sec_.L, sec_.h / sec_.L);
    // Tube 0 must meet the bottom inside the last column: s_1 = s_b(1 - 1/M) > 0.
    if (!(ex_.xi_clipped() > 1.0 - 1.0 / static_cast<double>(ny_)))
      throw std::invalid_argument("mass-consistent layer exchange: the layer leaves the drum at |xi| = " +
                                  std::to_string(ex_.xi_clipped()) + ", inside the last streamtube (fewer cells_across, "
                                  "a thinner layer or the thin-layer exchange)");
  }
  build_layer();
  build_bands();
}

void StreamtubeGrid::build_bands() {
  // Bed bands: outflow flux Q, true arc time tau at the face centre.
  Q_.resize(nb_);
  tau_.resize(nb_);
  r_face_.resize(nb_ + 1);
  phi_face_.resize(nb_ + 1);
  for (std::size_t k = 0; k < nb_; ++k) {
    Q_[k] = Vb_[inflow_column(k)];
    if (!(Q_[k] > 0.0) || Q_[k] != -Vb_[outflow_column(k)])
      throw std::logic_error("tumbler: bottom fluxes are not mirror-symmetric");
    tau_[k] = 2.0 * half_angle(xi_c_[outflow_column(k)]) / omega_;
  }
  for (std::size_t k = 0; k <= nb_; ++k) {
    r_face_[k] = interface_radius(xi_f_[nb_ + k]);
    phi_face_[k] = half_angle(xi_f_[nb_ + k]);
  }
  tab_xi_.resize(kRadiusTable);
  tab_r_.resize(kRadiusTable);
  tab_rmax_.resize(kRadiusTable);
  for (std::size_t m = 0; m < kRadiusTable; ++m) {
    tab_xi_[m] = static_cast<double>(m) / static_cast<double>(kRadiusTable - 1);
    tab_r_[m] = interface_radius(tab_xi_[m]);
    tab_rmax_[m] = m == 0 ? tab_r_[m] : std::max(tab_rmax_[m - 1], tab_r_[m]);
  }
}

double StreamtubeGrid::delta(double xi) const {
  const double w = std::sqrt(std::max(0.0, 1.0 - xi * xi));
  // Where balanced-depth is capped it is the ellipse, computed as below (mass-consistent bit for bit).
  if (ex_.kind() == LayerExchange::BalancedDepth && w > ex_.w_cap()) return sec_.L * ex_.depth(xi);
  return delta0_ * w;
}

double StreamtubeGrid::stream_s(double xi, double y) const {
  if (!ex_.thin()) {
    const double dl = delta(xi), u = dl > 0.0 ? (y + dl) / dl : 1.0;
    return ex_.s_bottom(xi) * (1.0 - u * u);
  }
  const double u = (y + delta(xi)) / delta0_;
  return (1.0 - xi * xi) - u * u;
}

double StreamtubeGrid::streamline_y(double xi, std::size_t t) const {
  // 1 - xi^2 - s_t = u_t^2 - xi^2, factored so that it is exactly 0 where the streamline meets
  // the bottom at a column face.
  const double u = u_f_[t], a = std::abs(xi);
  if (!ex_.thin()) {
    // y + delta = delta sqrt(1 - s_t / s_b(xi)); exactly 0 at the face |xi| = u_t, where s_b = s_t.
    if (t == 0) return 0.0;
    const double sb = ex_.s_bottom(a), dl = delta(xi);
    return sb > s_f_[t] ? -dl + dl * std::sqrt(1.0 - s_f_[t] / sb) : -dl;
  }
  return -delta(xi) + delta0_ * std::sqrt(std::max(0.0, (u - a) * (u + a)));
}



double StreamtubeGrid::interface_radius(double xi) const { return std::hypot(sec_.L * xi, delta(xi) + sec_.h); }

double StreamtubeGrid::half_angle(double xi) const { return std::atan2(sec_.L * xi, delta(xi) + sec_.h); }

double StreamtubeGrid::core_radius() const {
  const double d0 = delta(0.0);  // delta0 but for balanced-depth
  return sec_.h + d0 < 0.0 ? -(sec_.h + d0) : 0.0;
}

double StreamtubeGrid::orbit_radius(double x, double y) const {
  if (std::abs(x) < sec_.L) {
    const double xi = x / sec_.L, dl = delta(xi);
    if (y <= 0.0 && y >= -dl && dl > 0.0) {
      // The streamline psi = const through (xi, eta) leaves the layer at xi_e with
      // 1 - xi_e^2 = (1 - xi^2)(1 - (1 + eta)^2).
      const double eta = y / dl;
      if (!ex_.thin()) return interface_radius(ex_.xi_of(ex_.s_bottom(xi) * (1.0 - (1.0 + eta) * (1.0 + eta))));
      const double xe = std::sqrt(std::max(0.0, 1.0 - (1.0 - xi * xi) * (1.0 - (1.0 + eta) * (1.0 + eta))));
      return interface_radius(xe);
    }
  }
  return std::hypot(x, y - sec_.h);
}

StreamtubeGrid::Source StreamtubeGrid::locate(double x, double y) const {
  Source src;
  if (std::abs(x) < sec_.L) {
    const double xi = x / sec_.L, dl = delta(xi);
    if (y >= -dl && dl > 0.0) {
      const auto i = static_cast<std::size_t>(std::clamp((xi + 1.0) * static_cast<double>(nb_), 0.0, static_cast<double>(nx_ - 1)));
      // s_t = 1 - (1 - t/M)^2 inverts to t = M (1 - sqrt(1 - s)).
      const double s = std::clamp(stream_s(xi, y), 0.0, s_f_[ny_]);  // s_f_[M] = s_b(0): 1 for the thin layer
      const double tf = static_cast<double>(ny_) * (1.0 - (ex_.thin() ? std::sqrt(1.0 - s) : ex_.xi_of(s)));
      const auto t = std::min(ncol_[i] - 1, static_cast<std::size_t>(std::max(0.0, tf)));
      src.kind = Source::Layer;
      src.cell = cell(i, ncol_[i] - 1 - t);
      return src;
    }
  }
  const double r = std::hypot(x, y - sec_.h);
  if (r < core_radius()) {
    src.kind = Source::Core;
    return src;
  }
  // Exit point of this circle: first xi_e in [0, 1] with interface_radius(xi_e) = r.
  const auto it = std::lower_bound(tab_rmax_.begin(), tab_rmax_.end(), r);
  double xe = 1.0;
  if (it == tab_rmax_.begin()) {
    xe = 0.0;
  } else if (it != tab_rmax_.end()) {
    const std::size_t m = static_cast<std::size_t>(it - tab_rmax_.begin());
    const double r0 = tab_r_[m - 1], r1 = tab_r_[m];
    const double frac = r1 > r0 ? std::clamp((r - r0) / (r1 - r0), 0.0, 1.0) : 1.0;
    xe = tab_xi_[m - 1] + frac * (tab_xi_[m] - tab_xi_[m - 1]);
  }
  const std::size_t k = std::min(nb_ - 1, static_cast<std::size_t>(xe * static_cast<double>(nb_)));
  const double ph = half_angle(xe), beta = std::atan2(x, sec_.h - y);
  // The bed turns from beta = +phi (exit) through the bottom to beta = -phi (re-entry).
  const double u = ph > 0.0 ? std::clamp((ph - beta) / (2.0 * ph), 0.0, 1.0) : 0.5;
  src.kind = Source::Bed;
  src.cell = k;
  src.s = u * tau_[k];
  return src;
}

void StreamtubeGrid::build_layer() {
  layer_columns();
  layer_areas();
  layer_faces();
  layer_conductances();
}

// Column faces and centres, the streamlines, and the cells per column with their offsets.
void StreamtubeGrid::layer_columns() {
  const std::size_t M = ny_;
  xi_f_.resize(nx_ + 1);
  for (std::size_t i = 0; i <= nx_; ++i) xi_f_[i] = (static_cast<double>(i) - static_cast<double>(nb_)) / static_cast<double>(nb_);
  xi_c_.resize(nx_);
  dxi_.resize(nx_);
  for (std::size_t i = 0; i < nx_; ++i) {
    xi_c_[i] = 0.5 * (xi_f_[i] + xi_f_[i + 1]);
    dxi_[i] = xi_f_[i + 1] - xi_f_[i];
  }
  // u_t = (M - t)/M as one correctly rounded division, so that it equals the column face
  // (i - nb)/nb = r (M - t)/(r M) where streamline t meets the bottom, to the last bit.
  s_f_.resize(M + 1);
  u_f_.resize(M + 1);
  for (std::size_t t = 0; t <= M; ++t) {
    u_f_[t] = static_cast<double>(M - t) / static_cast<double>(M);
    s_f_[t] = ex_.thin() ? 1.0 - u_f_[t] * u_f_[t] : ex_.s_bottom(u_f_[t]);
  }
  ncol_.resize(nx_);
  off_.resize(nx_ + 1);
  off_[0] = 0;
  for (std::size_t i = 0; i < nx_; ++i) {
    ncol_[i] = std::max(tubes_at_face(i), tubes_at_face(i + 1));  // the inner face has the most
    off_[i + 1] = off_[i] + ncol_[i];
  }
  n_layer_ = off_[nx_];
}

// Column face i at |xi| = q / nb: the layer bottom there is s_b = 1 - xi^2, which is exactly
// s_{M - q/r} when the face is a crossing.
double StreamtubeGrid::face_bottom(std::size_t i) const {
  const std::size_t M = ny_, r = nb_ / M;
  const std::size_t q = face_offset(i);
  if (q % r == 0) return s_f_[M - q / r];
  const double x = static_cast<double>(q) / static_cast<double>(nb_);
  return ex_.thin() ? 1.0 - x * x : ex_.s_bottom(x);
}

// Exact areas: the region between two streamlines is the difference of two clipped
// semicircle integrals, delta0 L int sqrt(max(0, a^2 - xi^2)) dxi with a^2 = 1 - s.
void StreamtubeGrid::layer_areas() {
  auto clipped = [](double lo, double hi, double a) {
    if (!(a > 0.0)) return 0.0;
    const double a2 = a * a;
    lo = std::max(lo, -a);
    hi = std::min(hi, a);
    if (!(hi > lo)) return 0.0;
    auto F = [&](double x) {
      return 0.5 * (x * std::sqrt(std::max(0.0, (a - x) * (a + x))) + a2 * std::asin(std::clamp(x / a, -1.0, 1.0)));
    };
    return F(hi) - F(lo);
  };
  cell_measure_.resize(n_layer_);
  for (std::size_t i = 0; i < nx_; ++i)
    for (std::size_t j = 0; j < ncol_[i]; ++j) {
      const std::size_t t = tube(i, j);
      cell_measure_[cell(i, j)] =
          ex_.thin() ? delta0_ * (clipped(xi_f_[i], xi_f_[i + 1], u_f_[t]) - clipped(xi_f_[i], xi_f_[i + 1], u_f_[t + 1]))
                     : cell_area_numeric(xi_f_[i], xi_f_[i + 1], t);
      if (!(cell_measure_[cell(i, j)] > 0.0)) throw std::logic_error("tumbler: empty streamtube cell");
    }
}

// Column faces: psi flux of tube t through face i is (omega L / 2) (min(s_{t+1}, s_b) - s_t);
// the bottom of column i: psi flux up into the cut cell, (omega L / 2) (s_b(xi_{i+1}) - s_b(xi_i)).
void StreamtubeGrid::layer_faces() {
  U_.clear();
  xf_up_.clear();
  left_face_.assign(n_layer_, kNone);
  right_face_.assign(n_layer_, kNone);
  up_cell_.assign(n_layer_, kNone);
  dn_cell_.assign(n_layer_, kNone);
  const double k_psi = 0.5 * omega_ * sec_.L;
  for (std::size_t i = 1; i < nx_; ++i) {
    const std::size_t m = tubes_at_face(i);
    if (m > std::min(ncol_[i - 1], ncol_[i])) throw std::logic_error("tumbler: streamtube face without two cells");
    const double sb = face_bottom(i);
    for (std::size_t t = 0; t < m; ++t) {
      const std::size_t up = cell(i - 1, ncol_[i - 1] - 1 - t), dn = cell(i, ncol_[i] - 1 - t);
      const std::size_t f = U_.size();
      U_.push_back(k_psi * (std::min(s_f_[t + 1], sb) - s_f_[t]));
      xf_up_.push_back(up);
      right_face_[up] = left_face_[dn] = f;
      dn_cell_[up] = dn;
      up_cell_[dn] = up;
    }
  }
  Vb_.resize(nx_);
  for (std::size_t i = 0; i < nx_; ++i) Vb_[i] = k_psi * (face_bottom(i + 1) - face_bottom(i));
}

// Diffusion across face j of column i: D int dxi / dy(xi), dy the distance between the
// centres of the two cells at the same xi (Gauss-Legendre, 4 points).
void StreamtubeGrid::layer_conductances() {
  static const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  static const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  K_face_.assign(n_layer_ + nx_, 0.0);
  for (std::size_t i = 0; i < nx_; ++i)
    for (std::size_t j = 1; j < ncol_[i]; ++j) {
      const std::size_t t_above = tube(i, j), t_below = tube(i, j - 1) + 1;
      double K = 0.0;
      for (int g = 0; g < 4; ++g) {
        const double xi = xi_c_[i] + 0.5 * dxi_[i] * gx[g];
        const double dy = 0.5 * (streamline_y(xi, t_above) - streamline_y(xi, t_below));
        K += 0.5 * dxi_[i] * gw[g] / dy;
      }
      K_face_[vface(i, j)] = K;
    }
}

}  // namespace segflow

namespace segflow {

double StreamtubeGrid::cell_area_numeric(double xi0, double xi1, std::size_t t) const {
  // integral over [xi0, xi1] of y_t - y_{t+1} (area / L). The integrand has sqrt end points where
  // a streamline meets the bottom (column faces) and at the chord ends; xi = xi0 + (xi1 - xi0)
  // (3v^2 - 2v^3) makes it smooth in v, then 8 x 8-point Gauss-Legendre.
  static const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                               0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                               0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  constexpr int parts = 8;
  double sum = 0.0;
  for (int p = 0; p < parts; ++p)
    for (int g = 0; g < 8; ++g) {
      const double v = (p + 0.5 * (1.0 + gx[g])) / parts, dv = 0.5 * gw[g] / parts;
      const double xi = xi0 + (xi1 - xi0) * v * v * (3.0 - 2.0 * v);
      const double dxi = (xi1 - xi0) * 6.0 * v * (1.0 - v) * dv;
      sum += (streamline_y(xi, t) - streamline_y(xi, t + 1)) * dxi;
    }
  return sum;
}

}  // namespace segflow
