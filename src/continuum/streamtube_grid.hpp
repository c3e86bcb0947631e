// The streamtube grid of the tumbler's flowing layer, and the kinematics of the bed under it
// (src/physics.md §2.2). Geometry only: it knows the drum section, the layer depth delta0 and
// the rotation rate, never a case, a closure or a concentration.
//
// Layer (surface frame of measure/tumbler_boxes.hpp): delta(x) = delta0 sqrt(1 - x^2/L^2).
// Velocities v_x = gamma_dot (y + delta), v_y = omega x y / delta have the stream function
//     psi = gamma_dot (y^2/2 + delta y) = -(omega L^2 / 2) s,   s = (1 - xi^2) - ((y + delta)/delta0)^2,
// with xi = x/L. s = 0 on the free surface and s = 1 - xi^2 on the layer bottom; a streamline
// s = const enters the layer from the bed at xi = -sqrt(1 - s) and leaves at the mirror point.
//
// Columns of equal width in xi; across the layer, cells are bounded by streamlines
// s_t = 1 - (1 - t/M)^2, t = 0..M (equal thickness in y at xi = 0). Streamline t meets the bottom
// at |xi| = 1 - t/M, a column face because cells_along is a multiple of 2M. Column i holds the
// tubes that exist in it; the lowest cell of each column is cut by the layer bottom and is the
// only one that exchanges with the bed. Cell boundaries across the layer are streamlines, so
// advection never crosses them (no numerical diffusion across streamlines, the defect of a grid
// mapped by eta = y/delta: IS lost 3.6 % per revolution of pure transport at 60 x 24). Along a
// tube the psi flux through a column face is exact; cell areas are exact (integrals of
// sqrt(a^2 - xi^2)).
//
// Bed bands k = 0..nb-1: the outflow through bottom face xi in (0, 1) (column nb + k) is the psi
// flux Q; it re-enters at the mirror face -xi (column nb - 1 - k) after the arc time
// tau = 2 phi / omega, phi = atan2(x, delta(x) + h), the half angle of the circle about the axis
// through the exit point. For fill > 1/2 the circles of radius r < |h| - delta0 never meet the
// layer: the core.
//
// The layer-bed exchange (continuum/layer_exchange.hpp) generalises 1 - xi^2 to s_b(xi): tube t
// is bounded by s_t = s_b(1 - t/M) and y = -delta + delta sqrt(1 - s/s_b(xi)); the thin-layer
// exchange keeps the closed forms above (bit for bit), the mass-consistent one integrates the
// cell areas numerically. balanced-depth also changes the depth delta(xi) (LayerExchange::depth),
// through delta() everywhere; delta0() stays the thin-layer L sqrt(omega/gamma_dot).
#pragma once
#include <cstddef>
#include <vector>

#include "continuum/layer_exchange.hpp"
#include "measure/tumbler_boxes.hpp"

namespace segflow {

class StreamtubeGrid {
 public:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // cells_along must be a multiple of 2 cells_across (throws std::invalid_argument otherwise).
  StreamtubeGrid(const DrumSection& sec, double delta0, double omega, std::size_t cells_along, std::size_t cells_across,
                 LayerExchange::Kind exchange = LayerExchange::ThinLayer);

  // Where the concentration of a point of the filled region comes from.
  struct Source {
    enum Kind { Layer, Bed, Core } kind = Layer;
    std::size_t cell = 0;  // Layer: cell index; Bed: band
    double s = 0.0;        // Bed: time since the material left the layer, in [0, tau]
  };
  Source locate(double x, double y) const;

  const DrumSection& section() const { return sec_; }
  double delta0() const { return delta0_; }
  double omega() const { return omega_; }
  const LayerExchange& exchange() const { return ex_; }
  double shear_factor(double xi) const { return ex_.shear_factor(xi); }  // gamma_dot_eff / gamma_dot
  std::size_t cells_along() const { return nx_; }
  std::size_t cells_across() const { return ny_; }
  std::size_t bands() const { return nb_; }
  std::size_t cells() const { return n_layer_; }
  std::size_t faces_across() const { return n_layer_ + nx_; }  // vface range

