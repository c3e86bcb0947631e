// Rotating tumbler in the rolling regime (src/physics.md §2.2): a thin flowing layer on a
// streamtube grid, coupled to a bed in solid-body rotation that is represented exactly as a delay
// line per layer-bottom face.
//
// Layer (surface frame of tumbler_boxes.hpp): delta(x) = delta0 sqrt(1 - x^2/L^2),
// delta0 = L sqrt(omega/gamma_dot), gamma_dot from Eq. 3-3 unless given. Velocities
// v_x = gamma_dot (y + delta), v_y = omega x y / delta have the stream function
//     psi = gamma_dot (y^2/2 + delta y) = -(omega L^2 / 2) s,   s = (1 - xi^2) - ((y + delta)/delta0)^2,
// with xi = x/L. s = 0 on the free surface and s = 1 - xi^2 on the layer bottom; a streamline
// s = const enters the layer from the bed at xi = -sqrt(1 - s) and leaves at the mirror point.
//
// Grid: columns of equal width in xi; across the layer, cells are bounded by streamlines
// s_t = 1 - (1 - t/M)^2, t = 0..M (equal thickness in y at xi = 0). Streamline t meets the bottom
// at |xi| = 1 - t/M, which is a column face when cells_along is a multiple of 2M. Column i then
// holds the tubes that exist in it; the lowest cell of each column is cut by the layer bottom and
// is the only one that exchanges with the bed. Because cell boundaries across the layer are
// streamlines, advection never crosses them: there is no numerical diffusion across streamlines,
// the defect that a grid mapped by eta = y/delta has (IS lost 3.6 % per revolution of pure
// transport at 60 x 24). Along a tube the psi flux through a column face is exact; upwind MUSCL
// (MC limiter) gives the face state. Segregation (Godunov on MUSCL states) and diffusion
// (two-point, with the exact-width integral of 1/dy over the face) act in y, normal to the
// surface, and vanish at the surface and at the layer bottom, which only advection crosses.
// Cell areas are exact (integrals of sqrt(a^2 - xi^2)).
//
// Bed: the outflow through bottom face xi in (0, 1) is psi-flux Q; it re-enters at the mirror
// face -xi after the arc time tau = 2 phi / omega, phi = atan2(x, delta(x) + h) the half angle of
// the circle about the axis through the exit point (going round through the bed). The inflow
// concentration is the recorded outflow concentration at t - tau, linearly interpolated in time
// between accepted steps (the history is written only in on_step_accepted). No grid carries the
// bed, so the bed adds no numerical diffusion; interpolation error is bounded by the step, which
// is capped at one revolution / numerics.history_per_revolution. When t - tau lies inside the
// current step (short delays near xi = 0), the inflow interpolates between the last accepted
// outflow and the current one, an implicit term included in the Jacobian pattern. Times before
// t = 0 read the initial bed along the band. One extra state per band, the band's mean
// concentration b with (Q tau) db/dt = Q (c_out - c_in), carries the bed mass so that the total
// (layer + bed) is a linear invariant conserved by BDF to round-off. The outflow of a bottom
// face lies in the same streamtube as the mirror inflow face, so in pure transport every tube
// returns its own material to itself.
//
// For fill > 1/2 the circles of radius r < |h| - delta0 about the axis never meet the layer
// (the core); they keep the initial state and simply rotate.
#pragma once
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "continuum/geometry_registry.hpp"
#include "continuum/mixture.hpp"
#include "continuum/tumbler_boxes.hpp"
#include "models/closure.hpp"
#include "models/diffusion.hpp"

namespace segflow {

class TumblerProblem final : public ContinuumProblem, public FvSystem {
 public:
  explicit TumblerProblem(const ProblemInputs& in);

  // FvSystem
  std::size_t size() const override { return n_layer_ + nb_; }
  void rhs(double t, const double* c, double* dcdt) override;
  SparsityPattern jacobian_pattern() const override;
  const std::vector<double>& mass_weights() const override { return weights_; }
  void on_step_accepted(double t, const double* c) override;

