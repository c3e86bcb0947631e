// Rotating tumbler, rolling regime (src/physics.md §2.2). Scheme and bed model: see tumbler.hpp.
#include "continuum/tumbler.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "continuum/face_flux.hpp"
#include "continuum/regime_checks.hpp"
#include "core/case.hpp"
#include "io/hdf5_file.hpp"
#include "io/png_image.hpp"
#include "io/xdmf_writer.hpp"

namespace segflow {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kSubsamples = 16;      // IS quadrature points per box side
constexpr int kCellSubsamples = 8;   // per layer cell side, for initial cell averages
constexpr std::size_t kBandSamples = 257;  // initial bed along a band
constexpr std::size_t kRadiusTable = 4097;

void declare_tumbler_keys(Schema& s) {
  s.add(real_key("geometry.diameter", "m", 0.15, 0.0, 100.0, "drum diameter 2R (thesis: 15 cm, §3.3.1)", true));
  s.add(real_key("geometry.fill", "-", 0.5, 0.05, 0.95, "filled area fraction f = (Theta - sin Theta)/(2 pi) of the cross-section"));
  s.add_table_doc("flow", "Rotation and the flowing layer (Khakhar-McCarthy-Ottino thin layer).");
  s.add(real_key("flow.rpm", "1/min", 12.0, 0.0, 1000.0, "rotation rate (thesis: 3-18 RPM)", true));
  s.add(real_key("flow.dynamic_angle", "deg", 28.0, 0.0, 89.0, "dynamic angle of repose theta (g_n = g cos theta)", true));
  s.add(real_key("flow.static_angle", "deg", 24.0, 0.0, 89.0, "static angle of repose theta_s (Eq. 3-3)"));
  s.add(real_key("flow.shear_rate", "1/s", std::nullopt, 0.0, 1e5, "layer shear rate; unset: Eq. 3-3 from the angles", true));
  s.add(real_key("flow.M", "-", 1.36, 0.0, 100.0, "constant M of Eq. 3-3 (Chou & Lee)", true));
  s.add(real_key("flow.packing_fraction", "-", 0.55, 0.3, 0.74, "solid fraction for the lithostatic layer pressure"));
  s.add(int_key("numerics.cells_along", std::nullopt, 4, 100000,
                "layer columns along the surface (equal widths in xi = x/L); a multiple of 2 x cells_across, so that every "
                "streamtube meets the layer bottom at a column face; unset: 2 x cells_across (finer columns barely "
                "change the steady IS, validation/tumbler/NOTES.md)"));
  s.add(int_key("numerics.cells_across", 28, 2, 100000,
                "streamtubes across the layer (cells across it at xi = 0, of equal thickness there)"));
  s.add(int_key("numerics.history_per_revolution", 50, 4, 1000000,
                "largest step = one revolution / this; sets how finely the bed's delay history is sampled in time"));
  s.add_table_doc("output", "What is measured and written.");
  s.add(real_key("output.box_size", "m", 0.01, 0.0, 100.0, "side of the square IS boxes (tumbler_boxes.hpp)", true));
  s.add(string_key("initial.layout", std::string("horizontal"), {"horizontal", "radial", "halves"},
                   "shape of a segregated/inverted start: horizontal (species 1 above a line parallel to the surface), "
                   "radial (species 1 on the outer orbits, species 2 on the inner ones: a steady state of pure transport), "
                   "halves (species 1 upstream of a normal to the surface)"));
}

// Reconstruction slope in the layer: monotonized central (van Leer 1977), TVD and less diffusive
// than the van Leer slope of face_flux.hpp along the tubes and across them.
// van Albada (1982): smooth where the data are monotone, so the steady Newton solve does not
// meet the kinks of MC's min() (at MC's bound 2 fwd the upwind face state equals the downstream
// cell and a tube's last cell decouples: an exactly singular Jacobian).
inline double albada_slope(double back, double fwd) {
  const double p = back * fwd;
  return p > 0.0 ? p * (back + fwd) / (back * back + fwd * fwd) : 0.0;
}

// First-order donor-acceptor flux for w c (1-c): species 1 leaves the donor cell (below for
// w > 0) into what room the acceptor has. Monotone and bilinear, hence smooth: the low-order
// continuation of the steady solve uses it.
inline double donor_acceptor_flux(double cL, double cR, double w) {
  cL = clip01(cL);
  cR = clip01(cR);
  return w >= 0.0 ? w * cL * (1.0 - cR) : w * cR * (1.0 - cL);
}

inline double mc_slope(double back, double fwd) {
  if (back * fwd <= 0.0) return 0.0;
  const double m = std::min({2.0 * std::abs(back), 2.0 * std::abs(fwd), 0.5 * std::abs(back + fwd)});
  return back > 0.0 ? m : -m;
}

std::string fmt(double v, int prec = 3) {
  std::ostringstream os;
  os.precision(prec);
  os << v;
  return os.str();
}

}  // namespace