  double delta(double xi) const;                            // layer depth at xi
  double stream_s(double xi, double y) const;               // s of the streamline through (xi, y)
  double streamline_y(double xi, std::size_t t) const;      // y of streamline s_t at xi; -delta below the bottom
  double interface_radius(double xi) const;                 // distance from the axis to the layer bottom at xi
  double half_angle(double xi) const;                       // phi(xi) = atan2(x, delta + h)
  double core_radius() const;                               // m; 0 when every circle meets the layer
  double orbit_radius(double x, double y) const;            // radius of the bed circle the point's streamline joins

  // Column i holds cells j = 0 (cut by the layer bottom) .. ncol[i] - 1 (at the surface);
  // cell (i, j) lies in tube ncol[i] - 1 - j, between streamlines s_t and s_{t+1}.
  std::size_t cell(std::size_t i, std::size_t j) const { return off_[i] + j; }
  std::size_t tube(std::size_t i, std::size_t j) const { return ncol_[i] - 1 - j; }
  std::size_t vface(std::size_t i, std::size_t j) const { return off_[i] + i + j; }  // face j below cell j
  std::size_t outflow_column(std::size_t k) const { return nb_ + k; }
  std::size_t inflow_column(std::size_t k) const { return nb_ - 1 - k; }
  std::size_t outflow_cell(std::size_t k) const { return cell(outflow_column(k), 0); }

  const std::vector<double>& xi_faces() const { return xi_f_; }
  const std::vector<double>& xi_centres() const { return xi_c_; }
  const std::vector<double>& xi_widths() const { return dxi_; }
  const std::vector<double>& streamlines_s() const { return s_f_; }
  const std::vector<std::size_t>& cells_per_column() const { return ncol_; }
  const std::vector<std::size_t>& column_offsets() const { return off_; }
  const std::vector<double>& cell_measure() const { return cell_measure_; }  // cell area / L (m)
  // Column faces along the tubes: psi flux U > 0 (downstream) and the upstream cell.
  const std::vector<double>& face_flux() const { return U_; }
  const std::vector<std::size_t>& face_upstream() const { return xf_up_; }
  // Per cell: its column faces and its tube neighbours, kNone at a tube end.
  const std::vector<std::size_t>& left_face() const { return left_face_; }
  const std::vector<std::size_t>& right_face() const { return right_face_; }
  const std::vector<std::size_t>& up_cell() const { return up_cell_; }
  const std::vector<std::size_t>& down_cell() const { return dn_cell_; }
  const std::vector<double>& bottom_flux() const { return Vb_; }  // per column: psi flux up through the bottom
  const std::vector<double>& face_conductance() const { return K_face_; }  // per vface: integral of dxi / dy
  // Bands: outflow psi flux, transit time at the face centre, and radius / half angle at the band edges.
  const std::vector<double>& band_flux() const { return Q_; }
  const std::vector<double>& band_transit() const { return tau_; }
  const std::vector<double>& band_edge_radius() const { return r_face_; }
  const std::vector<double>& band_edge_angle() const { return phi_face_; }

 private:
  void build_layer();  // the steps below, in order
  void layer_columns();
  void layer_areas();
  void layer_faces();
  void layer_conductances();
  // Column face i: its distance q = |i - nb| from the centre in face steps, the layer bottom s_b
  // there, and the tubes present (those with t r < nb - q, r columns per tube crossing).
  std::size_t face_offset(std::size_t i) const { return i <= nb_ ? nb_ - i : i - nb_; }
  double face_bottom(std::size_t i) const;
  std::size_t tubes_at_face(std::size_t i) const { return (nb_ - face_offset(i) + nb_ / ny_ - 1) / (nb_ / ny_); }
  void build_bands();
  double cell_area_numeric(double xi0, double xi1, std::size_t t) const;

  DrumSection sec_;
  double delta0_ = 0.0, omega_ = 0.0;
  LayerExchange ex_;
  std::size_t nx_ = 0, ny_ = 0, nb_ = 0, n_layer_ = 0;
  std::vector<double> xi_f_, xi_c_, dxi_, s_f_, u_f_;  // streamlines s_t = 1 - u_t^2
  std::vector<std::size_t> ncol_, off_;
  std::vector<double> cell_measure_, U_;
  std::vector<std::size_t> xf_up_, left_face_, right_face_, up_cell_, dn_cell_;
  std::vector<double> Vb_, K_face_;
  std::vector<double> Q_, tau_, r_face_, phi_face_;
  // Inverse of interface_radius on xi in [0, 1] (first crossing), tabulated.
  std::vector<double> tab_xi_, tab_r_, tab_rmax_;
};

}  // namespace segflow
