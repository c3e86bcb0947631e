// Rotating tumbler in the rolling regime (src/physics.md §2.2): the finite-volume operator of a
// thin flowing layer on a streamtube grid (streamtube_grid.hpp), coupled to a bed in solid-body
// rotation represented exactly as a delay line per layer-bottom face (bed_delay_line.hpp).
//
// Along a tube the psi flux through a column face is exact and upwind MUSCL with the van Albada
// slope gives the face state. Segregation (Godunov on MUSCL states, monotonized-central slope
// across the layer) and diffusion (two-point, with the exact-width integral of 1/dy over the
// face) act in y, normal to the surface, and vanish at the surface and at the layer bottom,
// which only advection crosses.
//
// Bed coupling: the inflow of band k is its recorded outflow at t - tau_k (the history is written
// only in on_step_accepted, so the step is capped at one revolution /
// numerics.history_per_revolution). One extra state per band, the band's mean concentration b
// with (Q tau) db/dt = Q (c_out - c_in), carries the bed mass, so that the total (layer + bed) is
// a linear invariant conserved by BDF to round-off. The outflow of a bottom face lies in the same
// streamtube as the mirror inflow face, so in pure transport every tube returns its own material
// to itself. Steady limit (Newton path): every band carries its outflow unchanged, so the inflow
// is the mirror outflow at the same time and the band mean equals it.
//
// Case keys: tumbler_settings.hpp; initial states: tumbler_initial.hpp; IS boxes:
// tumbler_box_sampler.hpp; regime checks: tumbler_regime.hpp; HDF5/PNG: tumbler_output.cpp.
#pragma once
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "continuum/bed_delay_line.hpp"
#include "continuum/geometry_registry.hpp"
#include "continuum/layer_flow.hpp"
#include "continuum/streamtube_grid.hpp"
#include "continuum/tumbler_box_sampler.hpp"
#include "continuum/tumbler_initial.hpp"
#include "continuum/tumbler_settings.hpp"
#include "models/closure.hpp"
#include "models/diffusion.hpp"
#include "models/mixture.hpp"

namespace segflow {

class TumblerProblem : public ContinuumProblem, public FvSystem {
 public:
  explicit TumblerProblem(const ProblemInputs& in);
  // The same drum with `settings` (e.g. another grid) instead of the case's keys.
  TumblerProblem(const ProblemInputs& in, TumblerSettings settings);
  TumblerProblem(const TumblerProblem&) = delete;
  TumblerProblem& operator=(const TumblerProblem&) = delete;

  // FvSystem
  std::size_t size() const override { return grid_.cells() + grid_.bands(); }
  void rhs(double t, const double* c, double* dcdt) override { evaluate(t, c, dcdt, false); }
  SparsityPattern jacobian_pattern() const override;
  const std::vector<double>& mass_weights() const override { return weights_; }
  void on_step_accepted(double t, const double* c) override { bed_.record(t, outflows(c)); }

  // ContinuumProblem
  FvSystem& system() override { return *this; }
  std::vector<double> initial_state() const override { return c_init_; }
  void restart(const double* c0) override { bed_.rewind(outflows(c0)); }
  std::vector<double> box_concentrations(double t, const double* c) const override {
    return sampler_.concentrations(c, t, bed_, initial_, false);
  }
  double relaxation_rate() const override { return set_.omega / (2.0 * M_PI); }  // one per revolution
  double max_step() const override { return set_.max_step; }
  double newton_warmup() const override { return 2.0 * M_PI / set_.omega; }  // one revolution
  FvSystem* steady_system() override { return steady_unavailable().empty() ? &steady_view_ : nullptr; }
  std::string steady_unavailable() const override;
  std::size_t conserved_row() override;
  std::vector<double> steady_box_concentrations(const double* c) const override {
    return sampler_.concentrations(c, 0.0, bed_, initial_, true);
  }
  bool set_low_order(bool on) override {
    low_order_ = on;
    return true;
  }
  FvSystem* steady_preconditioner() override { return steady_system() ? &low_view_ : nullptr; }
  void adopt_steady_state(double t, const double* c) override { bed_.hold(t, outflows(c)); }
  FvSystem& mode_system(double sigma, const double* c) override;
  std::vector<std::pair<std::size_t, double>> delay_columns() const override {
    std::vector<std::pair<std::size_t, double>> d;
    for (std::size_t k = 0; k < grid_.bands(); ++k) d.emplace_back(grid_.outflow_cell(k), grid_.band_transit()[k]);
    return d;
  }
  nlohmann::json regime() const override;
  std::vector<std::string> warnings() const override { return warnings_; }
  std::vector<std::string> closure_terms() const override { return closure_->terms(); }
  std::string name() const override { return "tumbler"; }
  std::size_t resolution() const override { return grid_.cells_across(); }
  // 10 streamtubes: t_steady within 1.5 % of the 28-tube time integration's on five cases, at
  // 0.4x the 14-tube companion's cost (validation/tumbler/NOTES.md, session 7).
  std::size_t t_steady_resolution() const override { return 10; }
  std::unique_ptr<ContinuumProblem> at_resolution(std::size_t n) const override;
  std::vector<double> prolong(const ContinuumProblem& other, const double* c) const override;