TumblerProblem::TumblerProblem(const ProblemInputs& in)
    : mix_(*in.mixture), closure_(in.closure), diffusion_(in.diffusion), warnings_(in.warnings) {
  const Case& c = *in.c;
  sec_ = DrumSection::from_fill(0.5 * c.real("geometry.diameter"), c.real("geometry.fill"));
  omega_ = 2.0 * M_PI * c.real("flow.rpm") / 60.0;
  theta_ = c.real("flow.dynamic_angle") * kDeg;
  theta_s_ = c.real("flow.static_angle") * kDeg;
  phi_pack_ = c.real("flow.packing_fraction");
  d_ = mix_.d_mean(mix_.c0);
  rho_ = mix_.rho_mean(mix_.c0);
  const double g = mix_.g, g_n = g * std::cos(theta_);
  gdot_given_ = c.given("flow.shear_rate");
  if (gdot_given_) {
    gdot_ = c.real("flow.shear_rate");
  } else {
    if (!(theta_ > theta_s_))
      c.fail("flow.dynamic_angle", "Eq. 3-3 needs the dynamic angle above flow.static_angle (" + fmt(theta_s_ / kDeg) +
                                       " deg); or give flow.shear_rate (1/s)");
    gdot_ = c.real("flow.M") * std::sqrt(g * std::sin(theta_ - theta_s_) / (d_ * std::cos(theta_s_)));  // Eq. 3-3
  }
  delta0_ = sec_.L * std::sqrt(omega_ / gdot_);
  const double depth = sec_.R - sec_.h;  // deepest point of the fill below the surface
  if (!(delta0_ < depth))
    c.fail(c.given("flow.shear_rate") ? "flow.shear_rate" : "flow.rpm",
           "the flowing layer (delta0 = L sqrt(omega/gamma_dot) = " + fmt(delta0_) + " m) would be deeper than the fill (" +
               fmt(depth) + " m): lower the rotation rate, raise the shear rate or the fill");

  const long ny = c.integer("numerics.cells_across");
  const long nx = c.given("numerics.cells_along") ? c.integer("numerics.cells_along") : 2 * ny;
  if (nx % (2 * ny) != 0)
    c.fail("numerics.cells_along",
           "must be a multiple of 2 x numerics.cells_across = " + std::to_string(2 * ny) +
               " (every streamtube must meet the layer bottom at a column face), got " + std::to_string(nx));
  nx_ = static_cast<std::size_t>(nx);
  ny_ = static_cast<std::size_t>(ny);
  nb_ = nx_ / 2;
  max_step_ = (2.0 * M_PI / omega_) / static_cast<double>(c.integer("numerics.history_per_revolution"));
  initial_state_ = c.str("initial.state");
  layout_ = c.str("initial.layout");
  build_grid();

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

  // Closure and diffusion on the faces across the layer; lithostatic P(y) and local I(y) (§2.2),
  // evaluated where the face crosses the column centre.
  face_state_.resize(n_layer_ + nx_);
  w_face_.assign(face_state_.size(), 0.0);
  D_face_.assign(face_state_.size(), 0.0);
  std::set<std::string> validity;
  I_min_ = INFINITY;
  I_max_ = -INFINITY;
  for (std::size_t i = 0; i < nx_; ++i)
    for (std::size_t j = 0; j <= ncol_[i]; ++j) {
      FlowState& s = face_state_[vface(i, j)];
      const double depth_y = j == 0 ? delta(xi_c_[i]) : -streamline_y(xi_c_[i], ncol_[i] - j);
      s.c = mix_.c0;
      s.shear_rate = gdot_;
      s.pressure = phi_pack_ * rho_ * g_n * std::max(depth_y, 0.5 * d_);
      s.inertia = gdot_ * d_ * std::sqrt(rho_ / s.pressure);
      s.g_n = g_n;
      s.tan_theta = std::tan(theta_);
      if (j == 0 || j == ncol_[i]) continue;  // no segregation or diffusion through the surface or the layer bottom
      w_face_[vface(i, j)] = closure_->w_s(s);
      D_face_[vface(i, j)] = diffusion_->D(s);
      for (auto& w : closure_->validity_warnings(s)) validity.insert(w);
      I_min_ = std::min(I_min_, s.inertia);
      I_max_ = std::max(I_max_, s.inertia);
    }
  warnings_.insert(warnings_.end(), validity.begin(), validity.end());
  if (auto w = free_fall_warning(w_face_, g_n, mix_.d_large(), closure_->terms()); !w.empty())
    warnings_.push_back(w + "; here it is " + fmt(max_abs(w_face_) / (gdot_ * delta0_)) +
                        " x the layer's surface speed gamma_dot delta0");
  c_dep_closure_ = closure_->depends_on_c();
  c_dep_diffusion_ = diffusion_->depends_on_c();
  {
    const std::size_t mid = vface(nb_, ncol_[nb_] / 2);
    const double w = w_face_[mid], D = D_face_[mid];
    Pe_ = D > 0 ? w * delta0_ / D : INFINITY;
    if (w == 0.0 && D == 0.0) warnings_.push_back("w_s = 0 and D = 0: the layer only advects (pure transport)");
  }

  // Regime checks (§2.2) with what they mean.
  Fr_ = omega_ * omega_ * sec_.R / g;
  if (Fr_ > 1e-2)
    warnings_.push_back("Froude number omega^2 R/g = " + fmt(Fr_) +
                        " is above ~1e-2: the drum leaves the rolling regime towards cascading; the free surface bends "
                        "(S-shape) and the flat thin-layer model with Eq. 3-3 becomes approximate");
  if (Fr_ < 1e-4)
    warnings_.push_back("Froude number omega^2 R/g = " + fmt(Fr_) +
                        " is below ~1e-4: the flow may be slumping (intermittent avalanches) rather than a steady "
                        "rolling layer; the continuous thin-layer model does not describe avalanches");
  if (delta0_ / sec_.L > 0.3)
    warnings_.push_back("delta0/L = sqrt(omega/gamma_dot) = " + fmt(delta0_ / sec_.L) +
                        " is not small: the thin-layer model (KMO) assumes delta0 << L");
  if (delta0_ > 0.5 * depth)
    warnings_.push_back("the flowing layer (delta0 = " + fmt(delta0_) + " m) is more than half the fill depth (" + fmt(depth) +
                        " m): the bed is thin and the thin-layer model is stretched");
  {
    // For f < 1/2 the elliptic layer bottom can dip below the drum wall near the chord ends.
    double out = 0.0;
    for (int m = 0; m <= 2000; ++m) {
      const double xi = m / 2000.0, x = xi * sec_.L;
      const double wall = std::sqrt(std::max(0.0, sec_.R * sec_.R - x * x)) - sec_.h;
      if (delta(xi) > wall * (1 + 1e-12) && xi < 1.0) out = std::max(out, 1.0 - xi);
    }
    if (out > 0.0)
      warnings_.push_back("the layer bottom delta(x) lies outside the drum wall over the last " + fmt(100 * out, 2) +
                          " % of each half chord (low fill): there the model layer is not inside the drum; those cells "
                          "still conserve mass but are not in the IS boxes");
  }
  const double f_force = std::sqrt(omega_ * gdot_) / (2.0 * M_PI);  // Eq. 3-2
  (void)f_force;

  try {
    grid_ = std::make_unique<TumblerBoxGrid>(sec_, c.real("output.box_size"));
  } catch (const std::invalid_argument& e) {
    c.fail("output.box_size", e.what());
  }

  // Initial interface position (area fraction c0 of species 1).
  const double A = sec_.area(), c0 = mix_.c0;
  const bool seg = initial_state_ == "segregated";
  auto bisect = [](double lo, double hi, auto&& too_low) {
    for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
      const double mid = 0.5 * (lo + hi);
      (too_low(mid) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  if (layout_ == "horizontal") {
    // segregated: species 1 above y*, area(y > y*) = c0 A; inverted: below, area(y < y*) = c0 A.
    split_ = bisect(sec_.h - sec_.R, 0.0, [&](double y) {
      const double below = sec_.area_in_rectangle(-sec_.R, sec_.R, sec_.h - sec_.R, y);
      return seg ? below < (1.0 - c0) * A : below < c0 * A;
    });
  } else if (layout_ == "halves") {
    // segregated: species 1 upstream, area(x < x*) = c0 A; inverted: downstream.
    split_ = bisect(-sec_.R, sec_.R, [&](double x) {
      const double left = sec_.area_in_rectangle(-sec_.R, x, sec_.h - sec_.R, 0.0);
      return seg ? left < c0 * A : left < (1.0 - c0) * A;
    });
  } else {
    // radial: quantile of the orbit radius over a uniform sampling of F.
    std::vector<double> r;
    const int n = 400;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const double x = -sec_.R + (a + 0.5) * 2 * sec_.R / n, y = (sec_.h - sec_.R) + (b + 0.5) * (sec_.R - sec_.h) / n;
        if (sec_.contains(x, y)) r.push_back(orbit_radius(x, y));
      }
    std::sort(r.begin(), r.end());
    const double frac = seg ? 1.0 - c0 : c0;  // segregated: species 2 (sinking) on the inner orbits
    split_ = r[std::min(r.size() - 1, static_cast<std::size_t>(frac * static_cast<double>(r.size())))];
  }
  auto fill_initial_bands = [&] {
    initial_band_.assign(nb_, std::vector<double>(kBandSamples));
    for (std::size_t k = 0; k < nb_; ++k) {
      const double xe = xi_c_[outflow_column(k)], r = interface_radius(xe), ph = half_angle(xe);
      for (std::size_t m = 0; m < kBandSamples; ++m) {
        const double u = static_cast<double>(m) / static_cast<double>(kBandSamples - 1);  // s / tau
        const double beta = ph * (1.0 - 2.0 * u);
        initial_band_[k][m] = initial_c(r * std::sin(beta), sec_.h - r * std::cos(beta));
      }
    }
  };
  fill_initial_bands();

  build_samples();

  weights_.resize(size());
  for (std::size_t n = 0; n < n_layer_; ++n) weights_[n] = cell_measure_[n] * sec_.L;  // m^2 per unit drum length
  for (std::size_t k = 0; k < nb_; ++k) weights_[n_layer_ + k] = Q_[k] * tau_[k] * sec_.L;
  if (initial_state_ != "mixed") {
    // The split above gives species 1 the area fraction c0 of the geometric section, but the
    // model's bed volume (the delay line: Q tau per band) differs from the geometric bed area by
    // O(delta0/L). Re-place the split so that the model's own mean concentration is c0: every
    // start then carries the same mass, and so reaches the same steady state.
    auto model_mean = [&](double split) {
      split_ = split;
      fill_initial_bands();
      const auto c = initial_state();
      long double m = 0.0L, w = 0.0L;
      for (std::size_t i = 0; i < c.size(); ++i) {
        m += static_cast<long double>(weights_[i]) * c[i];
        w += weights_[i];
      }
      return static_cast<double>(m / w) - mix_.c0;
    };
    const double geometric = split_, span = 0.2 * sec_.R;
    double lo = geometric - span, hi = geometric + span;
    double f_lo = model_mean(lo), f_hi = model_mean(hi);
    if (f_lo * f_hi < 0.0) {
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi), f = model_mean(mid);
        if ((f < 0.0) == (f_lo < 0.0)) {
          lo = mid;
          f_lo = f;
        } else {
          hi = mid;
        }
      }
      model_mean(std::abs(f_lo) < std::abs(model_mean(hi)) ? lo : hi);
    } else {
      model_mean(geometric);
    }
  }
  const auto c_init = initial_state();
  for (std::size_t i = 0; i < size(); ++i) initial_mass_ += static_cast<long double>(weights_[i]) * c_init[i];
  sx_.resize(n_layer_);
  sy_.resize(n_layer_);
  fx_.resize(U_.size());
  fy_.resize(n_layer_ + nx_);
  cin_.resize(nb_);
}