  // ContinuumProblem
  FvSystem& system() override { return *this; }
  std::vector<double> initial_state() const override;  // also rewinds the bed history to t = 0
  std::vector<double> box_concentrations(double t, const double* c) const override;
  double relaxation_rate() const override { return omega_ / (2.0 * M_PI); }  // one per revolution
  double max_step() const override { return max_step_; }
  double newton_warmup() const override { return 2.0 * M_PI / omega_; }  // one revolution
  // Steady equations (Newton path): at steady state every band carries its outflow unchanged,
  // so the inflow is the mirror outflow at the same time and the band mean equals it.
  FvSystem* steady_system() override;
  std::string steady_unavailable() const override;
  std::size_t conserved_row() override;
  std::vector<double> steady_box_concentrations(const double* c) const override;
  bool set_low_order(bool on) override {
    low_order_ = on;
    return true;
  }
  void adopt_steady_state(double t, const double* c) override;
  void write_fields(Hdf5File& out, double t, const double* c) const override;
  void write_pictures(const std::string& stem, double t, const double* c) const override;
  nlohmann::json regime() const override;
  std::vector<std::string> warnings() const override { return warnings_; }
  std::vector<std::string> closure_terms() const override { return closure_->terms(); }
  std::string name() const override { return "tumbler"; }

  // For tests and tools.
  const DrumSection& section() const { return sec_; }
  const TumblerBoxGrid& boxes() const { return *grid_; }
  double omega() const { return omega_; }
  double shear_rate() const { return gdot_; }
  double delta0() const { return delta0_; }
  double core_radius() const;  // m; 0 when every circle meets the layer
  std::size_t cells_along() const { return nx_; }
  std::size_t cells_across() const { return ny_; }
  // Concentration at a point of the filled region (surface frame) at time t for state c.
  double concentration_at(double x, double y, double t, const double* c) const;

 private:
  class SteadyView final : public FvSystem {
   public:
    explicit SteadyView(TumblerProblem& p) : p_(p) {}
    std::size_t size() const override { return p_.size(); }
    void rhs(double, const double* c, double* g) override { p_.evaluate(0.0, c, g, true); }
    SparsityPattern jacobian_pattern() const override { return p_.jacobian_pattern(); }
    const std::vector<double>& mass_weights() const override { return p_.mass_weights(); }

   private:
    TumblerProblem& p_;
  };
  // rhs of the delay system (steady = false) or of its steady limit (steady = true).
  void evaluate(double t, const double* c, double* dcdt, bool steady);
  std::vector<double> boxes_from(double t, const double* c, bool steady) const;