  // For the writers, tests and tools.
  const TumblerSettings& settings() const { return set_; }
  const StreamtubeGrid& grid() const { return grid_; }
  const BedDelayLine& bed() const { return bed_; }
  const TumblerInitialState& initial() const { return initial_; }
  const Mixture& mixture() const { return mix_; }
  const DrumSection& section() const { return set_.sec; }
  const TumblerBoxGrid& boxes() const { return *set_.boxes; }
  double omega() const { return set_.omega; }
  double shear_rate() const { return set_.shear_rate; }
  double delta0() const { return set_.delta0; }
  double core_radius() const { return grid_.core_radius(); }
  std::size_t cells_along() const { return grid_.cells_along(); }
  std::size_t cells_across() const { return grid_.cells_across(); }
  // Closure state, w_s and D on the faces across the layer (grid.vface order) at c = c0.
  const std::vector<FlowState>& face_states() const { return face_state_; }
  const std::vector<double>& w_faces() const { return w_face_; }
  // Concentration at a point of the filled region (surface frame) at time t for state c.
  double concentration_at(double x, double y, double t, const double* c) const;
  // The bed of band k at s = time since leaving the layer, seen at time t (state c).
  double bed_at(std::size_t k, double s, double t, const double* c) const {
    return bed_.value(k, t - s, t, c[grid_.outflow_cell(k)]);
  }

 protected:
  // A time-dependent layer flow in place of the steady one (the baffled drum,
  // baffled_tumbler.hpp); nullptr: the steady flow of the grid.
  void set_layer_flow(std::shared_ptr<const LayerFlowModel> f) { flow_ = std::move(f); }
  const ProblemInputs& inputs() const { return in_; }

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
  // The first-order steady system (steady_preconditioner) on its nearest-neighbour pattern.
  class LowOrderView final : public FvSystem {
   public:
    explicit LowOrderView(TumblerProblem& p) : p_(p) {}
    std::size_t size() const override { return p_.size(); }
    void rhs(double, const double* c, double* g) override;
    SparsityPattern jacobian_pattern() const override { return p_.pattern(1); }
    const std::vector<double>& mass_weights() const override { return p_.mass_weights(); }

   private:
    TumblerProblem& p_;
  };
  // The delay system linearised about a steady state (mode_system): inflow = base + gain (c_out - base).
  class ModeView final : public FvSystem {
   public:
    explicit ModeView(TumblerProblem& p) : p_(p) {}
    std::size_t size() const override { return p_.size(); }
    void rhs(double, const double* c, double* g) override;
    SparsityPattern jacobian_pattern() const override { return p_.jacobian_pattern(); }
    const std::vector<double>& mass_weights() const override { return p_.mass_weights(); }

   private:
    TumblerProblem& p_;
  };
  // rhs of the delay system (steady = false) or of its steady limit (steady = true).
  void evaluate(double t, const double* c, double* dcdt, bool steady);
  void build_faces();
  // Jacobian pattern of a scheme whose fluxes read `reach` cells each way (2: MUSCL, 1: first order).
  SparsityPattern pattern(long reach) const;
  std::vector<double> outflows(const double* c) const;

  ProblemInputs in_;  // without the case: enough to build the drum again on another grid
  Mixture mix_;
  std::shared_ptr<const Closure> closure_;
  std::shared_ptr<const DiffusionModel> diffusion_;
  std::vector<std::string> warnings_;
  TumblerSettings set_;
  StreamtubeGrid grid_;
  std::vector<double> weights_;  // layer cell areas, then band volumes Q tau, per unit drum length
  TumblerInitialState initial_;
  std::vector<double> c_init_;
  BedDelayLine bed_;
  TumblerBoxSampler sampler_;
  double d_ = 0, rho_ = 0, Fr_ = 0, Pe_ = 0, I_min_ = 0, I_max_ = 0;
  // Faces across the layer (grid.vface): closure state, w_s and D at c = c0.
  std::vector<FlowState> face_state_;
  std::vector<double> w_face_, D_face_;
  bool c_dep_closure_ = false, c_dep_diffusion_ = false;
  bool low_order_ = false;  // first order, donor-acceptor flux (steady-solve continuation only)
  std::vector<double> sx_, sy_, fx_, fy_, cin_;  // scratch of evaluate: slopes, fluxes, bed inflow
  SteadyView steady_view_{*this};
  LowOrderView low_view_{*this};
  ModeView mode_view_{*this};
  bool mode_ = false;                          // evaluate() inside ModeView::rhs
  std::vector<double> mode_base_, mode_gain_;  // per band: steady outflow, e^{sigma tau}
  std::shared_ptr<const LayerFlowModel> flow_;  // set_layer_flow
  LayerFlow flow_now_;                          // scratch of evaluate: the layer flow at t
};

}  // namespace segflow