double TumblerProblem::delta(double xi) const { return delta0_ * std::sqrt(std::max(0.0, 1.0 - xi * xi)); }

double TumblerProblem::stream_s(double xi, double y) const {
  const double u = (y + delta(xi)) / delta0_;
  return (1.0 - xi * xi) - u * u;
}

double TumblerProblem::streamline_y(double xi, std::size_t t) const {
  // 1 - xi^2 - s_t = u_t^2 - xi^2, factored so that it is exactly 0 where the streamline meets
  // the bottom at a column face.
  const double u = u_f_[t], a = std::abs(xi);
  return -delta(xi) + delta0_ * std::sqrt(std::max(0.0, (u - a) * (u + a)));
}



void TumblerProblem::build_grid() {
  const std::size_t M = ny_, r = nb_ / M;  // r columns per tube crossing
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
    s_f_[t] = 1.0 - u_f_[t] * u_f_[t];
  }
  // Column face i at |xi| = q / nb: the layer bottom there is s_b = 1 - xi^2, which is exactly
  // s_{M - q/r} when the face is a crossing. Tubes present at the face: t r < nb - q.
  auto q_of = [&](std::size_t i) { return i <= nb_ ? nb_ - i : i - nb_; };
  auto s_bottom = [&](std::size_t i) {
    const std::size_t q = q_of(i);
    if (q % r == 0) return s_f_[M - q / r];
    const double x = static_cast<double>(q) / static_cast<double>(nb_);
    return 1.0 - x * x;
  };
  auto tubes_at_face = [&](std::size_t i) { return (nb_ - q_of(i) + r - 1) / r; };
  ncol_.resize(nx_);
  off_.resize(nx_ + 1);
  off_[0] = 0;
  for (std::size_t i = 0; i < nx_; ++i) {
    ncol_[i] = std::max(tubes_at_face(i), tubes_at_face(i + 1));  // the inner face has the most
    off_[i + 1] = off_[i] + ncol_[i];
  }
  n_layer_ = off_[nx_];

  // Exact areas: the region between two streamlines is the difference of two clipped
  // semicircle integrals, delta0 L int sqrt(max(0, a^2 - xi^2)) dxi with a^2 = 1 - s.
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
          delta0_ * (clipped(xi_f_[i], xi_f_[i + 1], u_f_[t]) - clipped(xi_f_[i], xi_f_[i + 1], u_f_[t + 1]));
      if (!(cell_measure_[cell(i, j)] > 0.0)) throw std::logic_error("tumbler: empty streamtube cell");
    }

  // Column faces: psi flux of tube t through face i is (omega L / 2) (min(s_{t+1}, s_b) - s_t).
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
    const double sb = s_bottom(i);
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
  // Bottom of column i: psi flux up into the cut cell, (omega L / 2) (s_b(xi_{i+1}) - s_b(xi_i)).
  Vb_.resize(nx_);
  for (std::size_t i = 0; i < nx_; ++i) Vb_[i] = k_psi * (s_bottom(i + 1) - s_bottom(i));

  // Diffusion across face j of column i: D int dxi / dy(xi), dy the distance between the
  // centres of the two cells at the same xi (Gauss-Legendre, 4 points).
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

double TumblerProblem::interface_radius(double xi) const { return std::hypot(sec_.L * xi, delta(xi) + sec_.h); }

double TumblerProblem::half_angle(double xi) const { return std::atan2(sec_.L * xi, delta(xi) + sec_.h); }

double TumblerProblem::core_radius() const { return sec_.h + delta0_ < 0.0 ? -(sec_.h + delta0_) : 0.0; }