  struct Source {  // where the concentration of a point comes from
    enum Kind { Layer, Bed, Core } kind = Layer;
    std::size_t cell = 0;  // Layer: cell index; Bed: band
    double s = 0.0;        // Bed: time since the material left the layer, in [0, tau]
  };
  Source locate(double x, double y) const;
  double delta(double xi) const;
  double stream_s(double xi, double y) const;              // s of the streamline through (xi, y)
  double streamline_y(double xi, std::size_t t) const;     // y of streamline s_t at xi; -delta below the bottom
  double interface_radius(double xi) const;  // distance from the axis to the layer bottom at xi
  double half_angle(double xi) const;        // phi(xi) = atan2(x, delta + h)
  double initial_c(double x, double y) const;
  double orbit_radius(double x, double y) const;  // radius of the bed circle the point's streamline joins
  double bed_value(std::size_t k, double tq, double t, const double* c) const;
  double core_value(double x, double y, double t) const;
  void build_grid();
  void build_samples();
  // Column i holds cells j = 0 (cut by the layer bottom) .. ncol_[i] - 1 (at the surface);
  // cell (i, j) lies in tube ncol_[i] - 1 - j, between streamlines s_t and s_{t+1}.
  std::size_t cell(std::size_t i, std::size_t j) const { return off_[i] + j; }
  std::size_t tube(std::size_t i, std::size_t j) const { return ncol_[i] - 1 - j; }
  std::size_t vface(std::size_t i, std::size_t j) const { return off_[i] + i + j; }  // face j below cell j
  std::size_t outflow_column(std::size_t k) const { return nb_ + k; }
  std::size_t inflow_column(std::size_t k) const { return nb_ - 1 - k; }
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  Mixture mix_;
  std::shared_ptr<const Closure> closure_;
  std::shared_ptr<const DiffusionModel> diffusion_;
  std::vector<std::string> warnings_;
  DrumSection sec_;
  std::unique_ptr<TumblerBoxGrid> grid_;
  double theta_ = 0, theta_s_ = 0, omega_ = 0, gdot_ = 0, delta0_ = 0, phi_pack_ = 0, d_ = 0, rho_ = 0;
  double Fr_ = 0, Pe_ = 0, I_min_ = 0, I_max_ = 0, max_step_ = 0;
  bool gdot_given_ = false;
  std::string initial_state_, layout_;
  double split_ = 0.0;  // position of the initial interface (y*, r* or x*)
  std::size_t nx_ = 0, ny_ = 0, nb_ = 0, n_layer_ = 0;
  std::vector<double> xi_f_, xi_c_, dxi_, s_f_, u_f_;  // column faces, centres, widths; streamlines s_t = 1 - u_t^2
  std::vector<std::size_t> ncol_, off_;                // cells per column, first cell of each column
  std::vector<double> cell_measure_;                   // cell area / L (m)
  // Column faces along the tubes: psi flux U > 0 (downstream) and the upstream cell.
  std::vector<double> U_;
  std::vector<std::size_t> xf_up_;
  std::vector<std::size_t> left_face_, right_face_;    // per cell: its column faces, kNone at a tube end
  std::vector<std::size_t> up_cell_, dn_cell_;         // per cell: tube neighbours, kNone at a tube end
  std::vector<double> Vb_;                             // per column: psi flux up through the bottom
  // Faces across the layer (vface): closure state, w_s, D and the integral of 1/dy over the face.
  std::vector<FlowState> face_state_;
  std::vector<double> w_face_, D_face_, K_face_;
  bool c_dep_closure_ = false, c_dep_diffusion_ = false;
  bool low_order_ = false;  // first order, donor-acceptor flux (steady-solve continuation only)
  // Bed bands k = 0..nb-1 (outflow column nb + k, inflow column nb - 1 - k).
  std::vector<double> Q_, tau_, r_face_, phi_face_;
  std::vector<std::vector<double>> initial_band_;  // initial bed along each band, uniform in s
  // Inverse of interface_radius on xi in [0, 1] (first crossing), tabulated.
  std::vector<double> tab_xi_, tab_r_, tab_rmax_;
  std::vector<double> weights_;
  // Outflow history: accepted times and the outflow concentration of every band.
  mutable std::vector<double> hist_t_, hist_c_;
  // IS quadrature: box-weighted layer cells, bed (band, s) bins and core points.
  struct LayerWeight { int box; std::size_t cell; double w; };
  struct BedWeight { int box; std::size_t bin; double w; };
  struct CoreSample { int box; double x, y, w; };
  std::vector<LayerWeight> layer_w_;
  std::vector<std::vector<double>> bin_s_;      // per band: bin centres in s
  std::vector<std::vector<BedWeight>> bed_w_;   // per band
  std::vector<CoreSample> core_w_;
  std::vector<double> box_w_;
  mutable std::vector<double> sx_, sy_, fx_, fy_, cin_;  // scratch: slopes, fluxes, bed inflow
  SteadyView steady_view_{*this};
};

}  // namespace segflow