double TumblerProblem::orbit_radius(double x, double y) const {
  if (std::abs(x) < sec_.L) {
    const double xi = x / sec_.L, dl = delta(xi);
    if (y <= 0.0 && y >= -dl && dl > 0.0) {
      // The streamline psi = const through (xi, eta) leaves the layer at xi_e with
      // 1 - xi_e^2 = (1 - xi^2)(1 - (1 + eta)^2).
      const double eta = y / dl;
      const double xe = std::sqrt(std::max(0.0, 1.0 - (1.0 - xi * xi) * (1.0 - (1.0 + eta) * (1.0 + eta))));
      return interface_radius(xe);
    }
  }
  return std::hypot(x, y - sec_.h);
}

double TumblerProblem::initial_c(double x, double y) const {
  if (initial_state_ == "mixed") return mix_.c0;
  const bool seg = initial_state_ == "segregated";
  bool species1;
  if (layout_ == "horizontal") species1 = seg ? y > split_ : y < split_;
  else if (layout_ == "halves") species1 = seg ? x < split_ : x > split_;
  else species1 = seg ? orbit_radius(x, y) > split_ : orbit_radius(x, y) < split_;
  return species1 ? 1.0 : 0.0;
}

TumblerProblem::Source TumblerProblem::locate(double x, double y) const {
  Source src;
  if (std::abs(x) < sec_.L) {
    const double xi = x / sec_.L, dl = delta(xi);
    if (y >= -dl && dl > 0.0) {
      const auto i = static_cast<std::size_t>(std::clamp((xi + 1.0) * static_cast<double>(nb_), 0.0, static_cast<double>(nx_ - 1)));
      // s_t = 1 - (1 - t/M)^2 inverts to t = M (1 - sqrt(1 - s)).
      const double s = std::clamp(stream_s(xi, y), 0.0, 1.0);
      const double tf = static_cast<double>(ny_) * (1.0 - std::sqrt(1.0 - s));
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

double TumblerProblem::bed_value(std::size_t k, double tq, double t, const double* c) const {
  if (tq < hist_t_.front()) {  // still material that was in the bed at t = 0
    const double u = std::clamp(-tq / tau_[k], 0.0, 1.0) * static_cast<double>(kBandSamples - 1);
    const auto m = std::min(kBandSamples - 2, static_cast<std::size_t>(u));
    const double a = u - static_cast<double>(m);
    return (1.0 - a) * initial_band_[k][m] + a * initial_band_[k][m + 1];
  }
  const std::size_t n = hist_t_.size();
  const double t_last = hist_t_[n - 1], h_last = hist_c_[(n - 1) * nb_ + k];
  if (tq >= t_last) {
    // Inside the current step: interpolate towards the current outflow (implicit, in the Jacobian).
    if (!(t > t_last)) return h_last;
    const double a = std::min(1.0, (tq - t_last) / (t - t_last));
    return h_last + a * (c[cell(outflow_column(k), 0)] - h_last);
  }
  const auto it = std::upper_bound(hist_t_.begin(), hist_t_.end(), tq);
  const std::size_t m = static_cast<std::size_t>(it - hist_t_.begin());  // hist_t_[m-1] <= tq < hist_t_[m]
  const double t0 = hist_t_[m - 1], t1 = hist_t_[m];
  const double a = (tq - t0) / (t1 - t0);
  return (1.0 - a) * hist_c_[(m - 1) * nb_ + k] + a * hist_c_[m * nb_ + k];
}

double TumblerProblem::core_value(double x, double y, double t) const {
  // The core turns rigidly: the point at angle beta came from beta + omega t.
  const double r = std::hypot(x, y - sec_.h);
  const double beta = std::atan2(x, sec_.h - y) + std::fmod(omega_ * t, 2.0 * M_PI);
  return initial_c(r * std::sin(beta), sec_.h - r * std::cos(beta));
}

double TumblerProblem::concentration_at(double x, double y, double t, const double* c) const {
  const Source s = locate(x, y);
  switch (s.kind) {
    case Source::Layer: return c[s.cell];
    case Source::Core: return core_value(x, y, t);
    case Source::Bed: return bed_value(s.cell, t - s.s, t, c);
  }
  return 0.0;
}

void TumblerProblem::build_samples() {
  const double a = grid_->box_size(), ds = a / kSubsamples, w = ds * ds;
  box_w_.assign(grid_->size(), 0.0);
  bin_s_.assign(nb_, {});
  bed_w_.assign(nb_, {});
  for (std::size_t k = 0; k < nb_; ++k) {
    const double arc = 2.0 * half_angle(xi_c_[outflow_column(k)]) * interface_radius(xi_c_[outflow_column(k)]);
    const auto nbins = static_cast<std::size_t>(std::max(16.0, std::ceil(arc / ds)));
    for (std::size_t n = 0; n < nbins; ++n) bin_s_[k].push_back((static_cast<double>(n) + 0.5) / static_cast<double>(nbins) * tau_[k]);
  }
  std::map<std::pair<int, std::size_t>, double> layer;
  std::vector<std::map<std::pair<int, std::size_t>, double>> bed(nb_);
  for (int q = 0; q <= grid_->q_max(); ++q)
    for (int p = grid_->p_min(); p <= grid_->p_max(); ++p) {
      const int b = grid_->box_of_square(p, q);
      if (b < 0) continue;
      for (int u = 0; u < kSubsamples; ++u)
        for (int v = 0; v < kSubsamples; ++v) {
          const double x = (p + (u + 0.5) / kSubsamples) * a, y = -(q + (v + 0.5) / kSubsamples) * a;
          if (!sec_.contains(x, y)) continue;
          box_w_[static_cast<std::size_t>(b)] += w;
          const Source s = locate(x, y);
          if (s.kind == Source::Layer) {
            layer[{b, s.cell}] += w;
          } else if (s.kind == Source::Core) {
            core_w_.push_back({b, x, y, w});
          } else {
            const auto nbins = bin_s_[s.cell].size();
            const auto bin = std::min(nbins - 1, static_cast<std::size_t>(s.s / tau_[s.cell] * static_cast<double>(nbins)));
            bed[s.cell][{b, bin}] += w;
          }
        }
    }
  for (const auto& [key, wt] : layer) layer_w_.push_back({key.first, key.second, wt});
  for (std::size_t k = 0; k < nb_; ++k)
    for (const auto& [key, wt] : bed[k]) bed_w_[k].push_back({key.first, key.second, wt});
}

std::vector<double> TumblerProblem::initial_state() const {
  std::vector<double> c(size(), mix_.c0);
  if (initial_state_ != "mixed") {
    // Area-weighted cell averages: at each xi sample, points spread over the cell's height.
    const int m = kCellSubsamples;
    for (std::size_t i = 0; i < nx_; ++i)
      for (std::size_t j = 0; j < ncol_[i]; ++j) {
        double sum = 0.0, wsum = 0.0;
        for (int a = 0; a < m; ++a) {
          const double xi = xi_f_[i] + (a + 0.5) / m * dxi_[i];
          const double y_top = streamline_y(xi, tube(i, j)), y_bot = streamline_y(xi, tube(i, j) + 1);
          const double h = y_top - y_bot;
          if (!(h > 0.0)) continue;
          for (int b = 0; b < m; ++b) sum += h * initial_c(xi * sec_.L, y_bot + (b + 0.5) / m * h);
          wsum += m * h;
        }
        c[cell(i, j)] = wsum > 0.0 ? sum / wsum : mix_.c0;
      }
  }
  for (std::size_t k = 0; k < nb_; ++k) {  // band means of the initial bed (trapezoid in s)
    const auto& v = initial_band_[k];
    double s = 0.5 * (v.front() + v.back());
    for (std::size_t m = 1; m + 1 < v.size(); ++m) s += v[m];
    c[n_layer_ + k] = s / static_cast<double>(v.size() - 1);
  }
  // Rewind the outflow history: the run starts at t = 0 from this state.
  hist_t_.assign(1, 0.0);
  hist_c_.resize(nb_);
  for (std::size_t k = 0; k < nb_; ++k) hist_c_[k] = c[cell(outflow_column(k), 0)];
  return c;
}

void TumblerProblem::on_step_accepted(double t, const double* c) {
  if (!(t > hist_t_.back())) return;
  hist_t_.push_back(t);
  for (std::size_t k = 0; k < nb_; ++k) hist_c_.push_back(c[cell(outflow_column(k), 0)]);
}

void TumblerProblem::rhs(double t, const double* c, double* dcdt) { evaluate(t, c, dcdt, false); }

FvSystem* TumblerProblem::steady_system() { return steady_unavailable().empty() ? &steady_view_ : nullptr; }

std::string TumblerProblem::steady_unavailable() const {
  if (core_radius() > 0.0 && initial_state_ != "mixed")
    return "the never-visited core (fill > 1/2) keeps turning a non-uniform initial state, so the drum has no steady state";
  return {};
}

std::size_t TumblerProblem::conserved_row() {
  // The layer alone is conservative once inflow = mirror outflow; band rows are not in that sum.
  return static_cast<std::size_t>(std::max_element(weights_.begin(), weights_.begin() + static_cast<long>(n_layer_)) -
                                  weights_.begin());
}

std::vector<double> TumblerProblem::steady_box_concentrations(const double* c) const { return boxes_from(0.0, c, true); }

void TumblerProblem::adopt_steady_state(double t, const double* c) {
  // A history that has held the current outflow forever.
  hist_t_ = {-std::numeric_limits<double>::max(), t};
  hist_c_.assign(2 * nb_, 0.0);
  for (std::size_t k = 0; k < nb_; ++k) hist_c_[k] = hist_c_[nb_ + k] = c[cell(outflow_column(k), 0)];
}

void TumblerProblem::evaluate(double t, const double* c, double* dcdt, bool steady) {
  for (std::size_t n = 0; n < n_layer_; ++n) {
    const std::size_t up = up_cell_[n], dn = dn_cell_[n];
    sx_[n] = (up == kNone || dn == kNone || low_order_) ? 0.0 : albada_slope(c[n] - c[up], c[dn] - c[n]);
  }
  for (std::size_t i = 0; i < nx_; ++i) {
    const std::size_t n0 = off_[i], nc = ncol_[i];
    sy_[n0] = sy_[n0 + nc - 1] = 0.0;
    for (std::size_t j = 1; j + 1 < nc; ++j)
      sy_[n0 + j] = low_order_ ? 0.0 : mc_slope(c[n0 + j] - c[n0 + j - 1], c[n0 + j + 1] - c[n0 + j]);
  }
  for (std::size_t k = 0; k < nb_; ++k) cin_[k] = steady ? c[cell(outflow_column(k), 0)] : bed_value(k, t - tau_[k], t, c);
  // Column faces: along a tube only, upwind (the layer flows in +x).
  for (std::size_t f = 0; f < U_.size(); ++f) {
    const std::size_t up = xf_up_[f];
    fx_[f] = U_[f] * (c[up] + 0.5 * sx_[up]);
  }
  // Faces across the layer: streamlines, so no advection; segregation and diffusion only.
  for (std::size_t i = 0; i < nx_; ++i) {
    const std::size_t n0 = off_[i], nc = ncol_[i], f0 = vface(i, 0);
    const double Vb = Vb_[i];  // bottom: advective exchange with the bed only
    fy_[f0] = Vb > 0.0 ? Vb * cin_[nb_ - 1 - i] : Vb * c[n0];
    fy_[f0 + nc] = 0.0;  // free surface: no flux of any kind
    for (std::size_t j = 1; j < nc; ++j) {
      const std::size_t lo = n0 + j - 1, hi = n0 + j;
      const double cL = c[lo] + 0.5 * sy_[lo], cR = c[hi] - 0.5 * sy_[hi];
      double w = w_face_[f0 + j], D = D_face_[f0 + j];
      if (c_dep_closure_ || c_dep_diffusion_) {
        FlowState st = face_state_[f0 + j];
        st.c = clip01(0.5 * (cL + cR));
        if (c_dep_closure_) w = closure_->w_s(st);
        if (c_dep_diffusion_) D = diffusion_->D(st);
      }
      const double seg = low_order_ ? donor_acceptor_flux(cL, cR, w) : godunov_segregation_flux(cL, cR, w);
      fy_[f0 + j] = dxi_[i] * seg - D * K_face_[f0 + j] * (c[hi] - c[lo]);
    }
  }
  for (std::size_t i = 0; i < nx_; ++i)
    for (std::size_t j = 0; j < ncol_[i]; ++j) {
      const std::size_t n = cell(i, j), lf = left_face_[n], rf = right_face_[n];
      const double div = (rf == kNone ? 0.0 : fx_[rf]) - (lf == kNone ? 0.0 : fx_[lf]) + fy_[vface(i, j + 1)] - fy_[vface(i, j)];
      dcdt[n] = -div / cell_measure_[n];
    }
  // Bed band means: (Q tau) db/dt = Q (c_out - c_in), so layer + bed is a linear invariant.
  // Steady limit: b = c_out, written as a rate so that every row has units of 1/s.
  for (std::size_t k = 0; k < nb_; ++k)
    dcdt[n_layer_ + k] = (c[cell(outflow_column(k), 0)] - (steady ? c[n_layer_ + k] : cin_[k])) / tau_[k];
}

SparsityPattern TumblerProblem::jacobian_pattern() const {
  std::vector<std::vector<long>> rows(size());
  for (std::size_t i = 0; i < nx_; ++i)
    for (std::size_t j = 0; j < ncol_[i]; ++j) {
      const std::size_t n = cell(i, j);
      auto& r = rows[n];
      r.push_back(static_cast<long>(n));
      for (long d = -2; d <= 2; ++d) {  // MUSCL stencil across the layer
        const long jj = static_cast<long>(j) + d;
        if (d != 0 && jj >= 0 && jj < static_cast<long>(ncol_[i])) r.push_back(static_cast<long>(cell(i, static_cast<std::size_t>(jj))));
      }
      // ... and along the tube, two cells each way.
      for (std::size_t m = up_cell_[n], k = 0; m != kNone && k < 2; m = up_cell_[m], ++k) r.push_back(static_cast<long>(m));
      for (std::size_t m = dn_cell_[n], k = 0; m != kNone && k < 2; m = dn_cell_[m], ++k) r.push_back(static_cast<long>(m));
    }
  for (std::size_t k = 0; k < nb_; ++k) {
    const auto out = static_cast<long>(cell(outflow_column(k), 0));
    rows[cell(inflow_column(k), 0)].push_back(out);  // short delays: implicit inflow
    rows[n_layer_ + k] = {out, static_cast<long>(n_layer_ + k)};
  }
  return SparsityPattern::from_row_stencils(rows);
}

std::vector<double> TumblerProblem::box_concentrations(double t, const double* c) const { return boxes_from(t, c, false); }

std::vector<double> TumblerProblem::boxes_from(double t, const double* c, bool steady) const {
  std::vector<double> C(grid_->size(), 0.0);
  for (const auto& e : layer_w_) C[static_cast<std::size_t>(e.box)] += e.w * c[e.cell];
  std::vector<double> v;
  for (std::size_t k = 0; k < nb_; ++k) {
    v.resize(bin_s_[k].size());
    if (steady) {
      std::fill(v.begin(), v.end(), c[cell(outflow_column(k), 0)]);
      for (const auto& e : bed_w_[k]) C[static_cast<std::size_t>(e.box)] += e.w * v[e.bin];
      continue;
    }
    // Bin times t - s decrease with n: walk the history backwards instead of searching it.
    std::size_t m = hist_t_.size() - 1;
    for (std::size_t n = 0; n < v.size(); ++n) {
      const double tq = t - bin_s_[k][n];
      if (tq < hist_t_.front() || tq >= hist_t_[m] || m == 0) {
        v[n] = bed_value(k, tq, t, c);
        continue;
      }
      while (m > 1 && hist_t_[m - 1] > tq) --m;  // now hist_t_[m-1] <= tq < hist_t_[m]
      const double a = (tq - hist_t_[m - 1]) / (hist_t_[m] - hist_t_[m - 1]);
      v[n] = (1.0 - a) * hist_c_[(m - 1) * nb_ + k] + a * hist_c_[m * nb_ + k];
    }
    for (const auto& e : bed_w_[k]) C[static_cast<std::size_t>(e.box)] += e.w * v[e.bin];
  }
  for (const auto& e : core_w_) C[static_cast<std::size_t>(e.box)] += e.w * core_value(e.x, e.y, t);
  for (std::size_t b = 0; b < C.size(); ++b) C[b] /= box_w_[b];
  return C;
}

nlohmann::json TumblerProblem::regime() const {
  const std::size_t mid = vface(nb_, ncol_[nb_] / 2);
  const double w = w_face_[mid], D = D_face_[mid];
  const double f_force = std::sqrt(omega_ * gdot_) / (2.0 * M_PI);  // Eq. 3-2
  nlohmann::json j = {{"I_min", I_min_},
                      {"I_max", I_max_},
                      {"Froude", Fr_},
                      {"Peclet", Pe_},
                      {"cell_Peclet", Pe_ / static_cast<double>(ny_)},
                      {"w_s_mid_m_per_s", w},
                      {"D_mid_m2_per_s", D},
                      {"shear_rate_mid_1_per_s", gdot_},
                      {"shear_rate_source", gdot_given_ ? "given (flow.shear_rate)" : "Eq. 3-3, M = 1.36 unless set"},
                      {"pressure_mid_Pa", face_state_[mid].pressure},
                      {"rotation_rad_per_s", omega_},
                      {"period_s", 2.0 * M_PI / omega_},
                      {"delta0_m", delta0_},
                      {"half_chord_m", sec_.L},
                      {"axis_above_surface_m", sec_.h},
                      {"core_radius_m", core_radius()},
                      {"forcing_frequency_Hz", f_force},
                      {"bed_transit_min_s", *std::min_element(tau_.begin(), tau_.end())},
                      {"bed_transit_max_s", *std::max_element(tau_.begin(), tau_.end())},
                      {"boxes", grid_->size()},
                      {"box_size_m", grid_->box_size()},
                      {"cells", n_layer_},
                      {"cells_along", nx_},
                      {"cells_across", ny_},
                      {"grid", "streamtubes: column faces at xi = const, cell boundaries on streamlines"},
                      {"bed_bands", nb_},
                      {"max_step_s", max_step_}};
  if (w > 0.0) j["f_over_f_crit"] = d_ * std::sqrt(omega_ * gdot_) / (2.0 * M_PI * w);  // Eq. 3-4 with w_s at mid-layer
  return j;
}

void TumblerProblem::write_fields(Hdf5File& out, double t, const double* c) const {
  // The streamtube grid as a structured (M + 1) x (nx + 1) node mesh, rows = streamlines
  // s_M (bottom) .. s_0 (surface), clamped to the layer bottom: cells of tubes absent from a
  // column collapse onto the bottom with zero area and carry NaN.
  const std::size_t rows = ny_ + 1, cols = nx_ + 1;
  std::vector<double> X(rows * cols), Y(rows * cols), C(ny_ * nx_, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t r = 0; r <= ny_; ++r)
    for (std::size_t i = 0; i <= nx_; ++i) {
      X[r * cols + i] = sec_.L * xi_f_[i];
      Y[r * cols + i] = streamline_y(xi_f_[i], ny_ - r);
    }
  for (std::size_t i = 0; i < nx_; ++i)
    for (std::size_t j = 0; j < ncol_[i]; ++j) C[(ny_ - 1 - tube(i, j)) * nx_ + i] = c[cell(i, j)];
  std::vector<double> cells_per_column(ncol_.begin(), ncol_.end());
  out.write("/layer/xi_faces", xi_f_, "-", "xi = x/L of the column faces");
  out.write("/layer/streamlines_s", s_f_, "-",
            "s_t of the streamlines bounding the tubes, s = (1 - xi^2) - ((y + delta)/delta0)^2 (0 at the surface)");
  out.write("/layer/cells_per_column", cells_per_column, "-", "streamtube cells in each column (the lowest is cut by the layer bottom)");
  out.write("/layer/x_nodes", X, rows, cols, "m", "x of the layer grid nodes (surface frame), rows = streamlines from the bottom, cols = xi");
  out.write("/layer/y_nodes", Y, rows, cols, "m", "y of the layer grid nodes (surface frame), clamped to the layer bottom");
  out.write("/layer/c", C, ny_, nx_, "-",
            "volume fraction of species 1 in the layer cells (rows = tubes from the deepest, cols = columns; NaN: tube absent)");
  out.write("/layer/c_cells", std::vector<double>(c, c + n_layer_), "-", "the layer state in solver order (column by column, bottom up)");
  out.write("/layer/cell_area", std::vector<double>(cell_measure_.begin(), cell_measure_.end()), "m", "exact cell area per unit L");
  {
    std::vector<double> w(face_state_.size()), I(face_state_.size()), P(face_state_.size());
    for (std::size_t f = 0; f < face_state_.size(); ++f) {
      w[f] = w_face_[f];
      I[f] = face_state_[f].inertia;
      P[f] = face_state_[f].pressure;
    }
    out.write("/layer/w_s_faces", w, "m/s",
              "segregation velocity at c = c0 on the faces across the layer, column by column from the bottom (0 at surface and bottom)");
    out.write("/layer/inertia_faces", I, "-", "inertia number on the same faces");
    out.write("/layer/pressure_faces", P, "Pa", "lithostatic pressure on the same faces");
  }
  // Bed: band means, transit times, the outflow history and the field on a polar band mesh.
  out.write("/bed/mean_concentration", std::vector<double>(c + n_layer_, c + n_layer_ + nb_), "-",
            "mean concentration of the material in transit in each bed band");
  out.write("/bed/transit_time", tau_, "s", "arc time from outflow at xi to inflow at -xi (2 phi / omega)");
  out.write("/bed/band_face_radius", r_face_, "m", "distance from the drum axis to the layer bottom at the band edges");
  out.write("/bed/outflow_flux", Q_, "m/s", "psi flux through each outflow bottom face (per unit L)");
  out.write("/bed/history_t", hist_t_, "s", "accepted step times of the outflow history");
  out.write("/bed/history_c", hist_c_, hist_t_.size(), nb_, "-", "outflow concentration of each band at those times");
  const std::size_t na = 64;
  std::vector<double> BX((nb_ + 1) * (na + 1)), BY((nb_ + 1) * (na + 1)), BC(nb_ * na);
  for (std::size_t k = 0; k <= nb_; ++k)
    for (std::size_t m = 0; m <= na; ++m) {
      const double beta = phi_face_[k] * (1.0 - 2.0 * static_cast<double>(m) / static_cast<double>(na));
      BX[k * (na + 1) + m] = r_face_[k] * std::sin(beta);
      BY[k * (na + 1) + m] = sec_.h - r_face_[k] * std::cos(beta);
    }
  for (std::size_t k = 0; k < nb_; ++k)
    for (std::size_t m = 0; m < na; ++m)
      BC[k * na + m] = bed_value(k, t - (static_cast<double>(m) + 0.5) / static_cast<double>(na) * tau_[k], t, c);
  out.write("/bed/x_nodes", BX, nb_ + 1, na + 1, "m", "x of the bed band mesh nodes (rows = band edges, cols = arc)");
  out.write("/bed/y_nodes", BY, nb_ + 1, na + 1, "m", "y of the bed band mesh nodes");
  out.write("/bed/c", BC, nb_, na, "-", "volume fraction of species 1 in the bed (band x arc fraction)");
  std::vector<XdmfCurvilinearGrid> grids{{"layer", "/layer/x_nodes", "/layer/y_nodes", rows, cols, {{"c", "/layer/c"}}},
                                         {"bed", "/bed/x_nodes", "/bed/y_nodes", nb_ + 1, na + 1, {{"c", "/bed/c"}}}};
  if (core_radius() > 0.0) {
    const std::size_t nr = 16, nt = 64;
    std::vector<double> KX((nr + 1) * (nt + 1)), KY((nr + 1) * (nt + 1)), KC(nr * nt);
    for (std::size_t a = 0; a <= nr; ++a)
      for (std::size_t b = 0; b <= nt; ++b) {
        const double r = core_radius() * static_cast<double>(a) / nr, be = 2.0 * M_PI * static_cast<double>(b) / nt;
        KX[a * (nt + 1) + b] = r * std::sin(be);
        KY[a * (nt + 1) + b] = sec_.h - r * std::cos(be);
      }
    for (std::size_t a = 0; a < nr; ++a)
      for (std::size_t b = 0; b < nt; ++b) {
        const double r = core_radius() * (a + 0.5) / nr, be = 2.0 * M_PI * (b + 0.5) / nt;
        KC[a * nt + b] = core_value(r * std::sin(be), sec_.h - r * std::cos(be), t);
      }
    out.write("/core/x_nodes", KX, nr + 1, nt + 1, "m", "x of the core mesh nodes (never-visited core, fill > 1/2)");
    out.write("/core/y_nodes", KY, nr + 1, nt + 1, "m", "y of the core mesh nodes");
    out.write("/core/c", KC, nr, nt, "-", "volume fraction of species 1 in the core (initial state, rotated)");
    grids.push_back({"core", "/core/x_nodes", "/core/y_nodes", nr + 1, nt + 1, {{"c", "/core/c"}}});
  }
  // IS boxes (tumbler_boxes.hpp): one row per box.
  {
    const auto& bx = grid_->boxes();
    std::vector<double> area, cx, cy, nsq;
    std::vector<long> squares;
    for (std::size_t b = 0; b < bx.size(); ++b) {
      area.push_back(bx[b].area);
      cx.push_back(bx[b].cx);
      cy.push_back(bx[b].cy);
      nsq.push_back(static_cast<double>(bx[b].squares.size()));
      for (const auto& [p, q] : bx[b].squares) {
        squares.push_back(static_cast<long>(b));
        squares.push_back(p);
        squares.push_back(q);
      }
    }
    out.write("/boxes/area", area, "m^2", "exact area of each IS box");
    out.write("/boxes/centre_x", cx, "m", "x of the centre of the box's own grid square (surface frame)");
    out.write("/boxes/centre_y", cy, "m", "y of the centre of the box's own grid square (surface frame)");
    out.write("/boxes/square_count", nsq, "-", "grid squares making up each box (1, or more where rim slivers joined)");
    out.write_ints("/boxes/squares", squares, "flattened (box, p, q) triples: square [p a, (p+1) a) x [-(q+1) a, -q a)");
    out.attr("/boxes", "box_size_m", grid_->box_size());
    out.attr("/boxes", "construction",
             std::string("square grid of side a anchored at the chord midpoint (lines x = 0, y = 0), clipped to the fill; "
                         "pieces >= a^2/2 are boxes, smaller pieces join the box with the nearest square centre"));
  }
  out.attr("/geometry", "R_m", sec_.R);
  out.attr("/geometry", "fill", sec_.fill);
  out.attr("/geometry", "Theta_rad", sec_.Theta);
  out.attr("/geometry", "half_chord_m", sec_.L);
  out.attr("/geometry", "axis_above_surface_m", sec_.h);
  out.attr("/geometry", "delta0_m", delta0_);
  out.attr("/geometry", "shear_rate_1_per_s", gdot_);
  out.attr("/geometry", "omega_rad_per_s", omega_);
  out.attr("/geometry", "dynamic_angle_deg", theta_ / kDeg);
  out.attr("/geometry", "static_angle_deg", theta_s_ / kDeg);
  out.attr("/geometry", "frame",
           std::string("surface frame: origin at the chord midpoint, x downstream along the surface, y up; axis at (0, h)"));
  write_xdmf(xdmf_path_for(out.path()), std::filesystem::path(out.path()).filename().string(), grids, t);
}

void TumblerProblem::write_pictures(const std::string& stem, double t, const double* c) const {
  const int W = 720, H = 640;
  Canvas cv(W, H);
  const double scale = 280.0 / sec_.R, cxp = 320.0, cyp = 330.0;
  const double ct = std::cos(theta_), st = std::sin(theta_);
  // Surface frame -> lab (downstream goes down-right at the dynamic angle) -> pixels, drum axis at the centre.
  auto px = [&](double x, double y) {
    const double X = x * ct + (y - sec_.h) * st, Y = -x * st + (y - sec_.h) * ct;
    return std::pair<double, double>{cxp + scale * X, cyp - scale * Y};
  };
  auto at_angle = [&](double r, double beta) { return std::pair<double, double>{r * std::sin(beta), sec_.h - r * std::cos(beta)}; };
  // Bed bands: quads between the band-edge circles, from the exit (beta = +phi) to re-entry.
  const int na = 96;
  for (std::size_t k = 0; k < nb_; ++k)
    for (int m = 0; m < na; ++m) {
      const double u0 = static_cast<double>(m) / na, u1 = static_cast<double>(m + 1) / na;
      std::vector<std::pair<double, double>> poly;
      for (double u : {u0, u1}) {
        const auto [x, y] = at_angle(r_face_[k], phi_face_[k] * (1 - 2 * u));
        poly.push_back(px(x, y));
      }
      for (double u : {u1, u0}) {
        const auto [x, y] = at_angle(r_face_[k + 1], phi_face_[k + 1] * (1 - 2 * u));
        poly.push_back(px(x, y));
      }
      cv.fill_polygon(poly, colour_map(bed_value(k, t - 0.5 * (u0 + u1) * tau_[k], t, c)));
    }
  if (core_radius() > 0.0) {
    const int nr = 24, nt = 96;
    for (int a = 0; a < nr; ++a)
      for (int b = 0; b < nt; ++b) {
        const double r0 = core_radius() * a / nr, r1 = core_radius() * (a + 1) / nr;
        const double b0 = 2 * M_PI * b / nt, b1 = 2 * M_PI * (b + 1) / nt;
        std::vector<std::pair<double, double>> poly;
        for (auto [r, be] : {std::pair{r0, b0}, std::pair{r1, b0}, std::pair{r1, b1}, std::pair{r0, b1}}) {
          const auto [x, y] = at_angle(r, be);
          poly.push_back(px(x, y));
        }
        const auto [xm, ym] = at_angle(0.5 * (r0 + r1), 0.5 * (b0 + b1));
        cv.fill_polygon(poly, colour_map(core_value(xm, ym, t)));
      }
  }
  for (std::size_t i = 0; i < nx_; ++i)
    for (std::size_t j = 0; j < ncol_[i]; ++j) {
      std::vector<std::pair<double, double>> poly;
      const int sub = 4;  // follow the curved cell sides
      const std::size_t t_top = tube(i, j), t_bot = t_top + 1;
      for (int s = 0; s <= sub; ++s) {
        const double xi = xi_f_[i] + dxi_[i] * s / sub;
        poly.push_back(px(sec_.L * xi, streamline_y(xi, t_bot)));
      }
      for (int s = sub; s >= 0; --s) {
        const double xi = xi_f_[i] + dxi_[i] * s / sub;
        poly.push_back(px(sec_.L * xi, streamline_y(xi, t_top)));
      }
      cv.fill_polygon(poly, colour_map(c[cell(i, j)]));
    }
  // Mask outside the drum (a low-fill layer can poke through the wall), then the outlines.
  {
    std::vector<std::pair<double, double>> mask{{0, 0}, {W, 0}, {W, H}, {0, H}, {0, 0}};
    const int n = 360;
    for (int m = 0; m <= n; ++m) {
      const double a = -2 * M_PI * m / n;
      mask.push_back({cxp + (scale * sec_.R + 1) * std::cos(a), cyp + (scale * sec_.R + 1) * std::sin(a)});
    }
    cv.fill_polygon(mask, {1, 1, 1});
  }
  cv.circle(cxp, cyp, scale * sec_.R, {0.2, 0.2, 0.2}, 2.0);
  cv.stroke_polyline({px(-sec_.L, 0.0), px(sec_.L, 0.0)}, {0.2, 0.2, 0.2}, 1.0);
  std::vector<std::pair<double, double>> bottom;
  for (int m = 0; m <= 100; ++m) {
    const double xi = -1.0 + 2.0 * m / 100;
    bottom.push_back(px(sec_.L * xi, -delta(xi)));
  }
  cv.stroke_polyline(bottom, {0.35, 0.35, 0.35}, 0.8);
  const auto C = box_concentrations(t, c);
  double mean = 0, var = 0;
  for (double x : C) mean += x;
  mean /= static_cast<double>(C.size());
  for (double x : C) var += (x - mean) * (x - mean);
  const double IS = std::sqrt(var / static_cast<double>(C.size() - 1));
  cv.text(20, 28, "tumbler: concentration of species 1 (" + mix_.s1.name + ") at t = " + fmt(t, 4) + " s", 15);
  cv.text(20, 50, "D = " + fmt(2 * sec_.R) + " m, fill " + fmt(sec_.fill) + ", " + fmt(omega_ * 60 / (2 * M_PI)) +
                      " RPM, theta = " + fmt(theta_ / kDeg) + " deg; IS = " + fmt(IS, 4) + " on " +
                      std::to_string(C.size()) + " boxes of " + fmt(grid_->box_size() * 100) + " cm",
          12);
  cv.colour_bar(W - 120, 120, 22, 400, "0 (" + mix_.s2.name + ")", "1 (" + mix_.s1.name + ")");
  cv.save(stem + "_concentration.png");
}

namespace {
const GeometryRegistry::Registration registration({
    "tumbler",
    "rotating drum, rolling regime: thin flowing layer on a mapped grid + bed in solid-body rotation (src/physics.md §2.2)",
    declare_tumbler_keys,
    [](const ProblemInputs& in) -> std::unique_ptr<ContinuumProblem> { return std::make_unique<TumblerProblem>(in); }});
}  // namespace

}  // namespace segflow
